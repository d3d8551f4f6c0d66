#include "esm/fault_injector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace esm {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("fault injector: " + what);
}

bool probability(double p) { return p >= 0.0 && p <= 1.0; }

std::int64_t ns_from_ms(double ms) { return static_cast<std::int64_t>(std::llround(ms * 1e6)); }

}  // namespace

void validate(const FaultConfig& c) {
  require(probability(c.drop), "drop must be a probability in [0, 1]");
  require(probability(c.duplicate), "duplicate must be a probability in [0, 1]");
  require(probability(c.reorder), "reorder must be a probability in [0, 1]");
  require(std::isfinite(c.delay_ms) && c.delay_ms >= 0.0 && c.delay_ms <= 10'000.0, "delay must be in [0, 10000] ms");
  require(std::isfinite(c.jitter_ms) && c.jitter_ms >= 0.0 && c.jitter_ms <= 10'000.0, "jitter must be in [0, 10000] ms");
  require(std::isfinite(c.hold_limit_ms) && c.hold_limit_ms > 0.0 && c.hold_limit_ms <= 10'000.0,
          "hold limit must be in (0, 10000] ms");
  require(c.copies >= 1 && c.copies <= 100, "copies must be in 1..100");
  require(c.queue_messages >= 1, "the queue must hold at least one message");
  require(c.queue_bytes >= 1, "the queue must hold at least one byte");
}

FaultInjector::FaultInjector(const FaultConfig& config) : config_((validate(config), config)), rng_(config.seed) {
  queue_.reserve(std::min<std::size_t>(config.queue_messages, 65536));
}

// std::push_heap keeps the largest first: "later" is the larger, so the earliest is popped first.
bool FaultInjector::later(const Entry& a, const Entry& b) {
  return a.due_ns != b.due_ns ? a.due_ns > b.due_ns : a.order > b.order;
}

bool FaultInjector::fits(std::size_t bytes, std::size_t messages) const {
  return queued() + messages <= config_.queue_messages && queued_bytes_ + bytes * messages <= config_.queue_bytes;
}

std::int64_t FaultInjector::delay_ns() {
  const double jitter = config_.jitter_ms > 0.0 ? uniform_(rng_) * config_.jitter_ms : 0.0;
  return ns_from_ms(config_.delay_ms + jitter);
}

void FaultInjector::enqueue(OutgoingMessage message, std::int64_t due_ns, int times) {
  for (int i = 0; i < times; ++i) {
    queued_bytes_ += message.data.size();
    queue_.push_back(Entry{due_ns, next_order_++, i + 1 < times ? message : std::move(message)});
    std::push_heap(queue_.begin(), queue_.end(), later);
  }
}

void FaultInjector::offer(std::string_view channel, std::span<const std::uint8_t> data, std::int64_t now_ns) {
  ++counts_.received;
  release_expired_hold(now_ns);
  if (chance(config_.drop)) {
    ++counts_.dropped;
    return;
  }
  const bool twice = chance(config_.duplicate);
  const int times = config_.copies * (twice ? 2 : 1);
  const bool hold = !held_ && chance(config_.reorder);
  if (!fits(data.size(), static_cast<std::size_t>(times))) {
    ++counts_.overflowed;
    return;
  }
  if (twice) ++counts_.duplicated;
  OutgoingMessage message{std::string(channel), std::vector<std::uint8_t>(data.begin(), data.end())};
  const std::int64_t due_ns = now_ns + delay_ns();
  if (hold) {
    // The copies of a held message stay together: it is the message that is late, not each copy.
    ++counts_.reordered;
    queued_bytes_ += message.data.size();
    held_ = Held{now_ns + ns_from_ms(config_.hold_limit_ms), times, std::move(message)};
    return;
  }
  const bool releases_hold = held_ && held_->message.channel == channel;
  enqueue(std::move(message), due_ns, times);
  if (releases_hold) {
    Held held = std::move(*held_);
    held_.reset();
    queued_bytes_ -= held.message.data.size();
    enqueue(std::move(held.message), due_ns, held.times);
  }
}

void FaultInjector::release_expired_hold(std::int64_t now_ns) {
  if (!held_ || held_->alone_ns > now_ns) return;
  Held held = std::move(*held_);
  held_.reset();
  queued_bytes_ -= held.message.data.size();
  ++counts_.held_alone;
  enqueue(std::move(held.message), held.alone_ns, held.times);
}

std::optional<OutgoingMessage> FaultInjector::pop_due(std::int64_t now_ns) {
  release_expired_hold(now_ns);
  if (queue_.empty() || queue_.front().due_ns > now_ns) return std::nullopt;
  std::pop_heap(queue_.begin(), queue_.end(), later);
  OutgoingMessage out = std::move(queue_.back().message);
  queue_.pop_back();
  queued_bytes_ -= out.data.size();
  ++counts_.sent;
  return out;
}

std::optional<std::int64_t> FaultInjector::next_due() const {
  std::optional<std::int64_t> due;
  if (!queue_.empty()) due = queue_.front().due_ns;
  if (held_ && (!due || held_->alone_ns < *due)) due = held_->alone_ns;
  return due;
}

}  // namespace esm
