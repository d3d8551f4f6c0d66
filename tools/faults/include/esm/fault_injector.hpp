#pragma once
// The faults esm-fault-proxy puts between two LCM URLs, decided per message from one seeded random
// stream so that a run can be repeated: drop, duplicate, reorder (hold one message back until the
// next on its channel has gone out), delay (fixed plus uniform jitter) and flood (every message sent
// N times). No I/O: the proxy offers each message it hears and publishes what pop_due() hands back.
//
// Memory is bounded: at most `queue_messages` messages and `queue_bytes` bytes wait at any time
// (delayed, held or duplicated). A message that does not fit is dropped and counted as `overflowed`,
// never queued: under a flood the newest messages are the ones lost, the queued ones keep their order.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace esm {

struct FaultConfig {
  double drop = 0.0;       // probability that a message is not forwarded
  double duplicate = 0.0;  // probability that a forwarded message is sent twice
  double reorder = 0.0;    // probability that a message is held and sent after the next on its channel
  double delay_ms = 0.0;   // fixed delay of every message, ms
  double jitter_ms = 0.0;  // plus a uniform delay in [0, jitter_ms), ms (jitter reorders messages too)
  int copies = 1;          // every forwarded message is sent this many times (a flood at N x the rate)
  double hold_limit_ms = 1000.0;  // a held message goes out alone if no next one comes within this
  std::uint64_t seed = 1;
  std::size_t queue_messages = 4096;
  std::size_t queue_bytes = 64u << 20;
};

// Throws std::invalid_argument naming the first bad field.
void validate(const FaultConfig& config);

struct FaultCounts {
  std::int64_t received = 0;    // messages offered
  std::int64_t sent = 0;        // messages handed out by pop_due (copies and duplicates included)
  std::int64_t dropped = 0;     // by --drop
  std::int64_t duplicated = 0;  // by --duplicate (one extra send each)
  std::int64_t reordered = 0;   // held back behind the next message of their channel
  std::int64_t held_alone = 0;  // held, but no next message came within hold_limit_ms
  std::int64_t overflowed = 0;  // did not fit in the bounded queue: not forwarded
};

struct OutgoingMessage {
  std::string channel;
  std::vector<std::uint8_t> data;
};

class FaultInjector {
 public:
  explicit FaultInjector(const FaultConfig& config);  // validates

  // One message heard at now_ns (any monotonic clock, ns).
  void offer(std::string_view channel, std::span<const std::uint8_t> data, std::int64_t now_ns);
  // The next message due at or before now_ns, in due order (ties in the order they were queued).
  std::optional<OutgoingMessage> pop_due(std::int64_t now_ns);
  // When the next queued message falls due; nullopt when nothing waits.
  std::optional<std::int64_t> next_due() const;
  std::size_t queued() const { return queue_.size() + (held_ ? 1 : 0); }
  const FaultCounts& counts() const { return counts_; }

 private:
  struct Entry {
    std::int64_t due_ns;
    std::uint64_t order;
    OutgoingMessage message;
  };
  static bool later(const Entry& a, const Entry& b);  // the heap's order: the earliest due on top
  bool fits(std::size_t bytes, std::size_t messages) const;
  void enqueue(OutgoingMessage message, std::int64_t due_ns, int times);
  void release_expired_hold(std::int64_t now_ns);
  std::int64_t delay_ns();
  bool chance(double p) { return p > 0.0 && uniform_(rng_) < p; }

  FaultConfig config_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::vector<Entry> queue_;  // a min-heap on (due_ns, order)
  struct Held {
    std::int64_t alone_ns;  // when it goes out alone if no next message came
    int times;              // its copies
    OutgoingMessage message;
  };
  std::optional<Held> held_;  // the message held back for a reorder
  std::uint64_t next_order_ = 0;
  std::size_t queued_bytes_ = 0;
  FaultCounts counts_;
};

}  // namespace esm
