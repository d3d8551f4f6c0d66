// Which CAMERA_POSE messages esm-vision renders: the newest valid one, once; none while two senders
// (two simulators on one URL) publish poses.
#include "esm/pose_intake.hpp"

#include <gtest/gtest.h>

namespace esm {
namespace {

constexpr std::int64_t kNow = 5'000'000'000;  // ns, vision's monotonic clock
constexpr std::int64_t kPeriod = 5'000'000;   // ns and us/1000: a simulator publishing at 200 Hz

Eigen::Isometry3d at(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0.0, -1.0);
  return T;
}

TEST(PoseIntake, TheNewestValidPoseIsRenderedOnceWithItsUtimeAndAge) {
  PoseIntake intake;
  EXPECT_EQ(intake.offer(at(0.1), 1, 1'000'000, kNow), PoseIntake::Verdict::accepted);
  EXPECT_EQ(intake.offer(at(0.2), 2, 1'005'000, kNow + kPeriod), PoseIntake::Verdict::accepted);
  const auto pose = intake.take(kNow + kPeriod + 300'000);
  ASSERT_TRUE(pose);
  EXPECT_DOUBLE_EQ(pose->T_world_camera.translation().x(), 0.2);
  EXPECT_EQ(pose->utime, 1'005'000);
  EXPECT_EQ(intake.age_ns(), 300'000);
  EXPECT_FALSE(intake.take(kNow + 2 * kPeriod)) << "handed out once";
  EXPECT_EQ(intake.superseded(), 1);
}

TEST(PoseIntake, APoseWaitingWhenACameraPeriodBeginsIsSuperseded) {
  PoseIntake intake;
  intake.offer(at(0.1), 1, 1'000'000, kNow);
  intake.period_begins();
  EXPECT_FALSE(intake.waiting());
  EXPECT_EQ(intake.superseded(), 1);
}

TEST(PoseIntake, AnInvalidPoseIsRefusedAndCountedAndTheWaitingOneKept) {
  PoseIntake intake;
  intake.offer(at(0.1), 1, 1'000'000, kNow);
  EXPECT_EQ(intake.offer(std::nullopt, 2, 1'005'000, kNow + kPeriod), PoseIntake::Verdict::invalid);
  EXPECT_EQ(intake.refused(), 1);
  EXPECT_TRUE(intake.waiting());
}

TEST(PoseIntake, APoseNoNewerThanOneAlreadyTakenInIsNotRendered) {
  PoseIntake intake;
  intake.offer(at(0.1), 7, 1'005'000, kNow);
  ASSERT_TRUE(intake.take(kNow + kPeriod));
  EXPECT_EQ(intake.offer(at(0.1), 7, 1'005'000, kNow + kPeriod), PoseIntake::Verdict::older) << "a copy";
  EXPECT_EQ(intake.offer(at(0.2), 6, 1'000'000, kNow + kPeriod), PoseIntake::Verdict::older) << "reordered";
  EXPECT_FALSE(intake.waiting());
  EXPECT_EQ(intake.superseded(), 2);
  EXPECT_EQ(intake.offer(at(0.3), 8, 1'010'000, kNow + 2 * kPeriod), PoseIntake::Verdict::accepted);
  EXPECT_EQ(intake.second_sender(), 0) << "one contradiction is no second sender";
}

TEST(PoseIntake, ASimulatorThatRestartsIsFollowed) {
  PoseIntake intake;
  std::int64_t now = kNow, utime = 1'000'000;
  for (int seq = 9000; seq < 9100; ++seq) intake.offer(at(0.1), seq, utime += 5000, now += kPeriod);
  for (int seq = 0; seq < 400; ++seq) {
    EXPECT_EQ(intake.offer(at(0.2), seq, utime += 5000, now += kPeriod), PoseIntake::Verdict::accepted) << seq;
  }
  EXPECT_EQ(intake.second_sender(), 0);
}

// Sim A has run for a while (seq from 9000, at x = 0.1); sim B starts on the same URL (seq from 0,
// at x = 0.5); both publish at 200 Hz.
TEST(PoseIntake, WhileTwoSimulatorsPublishPosesNoneIsRendered) {
  PoseIntake intake;
  std::int64_t now = kNow, utime = 1'000'000, a = 9000, b = 0;
  for (int i = 0; i < 100; ++i) intake.offer(at(0.1), a++, utime += 5000, now += kPeriod);
  ASSERT_TRUE(intake.waiting());
  EXPECT_EQ(intake.offer(at(0.5), b++, utime += 2500, now += kPeriod / 2), PoseIntake::Verdict::accepted)
      << "one contradiction: perhaps A restarted";
  EXPECT_EQ(intake.offer(at(0.1), a++, utime += 2500, now += kPeriod / 2), PoseIntake::Verdict::accepted);
  EXPECT_EQ(intake.offer(at(0.5), b++, utime += 2500, now += kPeriod / 2), PoseIntake::Verdict::second_sender)
      << "the second, 5 ms after the first";
  EXPECT_FALSE(intake.waiting()) << "the pose waiting for its render may be either's";
  EXPECT_EQ(intake.second_sender(), 2);
  int rendered = 0;
  for (int i = 0; i < 400; ++i) {  // two seconds of both, a camera period every 33 ms
    EXPECT_EQ(intake.offer(at(0.1), a++, utime += 2500, now += kPeriod / 2), PoseIntake::Verdict::second_sender);
    EXPECT_EQ(intake.offer(at(0.5), b++, utime += 2500, now += kPeriod / 2), PoseIntake::Verdict::second_sender);
    if (i % 7 == 0) rendered += intake.take(now) ? 1 : 0;
  }
  EXPECT_EQ(rendered, 0);
  EXPECT_EQ(intake.second_sender(), 802);
  // B stops: A alone is rendered again once a whole window has passed without evidence.
  const std::int64_t last_evidence = now;
  while (now + kPeriod < last_evidence + SecondSenderEvidence::kWindowNs) {
    EXPECT_EQ(intake.offer(at(0.1), a++, utime += 5000, now += kPeriod), PoseIntake::Verdict::second_sender);
  }
  EXPECT_FALSE(intake.take(now));
  EXPECT_EQ(intake.offer(at(0.1), a++, utime += 5000, last_evidence + SecondSenderEvidence::kWindowNs),
            PoseIntake::Verdict::accepted);
  EXPECT_TRUE(intake.take(last_evidence + SecondSenderEvidence::kWindowNs));
  EXPECT_EQ(intake.refused(), 0);
}

}  // namespace
}  // namespace esm
