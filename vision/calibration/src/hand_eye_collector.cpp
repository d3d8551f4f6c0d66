#include "esm/hand_eye_collector.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace esm {

std::optional<Eigen::Isometry3d> flange_pose_from_joint_state(const double (&p)[3], const double (&q)[4],
                                                              std::string* problem) {
  auto refuse = [&](const char* why) -> std::optional<Eigen::Isometry3d> {
    if (problem) *problem = why;
    return std::nullopt;
  };
  for (double v : p) {
    if (!std::isfinite(v)) return refuse("flange_position is not finite");
  }
  for (double v : q) {
    if (!std::isfinite(v)) return refuse("flange_orientation is not finite");
  }
  const Eigen::Quaterniond quaternion(q[0], q[1], q[2], q[3]);
  if (std::abs(quaternion.norm() - 1.0) > 1e-3) return refuse("flange_orientation is not a unit quaternion");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = quaternion.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

void validate(const HandEyeCollectorOptions& o) {
  if (!(o.settle_s > 0.0)) throw std::invalid_argument("collect: settle_s must be > 0");
  if (!(o.still_translation_m > 0.0) || !(o.still_rotation_deg > 0.0)) {
    throw std::invalid_argument("collect: the stillness tolerances must be > 0");
  }
  if (!(o.max_flange_age_s > 0.0)) throw std::invalid_argument("collect: max_flange_age_s must be > 0");
  if (!(o.min_motion_translation_m >= 0.0) || !(o.min_motion_rotation_deg >= 0.0)) {
    throw std::invalid_argument("collect: the minimum motions must be >= 0");
  }
}

std::string_view describe(CollectStatus status) {
  switch (status) {
    case CollectStatus::recorded: return "recorded";
    case CollectStatus::arm_moving: return "arm moving";
    case CollectStatus::no_flange_pose: return "no recent flange pose";
    case CollectStatus::same_place: return "arm not moved since the last sample";
  }
  return "?";
}

namespace {

double angle_deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi; }

}  // namespace

HandEyeCollector::HandEyeCollector(const HandEyeCollectorOptions& options) : options_(options) { validate(options_); }

void HandEyeCollector::add_flange_pose(double time_s, const Eigen::Isometry3d& T_base_flange) {
  // A clock that went backwards (a replayed log restarting) starts the window afresh.
  if (!flange_.empty() && time_s < flange_.back().time_s) flange_.clear();
  flange_.push_back({time_s, T_base_flange});
  // Keep one pose older than the window, so that the window is known to be covered.
  while (flange_.size() > 2 && flange_[1].time_s <= time_s - options_.settle_s) flange_.pop_front();
}

CollectStatus HandEyeCollector::add_target_pose(double time_s, const Eigen::Isometry3d& T_camera_target) {
  if (flange_.empty() || time_s - flange_.back().time_s > options_.max_flange_age_s ||
      time_s < flange_.front().time_s) {
    return CollectStatus::no_flange_pose;
  }
  if (flange_.back().time_s - flange_.front().time_s < options_.settle_s) return CollectStatus::arm_moving;
  const Eigen::Isometry3d& now = flange_.back().T;
  for (const Stamped& s : flange_) {
    if ((s.T.translation() - now.translation()).norm() > options_.still_translation_m ||
        angle_deg(s.T.linear().transpose() * now.linear()) > options_.still_rotation_deg) {
      return CollectStatus::arm_moving;
    }
  }
  if (!samples_.empty()) {
    const Eigen::Isometry3d& last = samples_.back().T_base_flange;
    if ((last.translation() - now.translation()).norm() < options_.min_motion_translation_m &&
        angle_deg(last.linear().transpose() * now.linear()) < options_.min_motion_rotation_deg) {
      return CollectStatus::same_place;
    }
  }
  samples_.push_back({now, T_camera_target});
  return CollectStatus::recorded;
}

}  // namespace esm
