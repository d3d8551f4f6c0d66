#pragma once
// One features message, copied into fixed-capacity storage so that the control loop never allocates.
// The LCM thread fills a frame from each message (features_message.hpp) and hands it to the loop;
// a message that contradicts itself becomes a frame with a problem, which commands zero.

#include <array>
#include <cstdint>
#include <string_view>

#include "esm/feature_point.hpp"

namespace esm {

// Points one frame can hold: 64 tags. The configured limit (ControllerConfig::max_points) is lower.
inline constexpr int kFrameCapacity = 256;

enum class FrameProblem {
  none,
  negative_count,      // n < 0
  count_mismatch,      // n disagrees with the number of points sent
  too_many_points,     // more points than the controller accepts
  bad_corner,          // a corner index outside 0..3
  duplicate_key,       // two points with the same (tag id, corner)
  non_finite,          // NaN or infinity in a coordinate or a depth
  non_positive_depth,  // Z <= 0
  out_of_range,        // a point no camera could see (feature_point.hpp's limits)
};

std::string_view describe(FrameProblem problem);

struct FeatureFrame {
  std::int64_t seq = -1;
  std::int64_t utime = 0;       // us, the image's exposure
  std::int64_t arrival_ns = 0;  // CLOCK_MONOTONIC, when the controller received it
  int camera_id = 0;
  int n = 0;                    // points held; 0 when the message was refused
  int sent = 0;                 // points the message announced
  FrameProblem problem = FrameProblem::none;
  std::array<FeaturePoint, kFrameCapacity> points{};
};

// Which arriving frames are new images. A frame re-sent with the same (seq, utime), a replayed older
// one, or one from another camera is not: it must neither be stepped nor refresh the staleness clock,
// or a stuck or replaying publisher would keep the last twist alive. A frame is new when its utime
// (the sender's clock, compared only with that sender's earlier utimes) advances past the last
// accepted frame's and its seq differs from it; a sender that restarts counts from seq 0 again, with
// later utimes, and is accepted.
//
// Two senders for one camera (two systems started on one URL by mistake: two visions, both camera 0)
// interleave two seq counters. One sender's frames are co-monotonic: a higher seq always has a later
// utime, and one seq has one utime, however its frames are dropped, duplicated, reordered or delayed.
// A frame that contradicts one of the last kSecondSenderHistory frames heard (the same seq with
// another utime, or seq and utime going strictly opposite ways) is evidence of a second sender. A
// sender that restarts from seq 0 gives one, after which the frames before it are forgotten; a second
// evidence within kSecondSenderWindow means two senders. Then every frame of the camera is refused
// (second_sender) until a whole window passes without evidence: the frames are a mix of two cameras'
// views, and following either would be a guess. The controller then commands zero and says why
// (twist_t STATUS_TWO_SENDERS). Comparing with a history, not only the newest frame, also catches a
// second sender whose frames all lag the first's (each is older than the newest, but newer than an
// earlier frame with a higher seq).
class NewFrameFilter {
 public:
  enum class Verdict : std::uint8_t { accepted, repeated, older, other_camera, second_sender };
  static constexpr std::int64_t kSecondSenderWindow = 1'000'000'000;  // ns
  // Frames: 2 s of a 30 Hz camera, 0.2 s of a sender flooding at 10x that: longer than a loaded
  // machine's image -> features latency (75 ms measured), so a flooder stamping its frames on arrival
  // still has frames stamped before the late camera frame's exposure in the history.
  static constexpr int kSecondSenderHistory = 64;

  // camera_id: the one camera followed; frames of any other are refused.
  explicit NewFrameFilter(int camera_id = 0) : camera_id_(camera_id) {}
  // now_ns: the receiver's monotonic clock at the frame's arrival.
  Verdict check(int camera_id, std::int64_t seq, std::int64_t utime, std::int64_t now_ns);
  std::int64_t refused() const { return refused_; }
  // Whether two senders were heard within the last window, at now_ns (the receiver's monotonic clock).
  bool second_sender(std::int64_t now_ns) const { return now_ns < conflict_until_ns_; }
  // Until when (the receiver's monotonic clock) frames are refused as second_sender; 0 before any.
  std::int64_t second_sender_until_ns() const { return conflict_until_ns_; }
  std::int64_t second_sender_frames() const { return second_sender_frames_; }

 private:
  int camera_id_;
  bool any_ = false;
  std::int64_t seq_ = 0, utime_ = 0;  // the newest frame heard from any sender
  std::int64_t refused_ = 0;
  struct Heard {
    std::int64_t seq, utime;
  };
  bool contradicts_history(std::int64_t seq, std::int64_t utime) const;
  void remember(std::int64_t seq, std::int64_t utime);
  std::array<Heard, kSecondSenderHistory> history_{};
  int history_size_ = 0, history_next_ = 0;
  bool any_evidence_ = false;
  std::int64_t evidence_ns_ = 0, conflict_until_ns_ = 0;
  std::int64_t second_sender_frames_ = 0;
};
std::string_view describe(NewFrameFilter::Verdict verdict);

// The same image: stepping twice on one frame would advance the quasi-Newton laws' memory twice.
inline bool same_image(const FeatureFrame& a, std::int64_t seq, std::int64_t utime) {
  return a.seq == seq && a.utime == utime;
}

}  // namespace esm
