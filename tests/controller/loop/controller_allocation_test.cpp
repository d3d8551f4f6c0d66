// A controller tick allocates nothing (allocations counted at malloc, Eigen's included).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "allocation_counter.hpp"
#include "controller_fixture.hpp"
#include "esm/controller_core.hpp"
#include "esm/controller_messages.hpp"
#include "esm/latest_value.hpp"
#include "esm/loop_statistics.hpp"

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

    const long before = esm::testing::allocation_count();
    core.tick(nullptr, 0);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      latest->write_slot() = frames[k];
      latest->publish();
      ASSERT_TRUE(latest->take());
      for (std::int64_t t : {0, 10, 500}) {  // fresh, fresh, stale (frames 1 ms apart: the threshold's floor)
        const TickResult& tick = core.tick(&latest->read(), frames[k].arrival_ns + t * 1'000'000);
        fill_twist_message(tick, 1, static_cast<std::int64_t>(k), 1000, msg);
        msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
        stats.record(0.01, 1e-4);
      }
    }
    stats.take();
    EXPECT_EQ(esm::testing::allocation_count() - before, 0) << law.info.name;
  }
}

TEST(ControllerAllocation, TheCounterSeesAllocations) {
  const long before = esm::testing::allocation_count();
  std::vector<int> v(100);
  EXPECT_GT(esm::testing::allocation_count() - before, 0);
}

}  // namespace
}  // namespace esm
