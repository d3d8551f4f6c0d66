#pragma once
// Which robot poses esm-vision renders (render source). A frame is rendered on a pose's arrival: at a
// fixed rate, on the first pose to arrive after the camera period begins (one that came earlier is
// older than the next one will be, and is superseded); at --rate 0, on the newest pose that came in
// while the last frame was processed. The image is stamped with the pose's utime, so a pose that
// waits for its render is latency (age_ns).
//
// A pose no newer than one already taken in (a copy, a reordered one, or a second sender's whose clock
// lags) is not rendered: its image would be stamped before one already sent, and the controller would
// refuse it as older.
//
// Two senders of poses (two simulators started on one LCM URL by mistake) would make vision render
// whichever pose came last, interleaving two cameras' views. Each valid pose's (seq, utime) goes to
// SecondSenderEvidence (second_sender.hpp); while two senders are heard no pose is rendered, so no
// FEATURES go out and the controller's stale rule commands zero.

#include <cstdint>
#include <optional>
#include <string_view>

#include <Eigen/Geometry>

#include "esm/rendered_source.hpp"
#include "esm/second_sender.hpp"

namespace esm {

class PoseIntake {
 public:
  enum class Verdict : std::uint8_t { accepted, invalid, older, second_sender };

  // T_world_camera: the message's pose, nullopt when it holds none (pose_from_message refused it).
  // arrival_ns: when it arrived, on vision's monotonic clock.
  Verdict offer(const std::optional<Eigen::Isometry3d>& T_world_camera, std::int64_t seq, std::int64_t utime,
                std::int64_t arrival_ns);
  // A camera period begins: a pose still waiting is older than the next one will be.
  void period_begins();
  bool waiting() const { return fresh_.has_value(); }
  // The waiting pose, handed out once; now_ns: vision's monotonic clock.
  std::optional<RenderedSource::StampedPose> take(std::int64_t now_ns);
  // ns from the arrival of the last pose handed out to the moment it was handed out; -1 before any.
  std::int64_t age_ns() const { return age_ns_; }

  std::int64_t refused() const { return refused_; }        // invalid poses
  // Valid poses not rendered because of a newer one: replaced while waiting, or older when they came.
  std::int64_t superseded() const { return superseded_; }
  // Valid poses refused because two senders publish them: those heard while two senders are, and
  // the one waiting for its render when they are found.
  std::int64_t second_sender() const { return second_sender_; }

 private:
  std::optional<RenderedSource::StampedPose> fresh_;
  std::int64_t arrival_ns_ = 0, age_ns_ = -1;
  bool any_ = false;
  std::int64_t newest_utime_ = 0;  // of the poses taken in
  std::int64_t refused_ = 0, superseded_ = 0, second_sender_ = 0;
  SecondSenderEvidence evidence_;
};

std::string_view describe(PoseIntake::Verdict verdict);

}  // namespace esm
