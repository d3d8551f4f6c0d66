#pragma once
// A camera that moves with the latest commanded twist: T_world_camera <- T * exp(xi dt) (se3.hpp),
// the twist in the current camera frame. A watchdog stops it when the commands stop: a twist older
// than watchdog_timeout is replaced by zero, so a dead controller cannot leave the robot moving.
//
// Times are int64 microseconds on one clock chosen by the caller; the class never reads a clock.

#include <cstdint>

#include <Eigen/Geometry>

#include "esm/se3.hpp"

namespace esm {

class CameraKinematics {
 public:
  CameraKinematics(const Eigen::Isometry3d& T_world_camera, std::int64_t watchdog_timeout_us);

  // A new twist, received at now_us. A non-finite twist is refused (the camera stops) and counted.
  void command(const Twist& twist, std::int64_t now_us);

  // Moves the camera over dt seconds ending at now_us, with the twist in force at now_us.
  void step(double dt, std::int64_t now_us);

  const Eigen::Isometry3d& pose() const { return pose_; }
  // The twist the last step applied: zero when the watchdog has tripped.
  const Twist& applied() const { return applied_; }
  bool watchdog_tripped() const { return tripped_; }
  // Times the watchdog has stopped the camera, and non-finite twists refused.
  std::int64_t watchdog_trips() const { return trips_; }
  std::int64_t refused_twists() const { return refused_; }

 private:
  Eigen::Isometry3d pose_;
  std::int64_t timeout_us_;
  Twist commanded_ = Twist::Zero();
  Twist applied_ = Twist::Zero();
  std::int64_t last_command_us_ = 0;
  bool ever_commanded_ = false;
  bool tripped_ = false;
  std::int64_t trips_ = 0;
  std::int64_t refused_ = 0;
};

}  // namespace esm
