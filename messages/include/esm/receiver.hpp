#pragma once
// A subscription that decodes every packet with safe_decode before anyone sees it. A packet that does
// not decode is dropped, counted by reason and reported on stderr at most once a second; the
// process keeps running. Every subscriber of the system goes through this, so a robot driver built
// on these types inherits the same protection.
//
// on_message runs on the thread that calls lcm.handle(); the decoded message is reused between
// packets, so after the first packets of the largest size a receive allocates nothing.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include <lcm/lcm-cpp.hpp>

#include "esm/process_clock.hpp"
#include "esm/rate_limited_log.hpp"
#include "esm/safe_decode.hpp"

namespace esm {

template <typename Message>
class Receiver {
 public:
  using Callback = std::function<void(const Message&)>;
  // With the packet's receive time: LCM's stamp (us, the receiving process's wall clock) as its
  // receive thread took the packet in, earlier than the callback when packets wait in LCM's queue.
  using TimedCallback = std::function<void(const Message&, std::int64_t receive_utime)>;

  Receiver(lcm::LCM& lcm, std::string_view channel, std::string_view process, Callback on_message)
      : Receiver(lcm, channel, process, TimedCallback([f = std::move(on_message)](const Message& m, std::int64_t) { f(m); })) {}
  Receiver(lcm::LCM& lcm, std::string_view channel, std::string_view process, TimedCallback on_message)
      : channel_(channel), on_message_(std::move(on_message)), log_(process) {
    subscription_ = lcm.subscribe(channel_, &Receiver::on_packet, this);
  }
  Receiver(const Receiver&) = delete;
  Receiver& operator=(const Receiver&) = delete;

  std::int64_t accepted() const { return accepted_.load(std::memory_order_relaxed); }
  std::int64_t refused() const { return refused_.load(std::memory_order_relaxed); }
  std::int64_t refused(DecodeStatus why) const {
    return refused_by_[static_cast<std::size_t>(why)].load(std::memory_order_relaxed);
  }

 private:
  void on_packet(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size);
    const DecodeStatus status = safe_decode(bytes, message_);
    if (status != DecodeStatus::ok) {
      refused_.fetch_add(1, std::memory_order_relaxed);
      refused_by_[static_cast<std::size_t>(status)].fetch_add(1, std::memory_order_relaxed);
      log_.report("dropped a packet on " + channel_ + ": " + std::string(describe(status)), monotonic_ns());
      return;
    }
    accepted_.fetch_add(1, std::memory_order_relaxed);
    on_message_(message_, rbuf->recv_utime);
  }

  std::string channel_;
  TimedCallback on_message_;
  RateLimitedLog log_;
  Message message_{};
  lcm::Subscription* subscription_ = nullptr;
  std::atomic<std::int64_t> accepted_{0}, refused_{0};
  std::array<std::atomic<std::int64_t>, 8> refused_by_{};
};

}  // namespace esm
