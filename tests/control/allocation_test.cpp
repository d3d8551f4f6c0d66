// A control step allocates nothing once its state is made. Allocations are counted at malloc, which
// both operator new and Eigen's own allocator end in, by interposing glibc's allocator entry points.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <memory>

#include "esm/visual_servo.hpp"
#include "servo_fixture.hpp"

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

TEST(Allocation, ControlStepsAllocateNothingForAnyLaw) {
  for (Eigen::Index n : {4, 6, 64, 1024}) {
    Eigen::Matrix3Xd points = Eigen::Matrix3Xd::Random(3, n) * 0.2;
    points.row(2).array() += 1.0;
    const PointFeatures desired = project_points(points);
    const PointFeatures current = project_points(testing::pose(0.02, -0.01, 0.05, 0.05, 0.02, 0.4).inverse() * points);
    const PointFeatures conundrum = project_points(testing::pose(0, 0, 0, 0, 0, M_PI).inverse() * points);
    for (const Law<6>& law : laws<6>()) {
      ServoConfig config;
      config.law = &law;
      config.gain.adaptive = true;
      ServoState state(n);
      const long before = allocations.load();
      for (int step = 0; step < 3; ++step) {
        ASSERT_TRUE(commands_motion(servo_step(config, current, desired, state).status)) << law.info.name;
      }
      servo_step(config, conundrum, desired, state);
      EXPECT_EQ(allocations.load() - before, 0) << law.info.name << " with " << n << " points";
    }
  }
}

TEST(Allocation, TheCounterSeesEigenAndOperatorNew) {
  long before = allocations.load();
  Eigen::VectorXd v(100);
  v.setZero();
  EXPECT_GT(allocations.load() - before, 0);
  before = allocations.load();
  auto boxed = std::make_unique<double>(1.0);
  EXPECT_GT(allocations.load() - before, 0);
  EXPECT_EQ(*boxed + v.sum(), 1.0);
}

}  // namespace
}  // namespace esm
