#include "esm/pose_intake.hpp"

#include <utility>

namespace esm {

PoseIntake::Verdict PoseIntake::offer(const std::optional<Eigen::Isometry3d>& T_world_camera, std::int64_t seq,
                                      std::int64_t utime, std::int64_t arrival_ns) {
  if (!T_world_camera) {
    ++refused_;
    return Verdict::invalid;
  }
  if (evidence_.hear(seq, utime, arrival_ns)) {
    ++second_sender_;
    if (fresh_) {
      ++second_sender_;  // from either sender: not rendered either
      fresh_.reset();
    }
    return Verdict::second_sender;
  }
  if (any_ && utime <= newest_utime_) {
    ++superseded_;
    return Verdict::older;
  }
  any_ = true;
  newest_utime_ = utime;
  if (fresh_) ++superseded_;
  fresh_ = RenderedSource::StampedPose{*T_world_camera, utime};
  arrival_ns_ = arrival_ns;
  return Verdict::accepted;
}

void PoseIntake::period_begins() {
  if (!fresh_) return;
  ++superseded_;
  fresh_.reset();
}

std::optional<RenderedSource::StampedPose> PoseIntake::take(std::int64_t now_ns) {
  if (fresh_) age_ns_ = now_ns - arrival_ns_;
  return std::exchange(fresh_, std::nullopt);
}

std::string_view describe(PoseIntake::Verdict verdict) {
  switch (verdict) {
    case PoseIntake::Verdict::accepted: return "a pose to render";
    case PoseIntake::Verdict::invalid: return "an invalid camera pose (non-finite, not a rotation, too far)";
    case PoseIntake::Verdict::older: return "a pose no newer than one already taken in (copied, reordered or lagging)";
    case PoseIntake::Verdict::second_sender:
      return "two senders publish CAMERA_POSE (two simulators on one LCM URL?): rendering neither";
  }
  return "unknown verdict";
}

}  // namespace esm
