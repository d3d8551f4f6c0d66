// A controller tick allocates nothing: counted by replacing the global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "controller_fixture.hpp"
#include "esm/controller_core.hpp"
#include "esm/controller_messages.hpp"
#include "esm/latest_value.hpp"
#include "esm/loop_statistics.hpp"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace esm {
namespace {

TEST(ControllerAllocation, ATickAllocatesNothingWhateverItsInput) {
  const Scene scene = testing::two_tag_scene();
  for (const Law<6>& law : laws<6>()) {
    ControllerConfig config = testing::config_for(scene);
    config.servo.law = &law;
    ControllerCore core(config);
    auto latest = std::make_unique<LatestValue<FeatureFrame>>();
    std::vector<FeatureFrame> frames;
    for (int k = 0; k < 6; ++k) frames.push_back(testing::frame_seen_from(scene, testing::kStart, k, k * 1'000'000));
    frames[2] = testing::filtered(frames[2], [](const FeaturePoint& p) { return p.key.tag_id == 0; });  // fewer points
    frames[3] = testing::filtered(frames[3], [](const FeaturePoint& p) { return p.key.corner == 0; });  // too few
    frames[4].problem = FrameProblem::non_finite;
    twist_t msg{};
    msg.law = std::string(law.info.name);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    LoopStatistics stats(0.01, 100);

    const long before = allocations.load();
    core.tick(nullptr, 0);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      latest->write_slot() = frames[k];
      latest->publish();
      ASSERT_TRUE(latest->take());
      for (std::int64_t t : {0, 50, 500}) {  // fresh, fresh, stale
        const TickResult& tick = core.tick(&latest->read(), frames[k].arrival_ns + t * 1'000'000);
        fill_twist_message(tick, 1, static_cast<std::int64_t>(k), msg);
        msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
        stats.record(0.01, 1e-4);
      }
    }
    stats.take();
    EXPECT_EQ(allocations.load() - before, 0) << law.info.name;
  }
}

TEST(ControllerAllocation, TheCounterSeesAllocations) {
  const long before = allocations.load();
  std::vector<int> v(100);
  EXPECT_GT(allocations.load() - before, 0);
}

}  // namespace
}  // namespace esm
