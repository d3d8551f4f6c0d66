// The fault proxy's decisions, in-process and seeded: the counts of drops and duplicates at a given
// probability, what a reorder, a delay and a flood do to the order and timing of the messages, and
// the bounded queue.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "esm/fault_injector.hpp"

namespace esm {
namespace {

constexpr std::int64_t kMs = 1'000'000;

std::vector<std::uint8_t> payload(std::uint32_t id, std::size_t size = 8) {
  std::vector<std::uint8_t> data(std::max<std::size_t>(size, 4));
  std::memcpy(data.data(), &id, 4);
  return data;
}

std::uint32_t id_of(const OutgoingMessage& m) {
  std::uint32_t id = 0;
  std::memcpy(&id, m.data.data(), 4);
  return id;
}

// Offers n messages 1 ms apart on one channel and drains everything due as it goes.
std::vector<std::uint32_t> run(FaultInjector& f, std::uint32_t n, const char* channel = "FEATURES") {
  std::vector<std::uint32_t> out;
  std::int64_t now = 0;
  for (std::uint32_t i = 0; i < n; ++i, now += kMs) {
    f.offer(channel, payload(i), now);
    while (auto m = f.pop_due(now)) out.push_back(id_of(*m));
  }
  for (now += 20'000 * kMs; auto m = f.pop_due(now);) out.push_back(id_of(*m));
  return out;
}

// 4 standard deviations of a binomial count: a seeded run outside it means the decisions are biased.
void expect_binomial(std::int64_t count, double n, double p) {
  const double mean = n * p, bound = 4.0 * std::sqrt(n * p * (1.0 - p));
  EXPECT_NEAR(static_cast<double>(count), mean, bound) << "n " << n << ", p " << p;
}

TEST(FaultInjector, DropsAFractionOfMessagesWithinTheBinomialBound) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    FaultConfig c;
    c.drop = 0.2;
    c.seed = seed;
    FaultInjector f(c);
    const std::vector<std::uint32_t> out = run(f, 10'000);
    expect_binomial(f.counts().dropped, 10'000, 0.2);
    EXPECT_EQ(static_cast<std::int64_t>(out.size()), 10'000 - f.counts().dropped);
    EXPECT_EQ(f.counts().sent, static_cast<std::int64_t>(out.size()));
    for (std::size_t i = 1; i < out.size(); ++i) ASSERT_LT(out[i - 1], out[i]) << "drops alone keep the order";
  }
}

TEST(FaultInjector, DuplicatesSendASecondCopyRightAfterTheFirstWithinTheBinomialBound) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    FaultConfig c;
    c.duplicate = 0.2;
    c.seed = seed;
    FaultInjector f(c);
    const std::vector<std::uint32_t> out = run(f, 10'000);
    expect_binomial(f.counts().duplicated, 10'000, 0.2);
    EXPECT_EQ(static_cast<std::int64_t>(out.size()), 10'000 + f.counts().duplicated);
    std::int64_t pairs = 0;
    for (std::size_t i = 1; i < out.size(); ++i) {
      ASSERT_LE(out[i - 1], out[i]);
      pairs += out[i - 1] == out[i] ? 1 : 0;
    }
    EXPECT_EQ(pairs, f.counts().duplicated);
  }
}

TEST(FaultInjector, TheSameSeedGivesTheSameFaultsAndAnotherSeedOthers) {
  FaultConfig c;
  c.drop = c.duplicate = c.reorder = 0.2;
  FaultInjector a(c), b(c);
  c.seed = 2;
  FaultInjector other(c);
  const std::vector<std::uint32_t> first = run(a, 2'000);
  EXPECT_EQ(run(b, 2'000), first);
  EXPECT_NE(run(other, 2'000), first);
}

TEST(FaultInjector, AReorderedMessageGoesOutRightAfterTheNextOneOnItsChannel) {
  FaultConfig c;
  c.reorder = 1.0;
  FaultInjector f(c);
  EXPECT_EQ(run(f, 6), (std::vector<std::uint32_t>{1, 0, 3, 2, 5, 4}));
  EXPECT_EQ(f.counts().reordered, 3);
  EXPECT_EQ(f.counts().held_alone, 0);
}

TEST(FaultInjector, AReorderAtTwentyPercentSwapsNeighboursOnly) {
  FaultConfig c;
  c.reorder = 0.2;
  FaultInjector f(c);
  const std::vector<std::uint32_t> out = run(f, 10'000);
  ASSERT_EQ(out.size(), 10'000u);
  std::int64_t swaps = 0;
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    if (out[i] > out[i + 1]) {
      ++swaps;
      EXPECT_EQ(out[i], out[i + 1] + 1) << "a held message is late by one message, not more";
    }
  }
  EXPECT_EQ(swaps, f.counts().reordered);
  // A message is held only while none is: P(hold) = 0.2 of the messages not released by a hold.
  expect_binomial(f.counts().reordered, 10'000.0 / 1.2, 0.2);
}

TEST(FaultInjector, AHeldMessageWaitsForItsOwnChannelThenGoesOutAloneAfterTheHoldLimit) {
  FaultConfig c;
  c.reorder = 1.0;
  c.hold_limit_ms = 50.0;
  FaultInjector f(c);
  f.offer("FEATURES", payload(7), 0);
  EXPECT_FALSE(f.pop_due(49 * kMs));
  ASSERT_TRUE(f.next_due());
  EXPECT_EQ(*f.next_due(), 50 * kMs);
  const auto alone = f.pop_due(50 * kMs);
  ASSERT_TRUE(alone);
  EXPECT_EQ(id_of(*alone), 7u);
  EXPECT_EQ(f.counts().held_alone, 1);

  FaultInjector g(FaultConfig{.reorder = 1.0});
  g.offer("FEATURES", payload(1), 0);
  g.offer("CAMERA_POSE", payload(2), kMs);  // held: another hold is not taken while one waits
  g.offer("FEATURES", payload(3), 2 * kMs);
  std::vector<std::uint32_t> out;
  while (auto m = g.pop_due(3 * kMs)) out.push_back(id_of(*m));
  EXPECT_EQ(out, (std::vector<std::uint32_t>{2, 3, 1})) << "the FEATURES message waits for the next FEATURES";
}

TEST(FaultInjector, AFixedDelayReleasesNothingEarlyAndKeepsTheOrder) {
  FaultConfig c;
  c.delay_ms = 10.0;
  FaultInjector f(c);
  for (std::uint32_t i = 0; i < 5; ++i) f.offer("FEATURES", payload(i), i * kMs);
  EXPECT_FALSE(f.pop_due(10 * kMs - 1));
  std::vector<std::uint32_t> out;
  for (std::int64_t now = 10 * kMs; now <= 14 * kMs; now += kMs) {
    while (auto m = f.pop_due(now)) out.push_back(id_of(*m));
    EXPECT_EQ(out.size(), static_cast<std::size_t>((now - 10 * kMs) / kMs + 1)) << "one message per ms, each on time";
  }
  EXPECT_EQ(out, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
}

TEST(FaultInjector, JitterDelaysEachMessageWithinItsRange) {
  FaultConfig c;
  c.delay_ms = 5.0;
  c.jitter_ms = 10.0;
  FaultInjector f(c);
  std::vector<std::int64_t> offered(1000), released(1000, -1);
  for (std::uint32_t i = 0; i < 1000; ++i) f.offer("FEATURES", payload(i), offered[i] = i * kMs / 2);
  for (std::int64_t now = 0; now < 600 * kMs; now += kMs / 10) {
    while (auto m = f.pop_due(now)) released[id_of(*m)] = now;
  }
  double max_delay = 0.0, min_delay = 1e9;
  for (std::size_t i = 0; i < offered.size(); ++i) {
    ASSERT_GE(released[i], 0);
    const double delay_ms = static_cast<double>(released[i] - offered[i]) / kMs;
    min_delay = std::min(min_delay, delay_ms);
    max_delay = std::max(max_delay, delay_ms);
  }
  EXPECT_GE(min_delay, 5.0);
  EXPECT_LT(max_delay, 15.0 + 0.1) << "within the jitter plus the 0.1 ms polling step";
  EXPECT_GT(max_delay - min_delay, 8.0) << "the jitter is spread over its range";
}

TEST(FaultInjector, CopiesSendEveryMessageNTimes) {
  FaultConfig c;
  c.copies = 10;
  FaultInjector f(c);
  const std::vector<std::uint32_t> out = run(f, 100);
  ASSERT_EQ(out.size(), 1000u);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], i / 10);
}

TEST(FaultInjector, TheQueueIsBoundedInMessagesAndBytesAndCountsWhatDidNotFit) {
  FaultConfig c;
  c.delay_ms = 1000.0;
  c.queue_messages = 100;
  FaultInjector f(c);
  for (std::uint32_t i = 0; i < 1000; ++i) f.offer("FEATURES", payload(i), 0);
  EXPECT_EQ(f.queued(), 100u);
  EXPECT_EQ(f.counts().overflowed, 900);
  const auto first = f.pop_due(1000 * kMs);
  ASSERT_TRUE(first);
  EXPECT_EQ(id_of(*first), 0u) << "the oldest are kept, the newest lost";

  c.queue_messages = 1000;
  c.queue_bytes = 10 * 1000;
  FaultInjector g(c);
  for (std::uint32_t i = 0; i < 50; ++i) g.offer("IMAGE", payload(i, 1000), 0);
  EXPECT_EQ(g.queued(), 10u);
  EXPECT_EQ(g.counts().overflowed, 40);
  while (g.pop_due(1000 * kMs)) {
  }
  g.offer("IMAGE", payload(99, 1000), 0);
  EXPECT_EQ(g.queued(), 1u) << "sending frees the bytes";
}

TEST(FaultInjector, RefusesConfigurationsOutsideTheirRange) {
  const auto refused = [](FaultConfig c) { EXPECT_THROW(FaultInjector{c}, std::invalid_argument); };
  refused({.drop = 1.5});
  refused({.duplicate = -0.1});
  refused({.reorder = std::nan("")});
  refused({.delay_ms = -1.0});
  refused({.jitter_ms = 1e9});
  refused({.copies = 0});
  refused({.queue_messages = 0});
  EXPECT_NO_THROW((FaultInjector{FaultConfig{.drop = 1.0, .duplicate = 1.0, .reorder = 1.0}}));
}

}  // namespace
}  // namespace esm
