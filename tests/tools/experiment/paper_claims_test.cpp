// The paper's claims, checked on the simulator: the toy problem of Sec. V and the advance/retreat
// study of Sec. VI.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "esm/advance_retreat_study.hpp"
#include "esm/ibvs_simulation.hpp"
#include "esm/toy_problem.hpp"

namespace esm {
namespace {

// Largest distance of the path's points from the segment between its first point and `goal`.
double largest_distance_from_segment(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& goal) {
  const Eigen::Vector2d a = path.front(), ab = goal - a;
  double largest = 0.0;
  for (const Eigen::Vector2d& p : path) {
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    largest = std::max(largest, (a + t * ab - p).norm());
  }
  return largest;
}

ToyRunOptions toy_options(std::string_view law, double gain) {
  ToyRunOptions options;
  options.law = find_law<2>(law);
  options.gain = gain;
  return options;
}

TEST(ToyProblem, CostIsQuarticWithItsOnlyZeroAtTheGoal) {
  EXPECT_LT(toy_cost(kToyGoal), 1e-30);
  // Quartic: along any ray from the goal, f(2t)/f(t) tends to 2^4.
  const Eigen::Vector2d dir(0.6, -0.8);
  const double ratio = toy_cost(kToyGoal + 2e3 * dir) / toy_cost(kToyGoal + 1e3 * dir);
  EXPECT_NEAR(ratio, 16.0, 0.1);
  for (const Eigen::Vector2d& start : toy_starts()) EXPECT_GT(toy_cost(start), 0.1);
}

TEST(ToyProblem, JacobianIsTheDerivativeOfTheFeatures) {
  const Eigen::Vector2d x(0.3, -0.7);
  constexpr double h = 1e-6;
  for (int j = 0; j < 2; ++j) {
    const Eigen::Vector2d e = Eigen::Vector2d::Unit(j) * h;
    const ToyFeatures numeric = (toy_features(x + e) - toy_features(x - e)) / (2 * h);
    EXPECT_LT((numeric - toy_jacobian(x).col(j)).norm(), 1e-8);
    const ToyJacobian hessian_column = (toy_jacobian(x + e) - toy_jacobian(x - e)) / (2 * h);
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT((hessian_column.row(k).transpose() - toy_hessians()[k].col(j)).norm(), 1e-8);
    }
  }
}

TEST(PaperClaims, PmjLandsOnTheGoalInOneFullStepOnQuadraticFeatures) {
  ToyRunOptions options = toy_options("pmj", 1.0);
  options.max_iterations = 1;
  for (const Eigen::Vector2d& start : toy_starts()) {
    const ToyResult result = run_toy(start, options);
    EXPECT_LT((result.final_x - kToyGoal).norm(), 1e-10) << start.transpose();
    EXPECT_LE(result.iterations, 1);
  }
}

TEST(PaperClaims, PmjPathIsStraightOnQuadraticFeatures) {
  for (const double gain : {0.1, 0.5}) {
    for (const Eigen::Vector2d& start : toy_starts()) {
      std::vector<Eigen::Vector2d> path;
      const ToyResult result = run_toy(start, toy_options("pmj", gain), &path);
      EXPECT_TRUE(result.converged) << start.transpose();
      EXPECT_LT(largest_distance_from_segment(path, kToyGoal), 1e-9) << start.transpose() << " gain " << gain;
    }
  }
}

// The straightness measure above can fail: the first-order laws bend on the same features.
TEST(PaperClaims, FirstOrderLawPathsAreCurvedOnTheSameFeatures) {
  for (const std::string_view law : {"jt-current", "jp-desired"}) {
    double most_curved = 0.0;
    for (const Eigen::Vector2d& start : toy_starts()) {
      std::vector<Eigen::Vector2d> path;
      const ToyResult result = run_toy(start, toy_options(law, 0.1), &path);
      EXPECT_TRUE(result.converged) << law << " from " << start.transpose();
      most_curved = std::max(most_curved, largest_distance_from_segment(path, kToyGoal));
    }
    EXPECT_GT(most_curved, 0.05) << law;
  }
}

// The camera runs of Sec. VI: the default planar target parallel to the image, at Z = 1 m.
IbvsRunOptions camera_options(std::string_view law) {
  IbvsRunOptions options;
  options.servo.law = find_law<6>(law);
  return options;
}

std::vector<IbvsSample> run_from_rotation(std::string_view law, double rz, IbvsResult* result = nullptr) {
  IbvsScenario scenario{default_target(), tz_rz_pose(0.0, rz), std::nullopt};
  std::vector<IbvsSample> trajectory;
  const IbvsResult r = run_ibvs(scenario, camera_options(law), &trajectory);
  if (result) *result = r;
  return trajectory;
}

double extreme_tz(const std::vector<IbvsSample>& trajectory, bool largest) {
  double tz = 0.0;
  for (const IbvsSample& s : trajectory) tz = largest ? std::max(tz, s.pose(2)) : std::min(tz, s.pose(2));
  return tz;
}

// The target is at +Z in the desired camera frame: advancing is tz > 0, retreating tz < 0.
TEST(PaperClaims, ConstantJacobianAdvancesTowardsTheTarget) {
  IbvsResult result;
  const auto trajectory = run_from_rotation("jp-desired", kDetailRotation, &result);
  EXPECT_TRUE(result.converged);
  EXPECT_GT(extreme_tz(trajectory, true), 1e-3);
  EXPECT_GT(extreme_tz(trajectory, false), -1e-9);
}

TEST(PaperClaims, VaryingJacobianRetreatsFromTheTarget) {
  IbvsResult result;
  const auto trajectory = run_from_rotation("jp-current", kDetailRotation, &result);
  EXPECT_TRUE(result.converged);
  EXPECT_LT(extreme_tz(trajectory, false), -1e-3);
  EXPECT_LT(extreme_tz(trajectory, true), 1e-9);
}

TEST(PaperClaims, SecondOrderLawsTurnWithoutTranslatingAlongTheOpticalAxis) {
  for (const std::string_view law : {"mjp", "pmj"}) {
    for (const double rz : kSweepRotations) {
      if (rz >= std::numbers::pi) continue;
      IbvsResult result;
      run_from_rotation(law, rz, &result);
      EXPECT_TRUE(result.converged) << law << " from rz = " << rz;
      EXPECT_LT(result.max_abs_tz, 1e-9) << law << " from rz = " << rz;
    }
  }
}

TEST(PaperClaims, PmjConvergesFromTheChaumetteConundrum) {
  IbvsResult result;
  const auto trajectory = run_from_rotation("pmj", std::numbers::pi, &result);
  EXPECT_TRUE(result.converged) << failure_name(result.failure);
  EXPECT_LT(result.final_error, camera_options("pmj").tolerance);
}

// A displacement of `metres` and `radians`, along and about a few directions.
std::vector<Vector6d> displacements(double metres, double radians) {
  const Eigen::Vector3d directions[][2] = {{{1, -2, 2}, {-1, 2, 2}}, {{1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 0, 1}}};
  std::vector<Vector6d> starts;
  for (const auto& [t, r] : directions) {
    starts.push_back((Vector6d() << t.normalized() * metres, r.normalized() * radians).finished());
  }
  return starts;
}

constexpr double kDegree = std::numbers::pi / 180.0;

bool is_newton(std::string_view law) { return law.starts_with("newton"); }

// The first-order laws get there slowly along the target's weak direction (tx against wy): steepest
// descent contracts it by lambda dt 2e-3 per step, about 1e5 steps to 1e-6, so the budget is large;
// the gains are the defaults.
IbvsRunOptions patient_options(std::string_view law) {
  IbvsRunOptions options = camera_options(law);
  options.max_iterations = 400000;
  return options;
}

TEST(PaperClaims, EveryLawConvergesFromASmallDisplacement) {
  for (const Law<6>& law : laws<6>()) {
    if (is_newton(law.info.name)) continue;  // NewtonConvergesOnlyNearTheGoal
    for (const Vector6d& start : displacements(0.05, 5 * kDegree)) {
      const IbvsResult result = run_ibvs({default_target(), start, std::nullopt}, patient_options(law.info.name));
      EXPECT_TRUE(result.converged) << law.info.name << " from " << start.transpose() << ": "
                                    << failure_name(result.failure) << ", error " << result.final_error << " after "
                                    << result.iterations;
    }
  }
}

// Sec. III-B: Newton "may not converge when the Hessian is negative definite", and Sec. V: it
// "performs correctly only in a neighborhood of the solution". On this planar target 0.4 m wide at
// 1 m, J^T J has an eigenvalue of about 2e-3 (tx against wy), and the second-order term of a 5 cm,
// 5 degree error is about 0.07: the Hessian is indefinite there. Both Newton laws converge from
// 5 mm and 0.5 degree; from 5 cm and 5 degrees each fails from at least one direction, where
// Gauss-Newton converges from all.
TEST(PaperClaims, NewtonConvergesOnlyNearTheGoal) {
  for (const std::string_view law : {"newton-desired", "newton-current"}) {
    for (const Vector6d& start : displacements(0.005, 0.5 * kDegree)) {
      const IbvsResult result = run_ibvs({default_target(), start, std::nullopt}, patient_options(law));
      EXPECT_TRUE(result.converged) << law << " from " << start.transpose() << ": " << failure_name(result.failure);
    }
    int failures = 0;
    for (const Vector6d& start : displacements(0.05, 5 * kDegree)) {
      failures += run_ibvs({default_target(), start, std::nullopt}, camera_options(law)).converged ? 0 : 1;
    }
    EXPECT_GT(failures, 0) << law << " converges from every 5 cm, 5 degree start";
  }
}

}  // namespace
}  // namespace esm
