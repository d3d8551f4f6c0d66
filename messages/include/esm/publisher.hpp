#pragma once
// A publisher that encodes into a buffer made once, so that a fixed-rate loop publishes without
// allocating. A message that outgrows the buffer is not sent but counted.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <lcm/lcm-cpp.hpp>

namespace esm {

template <typename Message>
class Publisher {
 public:
  // capacity: bytes of the largest message this publisher will send.
  Publisher(lcm::LCM& lcm, std::string_view channel, int capacity)
      : lcm_(lcm), channel_(channel), buffer_(static_cast<std::size_t>(capacity)) {}

  bool publish(const Message& msg) {
    const int size = msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
    if (size <= 0) {
      ++too_large_;
      return false;
    }
    return lcm_.publish(channel_, buffer_.data(), static_cast<unsigned>(size)) == 0;
  }
  std::int64_t too_large() const { return too_large_; }

 private:
  lcm::LCM& lcm_;
  std::string channel_;
  std::vector<std::uint8_t> buffer_;
  std::int64_t too_large_ = 0;
};

}  // namespace esm
