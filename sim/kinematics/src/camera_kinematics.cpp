#include "esm/camera_kinematics.hpp"

namespace esm {

CameraKinematics::CameraKinematics(const Eigen::Isometry3d& T_world_camera, std::int64_t watchdog_timeout_us)
    : pose_(T_world_camera), timeout_us_(watchdog_timeout_us) {}

void CameraKinematics::command(const Twist& twist, std::int64_t now_us) {
  if (!twist.allFinite()) {
    ++refused_;
    commanded_.setZero();
  } else {
    commanded_ = twist;
  }
  last_command_us_ = now_us;
  ever_commanded_ = true;
}

void CameraKinematics::step(double dt, std::int64_t now_us) {
  const bool fresh = ever_commanded_ && now_us - last_command_us_ <= timeout_us_;
  // Before the first command the camera is at rest by definition, not stopped by the watchdog.
  const bool trips = ever_commanded_ && !fresh;
  if (trips && !tripped_) ++trips_;
  tripped_ = trips;
  applied_ = fresh ? commanded_ : Twist::Zero();
  if (!applied_.isZero(0.0)) pose_ = integrate_twist(pose_, applied_, dt);
}

}  // namespace esm
