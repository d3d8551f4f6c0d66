// A simulated run allocates its buffers once: its iterations allocate nothing when no trajectory is
// recorded, so a Monte-Carlo study pays per run, not per step. Allocations are counted at malloc, by tests/support/allocation_counter.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "esm/ibvs_simulation.hpp"

namespace esm {
namespace {

long allocations_of_run(const IbvsScenario& scenario, const IbvsRunOptions& options) {
  const long before = testing::allocation_count();
  const IbvsResult result = run_ibvs(scenario, options);
  EXPECT_EQ(result.failure, RunFailure::max_iterations);
  return testing::allocation_count() - before;
}

TEST(RunAllocation, IterationsAllocateNothingForAnyLaw) {
  Vector6d start;
  start << 0.02, -0.01, 0.05, 0.03, 0.02, 0.5;
  const IbvsScenario scenario{default_target(), start, PinholeCamera{}};
  for (const Law<6>& law : laws<6>()) {
    IbvsRunOptions options;
    options.servo.law = &law;
    options.tolerance = 1e-300;
    options.max_iterations = 2;
    const long short_run = allocations_of_run(scenario, options);
    options.max_iterations = 200;
    EXPECT_EQ(allocations_of_run(scenario, options), short_run) << law.info.name;
  }
}

}  // namespace
}  // namespace esm
