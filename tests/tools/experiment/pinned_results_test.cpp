// The documented results, pinned. Each value here is printed in docs/experiments.md or
// docs/convergence-domain.md, with the command that reproduces it. The runs are deterministic, so a
// change in any of them is a change of behaviour: if it is intended, change the docs and this file
// in the same commit, and say why.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string_view>
#include <vector>

#include "esm/advance_retreat_study.hpp"
#include "esm/convergence_experiment.hpp"
#include "esm/convergence_order.hpp"
#include "esm/domain_study.hpp"

namespace esm {
namespace {

constexpr double kPi = std::numbers::pi;

struct ConvergenceRow {
  std::string_view law;
  int steps;                     // steps to 1e-12, or the steps until it failed
  RunFailure failure;            // none when it converged
  std::optional<double> order;   // printed with 2 decimals
};

// docs/experiments.md, "Convergence speed": tools/esm experiment convergence
constexpr ConvergenceRow kConvergenceTable[] = {
    {"jt-desired", 2, RunFailure::behind_camera, std::nullopt},
    {"jt-current", 2, RunFailure::behind_camera, std::nullopt},
    {"jp-desired", 6, RunFailure::none, 2.14},
    {"jp-current", 6, RunFailure::none, 2.13},
    {"newton-desired", 13, RunFailure::behind_camera, std::nullopt},
    {"newton-current", 10, RunFailure::none, 1.94},
    {"lm-desired", 200, RunFailure::max_iterations, 1.00},
    {"lm-current", 200, RunFailure::max_iterations, 1.00},
    {"bfgs", 27, RunFailure::none, 1.46},
    {"dfp", 27, RunFailure::none, 0.62},
    {"mjp", 4, RunFailure::none, 2.62},
    {"pmj", 3, RunFailure::none, 3.02},
};

TEST(PinnedResults, TheConvergenceTableOfTheDocs) {
  for (const ConvergenceRow& row : kConvergenceTable) {
    std::vector<IbvsSample> trajectory;
    const IbvsResult result =
        run_ibvs(convergence_scenario(), convergence_run_options(find_law<6>(row.law)), &trajectory);
    EXPECT_EQ(result.iterations, row.steps) << row.law;
    EXPECT_EQ(result.failure, row.failure) << row.law << ": " << failure_name(result.failure);
    std::vector<double> errors;
    for (const IbvsSample& s : trajectory) errors.push_back(s.error_norm);
    const std::optional<double> order = estimate_convergence_order(errors);
    ASSERT_EQ(order.has_value(), row.order.has_value()) << row.law;
    if (order) {
      EXPECT_NEAR(*order, *row.order, 0.005) << row.law;
    }
  }
}

struct SweepRow {
  std::string_view law;
  double rz;
  RunFailure failure;
  double extreme_tz;  // m: the largest |tz| on the path, signed (+ towards the target)
};

// docs/experiments.md, "Figs. 2-5": tools/esm experiment sweep --out sweep/
constexpr SweepRow kSweep[] = {
    {"jp-desired", kPi / 4, RunFailure::none, +0.0815},     // advances 8 cm
    {"jp-desired", 5 * kPi / 6, RunFailure::behind_camera, +1.01},  // walks into the target plane
    {"jp-current", kPi / 4, RunFailure::none, -0.0859},     // retreats 9 cm
    {"jp-current", 5 * kPi / 6, RunFailure::none, -2.89},   // retreats 2.9 m
};

TEST(PinnedResults, TheSweepAdvancesAndRetreatsAsTheDocsSay) {
  for (const SweepRow& row : kSweep) {
    IbvsRunOptions options;
    options.servo.law = find_law<6>(row.law);
    std::vector<IbvsSample> trajectory;
    const IbvsResult result = run_ibvs({default_target(), tz_rz_pose(0.0, row.rz), std::nullopt}, options, &trajectory);
    EXPECT_EQ(result.failure, row.failure) << row.law << " from " << row.rz;
    double extreme = 0.0;
    for (const IbvsSample& s : trajectory) {
      if (std::abs(s.pose(2)) > std::abs(extreme)) extreme = s.pose(2);
    }
    // The docs print 3 significant digits.
    EXPECT_NEAR(extreme, row.extreme_tz, 0.005 * std::abs(row.extreme_tz)) << row.law << " from " << row.rz;
  }
  for (const std::string_view law : {"mjp", "pmj"}) {
    IbvsRunOptions options;
    options.servo.law = find_law<6>(law);
    for (const double rz : kSweepRotations) {
      const IbvsResult result = run_ibvs({default_target(), tz_rz_pose(0.0, rz), std::nullopt}, options);
      EXPECT_TRUE(result.converged) << law << " from " << rz;
      EXPECT_LT(result.max_abs_tz, 1e-13) << law << " from " << rz;
    }
  }
}

// docs/convergence-domain.md, "A small seeded study":
// esm-experiment domain --sweep rz --samples 100 --seed 1 --laws pmj,mjp,jp-current,jp-desired,bfgs
TEST(PinnedResults, ASmallSeededDomainStudyCountsTheSameSuccesses) {
  DomainOptions options;
  options.sweep = Sweep::rz;
  options.samples = 100;
  options.seed = 1;
  options.laws = laws_named("pmj,mjp,jp-current,jp-desired,bfgs");
  const std::vector<LawSummary> summary = summarise(run_domain_study(options));
  const long expected_successes[] = {100, 100, 96, 47, 100};  // of 100
  ASSERT_EQ(summary.size(), std::size(expected_successes));
  for (std::size_t i = 0; i < summary.size(); ++i) {
    EXPECT_EQ(summary[i].runs, 100) << summary[i].law->info.name;
    EXPECT_EQ(std::lround(summary[i].success.rate * 100), expected_successes[i]) << summary[i].law->info.name;
  }
  EXPECT_NEAR(summary[0].median_path_ratio, 1.0, 1e-4) << "PMJ turns along the geodesic";
}

}  // namespace
}  // namespace esm
