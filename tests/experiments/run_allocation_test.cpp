// A simulated run allocates its buffers once: its iterations allocate nothing when no trajectory is
// recorded, so a Monte-Carlo study pays per run, not per step. Allocations are counted at malloc, as
// in tests/control/allocation_test.cpp.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "esm/ibvs_simulation.hpp"

namespace {
std::atomic<long> allocations{0};
}

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
}

namespace esm {
namespace {

long allocations_of_run(const IbvsScenario& scenario, const IbvsRunOptions& options) {
  const long before = allocations.load();
  const IbvsResult result = run_ibvs(scenario, options);
  EXPECT_EQ(result.failure, RunFailure::max_iterations);
  return allocations.load() - before;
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
