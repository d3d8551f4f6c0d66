#include "esm/second_sender.hpp"

#include <algorithm>
#include <cstddef>

namespace esm {

bool SecondSenderEvidence::contradicts_history(std::int64_t seq, std::int64_t utime) const {
  for (int i = 0; i < history_size_; ++i) {
    const Heard& h = history_[static_cast<std::size_t>(i)];
    const bool opposite = (seq > h.seq && utime < h.utime) || (seq < h.seq && utime > h.utime);
    if (opposite || (seq == h.seq && utime != h.utime)) return true;
  }
  return false;
}

void SecondSenderEvidence::remember(std::int64_t seq, std::int64_t utime) {
  history_[static_cast<std::size_t>(history_next_)] = Heard{seq, utime};
  history_next_ = (history_next_ + 1) % kHistory;
  history_size_ = std::min(history_size_ + 1, kHistory);
}

bool SecondSenderEvidence::hear(std::int64_t seq, std::int64_t utime, std::int64_t now_ns) {
  if (contradicts_history(seq, utime)) {
    ++contradictions_;
    if (any_evidence_ && now_ns - evidence_ns_ < kWindowNs) {
      conflict_until_ns_ = now_ns + kWindowNs;
    } else {
      history_size_ = history_next_ = 0;  // perhaps a restart: the messages before it say nothing more
    }
    any_evidence_ = true;
    evidence_ns_ = now_ns;
  }
  remember(seq, utime);
  if (!two_senders(now_ns)) return false;
  ++refused_;
  return true;
}

}  // namespace esm
