// The simulated camera: moves as commanded, in its own frame, and stops when the commands stop.
#include <gtest/gtest.h>

#include <cmath>

#include "esm/camera_kinematics.hpp"
#include "esm/visibility_monitor.hpp"

namespace esm {
namespace {

constexpr std::int64_t kWatchdogUs = 100'000;

Twist twist(double vx, double vy, double vz, double wx, double wy, double wz) {
  return (Twist() << vx, vy, vz, wx, wy, wz).finished();
}

TEST(CameraKinematics, IntegratesTheTwistInTheCurrentCameraFrame) {
  const Eigen::Isometry3d start = pose_from_vector(twist(0, 0, -1, 0, 0, M_PI / 2));
  CameraKinematics k(start, kWatchdogUs);
  const Twist xi = twist(0.1, 0, 0, 0, 0, 0.5);
  k.command(xi, 0);
  Eigen::Isometry3d expected = start;
  for (int i = 1; i <= 50; ++i) {
    k.step(0.001, i * 1000);
    expected = integrate_twist(expected, xi, 0.001);
  }
  EXPECT_TRUE(k.pose().isApprox(expected, 1e-12));
  // Rotated by pi/2 about z, the camera's x axis is the world's y: moving along x moves it along world y.
  EXPECT_GT(k.pose().translation().y(), 0.004);
  EXPECT_NEAR(k.pose().translation().x(), 0.0, 2e-4);
}

TEST(CameraKinematics, WatchdogStopsTheCameraWhenTwistsStop) {
  CameraKinematics k(Eigen::Isometry3d::Identity(), kWatchdogUs);
  k.command(twist(0, 0, 0.2, 0, 0, 0), 0);
  std::int64_t t = 0;
  for (; t <= kWatchdogUs; t += 1000) k.step(0.001, t);
  EXPECT_FALSE(k.watchdog_tripped());
  const Eigen::Vector3d at_timeout = k.pose().translation();
  for (t = kWatchdogUs + 1000; t < 3 * kWatchdogUs; t += 1000) k.step(0.001, t);
  EXPECT_TRUE(k.watchdog_tripped());
  EXPECT_TRUE(k.applied().isZero(0.0));
  EXPECT_EQ(k.pose().translation(), at_timeout);
  EXPECT_EQ(k.watchdog_trips(), 1);

  k.command(twist(0, 0, 0.2, 0, 0, 0), t);
  k.step(0.001, t + 1000);
  EXPECT_FALSE(k.watchdog_tripped());
  EXPECT_GT(k.pose().translation().z(), at_timeout.z());
}

TEST(CameraKinematics, AtRestBeforeTheFirstCommandWithoutTrippingTheWatchdog) {
  CameraKinematics k(Eigen::Isometry3d::Identity(), kWatchdogUs);
  k.step(0.001, 10 * kWatchdogUs);
  EXPECT_FALSE(k.watchdog_tripped());
  EXPECT_TRUE(k.pose().isApprox(Eigen::Isometry3d::Identity()));
}

TEST(CameraKinematics, RefusesANonFiniteTwistAndStops) {
  CameraKinematics k(Eigen::Isometry3d::Identity(), kWatchdogUs);
  k.command(twist(0.1, 0, 0, 0, 0, 0), 0);
  k.step(0.001, 1000);
  const Eigen::Isometry3d before = k.pose();
  k.command(twist(std::nan(""), 0, 0, 0, 0, 0), 2000);
  k.step(0.001, 3000);
  EXPECT_EQ(k.refused_twists(), 1);
  EXPECT_TRUE(k.pose().matrix().allFinite());
  EXPECT_TRUE(k.pose().isApprox(before, 0.0));
}

TEST(VisibilityMonitor, ReportsCornersThatLeaveTheImageOrGoBehindTheCamera) {
  Scene scene;
  scene.tags.push_back({"tag36h11", 0, 0.2, Eigen::Isometry3d::Identity()});
  VisibilityMonitor monitor(scene);
  EXPECT_TRUE(monitor.update(pose_from_vector(twist(0, 0, -1, 0, 0, 0))).empty());
  EXPECT_EQ(monitor.visible(), 4);
  // Slid left until the tag's corners 1 and 2 (x = +0.1) leave the image: the half-width at 1 m is 0.53 m.
  const auto out = monitor.update(pose_from_vector(twist(-0.55, 0, -1, 0, 0, 0)));
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(monitor.went_outside(), 2);
  EXPECT_NE(describe(out.front()).find("out of the image"), std::string::npos) << describe(out.front());
  // Past the tag's plane: every corner behind the camera.
  monitor.update(pose_from_vector(twist(0, 0, 1, 0, 0, 0)));
  EXPECT_EQ(monitor.went_behind(), 4);
  EXPECT_EQ(monitor.visible(), 0);
}

}  // namespace
}  // namespace esm
