// The evidence of two senders on one (seq, utime) stream: contradictions, the window, and a restart
// (a single contradiction) that is forgiven.
#include "esm/second_sender.hpp"

#include <gtest/gtest.h>

namespace esm {
namespace {

constexpr std::int64_t kNow = 5'000'000'000;  // ns, the receiver's clock
constexpr std::int64_t kPeriod = 1'000'000;   // ns and us/1000: a simulator publishing at 1 kHz
constexpr std::int64_t kWindow = SecondSenderEvidence::kWindowNs;

TEST(SecondSenderEvidence, OneSendersMessagesAreNeverRefused) {
  SecondSenderEvidence evidence;
  std::int64_t now = kNow;
  for (int seq = 0; seq < 1000; ++seq) EXPECT_FALSE(evidence.hear(seq, 1'000'000 + seq * 1000, now += kPeriod));
  EXPECT_EQ(evidence.contradictions(), 0);
  EXPECT_EQ(evidence.refused(), 0);
  EXPECT_EQ(evidence.until_ns(), 0);
}

TEST(SecondSenderEvidence, TheSameMessageHeardAgainIsNoContradiction) {
  SecondSenderEvidence evidence;
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(evidence.hear(7, 1'000'000, kNow + i * kPeriod));
  EXPECT_EQ(evidence.contradictions(), 0);
}

TEST(SecondSenderEvidence, ARestartIsOneContradictionAndIsForgiven) {
  SecondSenderEvidence evidence;
  std::int64_t now = kNow, utime = 1'000'000;
  for (int seq = 500; seq < 600; ++seq) EXPECT_FALSE(evidence.hear(seq, utime += 1000, now += kPeriod));
  for (int seq = 0; seq < 3000; ++seq) {  // seq from 0 again, later utimes: within the window and after it
    EXPECT_FALSE(evidence.hear(seq, utime += 1000, now += kPeriod)) << "seq " << seq << " after the restart";
  }
  EXPECT_EQ(evidence.contradictions(), 1);
  EXPECT_FALSE(evidence.two_senders(now));
  EXPECT_EQ(evidence.refused(), 0);
}

TEST(SecondSenderEvidence, TwoRestartsFurtherApartThanTheWindowAreNotTwoSenders) {
  SecondSenderEvidence evidence;
  std::int64_t now = kNow, utime = 1'000'000;
  EXPECT_FALSE(evidence.hear(500, utime += 1000, now));
  EXPECT_FALSE(evidence.hear(0, utime += 1000, now += kPeriod));
  EXPECT_FALSE(evidence.hear(1, utime += 1000, now += kWindow / 2));
  EXPECT_FALSE(evidence.hear(0, utime += 1000, now += kWindow)) << "a second restart, a window after the first";
  EXPECT_EQ(evidence.contradictions(), 2);
  EXPECT_FALSE(evidence.two_senders(now));
}

TEST(SecondSenderEvidence, TheSameSeqWithAnotherUtimeTwiceWithinTheWindowIsTwoSenders) {
  SecondSenderEvidence evidence;
  std::int64_t now = kNow;
  EXPECT_FALSE(evidence.hear(40, 1'000'000, now));
  EXPECT_FALSE(evidence.hear(40, 1'000'400, now += kPeriod)) << "one evidence: perhaps a restart";
  EXPECT_FALSE(evidence.hear(41, 1'001'000, now += kPeriod));
  EXPECT_TRUE(evidence.hear(41, 1'001'400, now += kPeriod));
  EXPECT_TRUE(evidence.two_senders(now));
  EXPECT_EQ(evidence.until_ns(), now + kWindow);
  EXPECT_EQ(evidence.refused(), 1);
}

// Two simulators on one URL, both at 1 kHz: A's seq from 90'000, B's from 0, their utimes interleaved.
TEST(SecondSenderEvidence, TwoInterleavedSendersAreRefusedUntilAWholeWindowPassesWithoutEvidence) {
  SecondSenderEvidence evidence;
  std::int64_t now = kNow, utime = 1'000'000, a = 90'000, b = 0;
  EXPECT_FALSE(evidence.hear(a++, utime += 500, now += kPeriod / 2));
  EXPECT_FALSE(evidence.hear(b++, utime += 500, now += kPeriod / 2)) << "the first evidence";
  EXPECT_FALSE(evidence.hear(a++, utime += 500, now += kPeriod / 2));
  EXPECT_TRUE(evidence.hear(b++, utime += 500, now += kPeriod / 2)) << "the second, 1 ms later";
  for (int i = 0; i < 2000; ++i) {  // two seconds of both
    EXPECT_TRUE(evidence.hear(a++, utime += 500, now += kPeriod / 2));
    EXPECT_TRUE(evidence.hear(b++, utime += 500, now += kPeriod / 2));
  }
  EXPECT_EQ(evidence.refused(), 4001);
  const std::int64_t last_evidence = now;
  EXPECT_EQ(evidence.until_ns(), last_evidence + kWindow);
  // B stops: A alone is still refused for a whole window after the last evidence, then heard.
  while (now + kPeriod < last_evidence + kWindow) EXPECT_TRUE(evidence.hear(a++, utime += 1000, now += kPeriod));
  now = last_evidence + kWindow;
  EXPECT_FALSE(evidence.two_senders(now));
  EXPECT_FALSE(evidence.hear(a++, utime += 1000, now));
}

// The second sender's messages all lag the first's by less than one period of the first: each is
// older than the newest, but newer than an earlier message with a higher seq.
TEST(SecondSenderEvidence, ASecondSenderWhoseMessagesAllLagTheFirstIsFoundThroughTheHistory) {
  SecondSenderEvidence evidence;
  std::int64_t now = kNow;
  for (int i = 0; i < 10; ++i) evidence.hear(300 + i, 1'000'000 + i * 33'333, now += kPeriod);
  bool found = false;
  for (int i = 10; i < 20; ++i) {
    evidence.hear(300 + i, 1'000'000 + i * 33'333, now += kPeriod);
    found = evidence.hear(i - 10, 1'000'000 + i * 33'333 - 20'000, now += kPeriod) || found;
  }
  EXPECT_TRUE(found);
}

TEST(SecondSenderEvidence, OnlyTheLastHistoryMessagesAreCompared) {
  SecondSenderEvidence evidence;
  std::int64_t now = kNow;
  // seq 1000 + i at utime 1 s + i ms; then seq 0 at 1.010 s contradicts only seq 1000..1009, which
  // have left the history.
  for (int i = 0; i < 2 * SecondSenderEvidence::kHistory; ++i) evidence.hear(1000 + i, 1'000'000 + i * 1000, now += kPeriod);
  evidence.hear(0, 1'000'000 + 10 * 1000, now += kPeriod);
  EXPECT_EQ(evidence.contradictions(), 0) << "seq 1000..1009 have left the history";
  evidence.hear(1, 1'000'000 + (SecondSenderEvidence::kHistory + 70) * 1000, now += kPeriod);
  EXPECT_EQ(evidence.contradictions(), 1) << "it is newer than seq 1000 + 127, in the history";
}

}  // namespace
}  // namespace esm
