// ns per esm::servo_step for each law and number of points, against a baseline that only fills the
// two interaction matrices (which every step does), so the law's own cost can be read off.
#include <benchmark/benchmark.h>

#include <cmath>

#include "esm/pseudo_inverse.hpp"
#include "esm/visual_servo.hpp"

namespace esm {
namespace {

constexpr int kPointCounts[] = {4, 6, 16, 64, 256, 1024};

// Points on a 1 m x 1 m patch at depths 1-1.5 m, seen from a displaced camera: a generic step.
struct Scene {
  PointFeatures desired, current;
  explicit Scene(Eigen::Index n) {
    Eigen::Matrix3Xd points(3, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double a = 2.399963 * static_cast<double>(i);  // golden-angle spiral: spread, deterministic
      const double r = 0.5 * std::sqrt((i + 0.5) / static_cast<double>(n));
      points.col(i) << r * std::cos(a), r * std::sin(a), 1.0 + 0.5 * r;
    }
    desired = project_points(points);
    Vector6d pose;
    pose << 0.03, -0.02, 0.05, 0.04, -0.03, 0.5;
    current = project_points(pose_from_vector(pose).inverse() * points);
  }
};

void servo_step_bench(benchmark::State& state, const Law<6>* law) {
  const Scene scene(state.range(0));
  ServoConfig config;
  config.law = law;
  ServoState servo(state.range(0));
  for (auto _ : state) {
    ServoOutput out = servo_step(config, scene.current, scene.desired, servo);
    benchmark::DoNotOptimize(out);
  }
  state.SetComplexityN(state.range(0));
}

void interaction_matrices_bench(benchmark::State& state) {
  const Scene scene(state.range(0));
  InteractionMatrix J1(2 * state.range(0), 6), J2(2 * state.range(0), 6);
  for (auto _ : state) {
    interaction_matrix(scene.desired, J1);
    interaction_matrix(scene.current, J2);
    benchmark::DoNotOptimize(J1.data());
    benchmark::DoNotOptimize(J2.data());
    benchmark::ClobberMemory();
  }
  state.SetComplexityN(state.range(0));
}

// The 6 x 6 eigen-decomposition every pseudo-inverse law does once (PMJ) or three times (MJP),
// whatever the number of points.
void gram_pseudo_inverse_bench(benchmark::State& state) {
  const Scene scene(6);
  InteractionMatrix J(12, 6);
  interaction_matrix(scene.current, J);
  const Matrix6d gram = J.transpose() * J;
  GramPseudoInverse<6> pinv;
  for (auto _ : state) {
    pinv.compute(gram);
    benchmark::DoNotOptimize(pinv.rank());
  }
}

void apply_points(benchmark::internal::Benchmark* b) {
  for (const int n : kPointCounts) b->Arg(n);
  b->Complexity(benchmark::oN);
}

const bool kRegistered = [] {
  apply_points(benchmark::RegisterBenchmark("baseline/interaction_matrices", interaction_matrices_bench));
  benchmark::RegisterBenchmark("baseline/gram_pseudo_inverse_6x6", gram_pseudo_inverse_bench);
  for (const Law<6>& law : laws<6>()) {
    apply_points(benchmark::RegisterBenchmark(("servo_step/" + std::string(law.info.name)).c_str(), servo_step_bench, &law));
  }
  return true;
}();

}  // namespace
}  // namespace esm

BENCHMARK_MAIN();
