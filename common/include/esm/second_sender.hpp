#pragma once
// Whether one stream of (seq, utime) messages comes from two senders: two systems started on one LCM
// URL by mistake (two visions both publishing FEATURES for camera 0, two simulators both publishing
// CAMERA_POSE). No I/O, and nothing is allocated after construction.
//
// One sender's messages are co-monotonic: a higher seq always has a later utime, and one seq has one
// utime, however its messages are dropped, duplicated, reordered or delayed. A message that
// contradicts one of the last kHistory messages heard (the same seq with another utime, or seq and
// utime going strictly opposite ways) is evidence of a second sender. A sender that restarts from
// seq 0 gives one, after which the messages before it are forgotten; a second evidence within
// kWindowNs means two senders. Then every message is refused until a whole window passes without
// evidence: the stream is a mix of two senders', and following either would be a guess. Comparing
// with a history, not only the newest message, also catches a second sender whose messages all lag
// the first's (each is older than the newest, but newer than an earlier one with a higher seq).
//
// Only the sender's own utimes are compared with each other; the window is measured on the
// receiver's monotonic clock.

#include <array>
#include <cstdint>

namespace esm {

class SecondSenderEvidence {
 public:
  static constexpr std::int64_t kWindowNs = 1'000'000'000;
  // Messages: 2 s of a 30 Hz camera, 0.2 s of a sender flooding at 10x that: longer than a loaded
  // machine's image -> features latency (75 ms measured), so a flooder stamping its frames on arrival
  // still has frames stamped before the late camera frame's exposure in the history.
  static constexpr int kHistory = 64;

  // Judges one message heard at now_ns (the receiver's monotonic clock) and remembers it. Returns
  // whether two senders are heard at now_ns, i.e. whether the message must be refused; those are
  // counted (refused()).
  bool hear(std::int64_t seq, std::int64_t utime, std::int64_t now_ns);
  // Whether two senders were heard within the last window, at now_ns.
  bool two_senders(std::int64_t now_ns) const { return now_ns < conflict_until_ns_; }
  // Until when (the receiver's monotonic clock) messages are refused; 0 before any conflict.
  std::int64_t until_ns() const { return conflict_until_ns_; }
  // Messages heard while two senders were (hear() returned true).
  std::int64_t refused() const { return refused_; }
  // Messages that contradicted the history (a restart gives one).
  std::int64_t contradictions() const { return contradictions_; }

 private:
  struct Heard {
    std::int64_t seq, utime;
  };
  bool contradicts_history(std::int64_t seq, std::int64_t utime) const;
  void remember(std::int64_t seq, std::int64_t utime);

  std::array<Heard, kHistory> history_{};
  int history_size_ = 0, history_next_ = 0;
  bool any_evidence_ = false;
  std::int64_t evidence_ns_ = 0, conflict_until_ns_ = 0;
  std::int64_t refused_ = 0, contradictions_ = 0;
};

}  // namespace esm
