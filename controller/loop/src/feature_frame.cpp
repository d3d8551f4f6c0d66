#include "esm/feature_frame.hpp"

namespace esm {

std::string_view describe(FrameProblem problem) {
  switch (problem) {
    case FrameProblem::none: return "ok";
    case FrameProblem::negative_count: return "malformed features: n is negative";
    case FrameProblem::count_mismatch: return "malformed features: n disagrees with the number of points sent";
    case FrameProblem::too_many_points: return "malformed features: more points than --max-points";
    case FrameProblem::bad_corner: return "malformed features: a corner index outside 0..3";
    case FrameProblem::duplicate_key: return "malformed features: a (tag id, corner) listed twice";
    case FrameProblem::non_finite: return "invalid features: NaN or infinity in a coordinate or a depth";
    case FrameProblem::non_positive_depth: return "invalid features: a depth is zero or negative";
    case FrameProblem::out_of_range: return "invalid features: a point no camera could see (depth, angle or pixel)";
  }
  return "unknown problem";
}

NewFrameFilter::Verdict NewFrameFilter::check(int camera_id, std::int64_t seq, std::int64_t utime, std::int64_t now_ns) {
  if (camera_id != camera_id_) {
    ++refused_;
    return Verdict::other_camera;
  }
  if (any_ && seq == seq_ && utime == utime_) {
    ++refused_;
    return Verdict::repeated;
  }
  const bool two_senders = evidence_.hear(seq, utime, now_ns);
  const bool newer = !any_ || (utime > utime_ && seq != seq_);
  // Followed through a conflict too, so that each sender's next frame is judged against the other's.
  if (newer) {
    any_ = true;
    seq_ = seq;
    utime_ = utime;
  }
  Verdict verdict = newer ? Verdict::accepted : Verdict::older;
  if (two_senders) verdict = Verdict::second_sender;
  if (verdict != Verdict::accepted) ++refused_;
  return verdict;
}

std::string_view describe(NewFrameFilter::Verdict verdict) {
  switch (verdict) {
    case NewFrameFilter::Verdict::accepted: return "a new image";
    case NewFrameFilter::Verdict::repeated: return "the same image sent again";
    case NewFrameFilter::Verdict::older: return "not newer than the last image (replayed or reordered)";
    case NewFrameFilter::Verdict::other_camera: return "from another camera";
    case NewFrameFilter::Verdict::second_sender:
      return "two senders publish frames for this camera (two systems on one LCM URL?): following neither";
  }
  return "unknown verdict";
}

}  // namespace esm
