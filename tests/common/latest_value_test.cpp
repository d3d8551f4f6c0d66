// The hand-off from the LCM thread to the control loop: never blocks, never tears, always the newest.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>

#include "esm/latest_value.hpp"

namespace esm {
namespace {

struct Block {
  std::array<long, 512> words{};
};

TEST(LatestValue, TakesOnlyWhatWasPublishedAndThenTheNewest) {
  LatestValue<int> v;
  EXPECT_FALSE(v.take());
  v.write_slot() = 1;
  v.publish();
  v.write_slot() = 2;
  v.publish();
  EXPECT_TRUE(v.take());
  EXPECT_EQ(v.read(), 2);
  EXPECT_FALSE(v.take());
  EXPECT_EQ(v.read(), 2);
  v.write_slot() = 3;
  v.publish();
  EXPECT_TRUE(v.take());
  EXPECT_EQ(v.read(), 3);
}

TEST(LatestValue, AConsumerOnAnotherThreadNeverSeesAHalfWrittenValueOrAnOlderOne) {
  LatestValue<Block> v;
  std::atomic<bool> done{false};
  constexpr long kValues = 200'000;
  std::thread producer([&] {
    for (long k = 1; k <= kValues; ++k) {
      v.write_slot().words.fill(k);
      v.publish();
    }
    done = true;
  });
  long last = 0, torn = 0, backwards = 0, taken = 0;
  for (;;) {
    const bool finished = done.load();
    if (!v.take()) {
      if (finished) break;
      continue;
    }
    ++taken;
    const Block& b = v.read();
    for (long w : b.words) torn += w != b.words[0];
    backwards += b.words[0] < last;
    last = b.words[0];
  }
  producer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(backwards, 0);
  EXPECT_GT(taken, 0);
  EXPECT_EQ(last, kValues);
}

}  // namespace
}  // namespace esm
