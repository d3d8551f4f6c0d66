#pragma once
// Checks an LCM packet's layout against its length before LCM's generated decode runs. LCM 1.3.1's
// decode sizes strings and arrays from the counts in the packet before it checks that the bytes are
// there, and a string length of 0 or less makes it throw (docs/drivers.md, "Trust nothing"): walking
// the fixed fields, the string lengths and the array counts first makes decode safe to call.

#include <cstddef>
#include <cstdint>

namespace esm {

class WireCheck {
 public:
  WireCheck(const void* data, std::size_t size) : data_(static_cast<const std::uint8_t*>(data)), size_(size) {}

  // `bytes` of fixed-size fields.
  WireCheck& skip(std::size_t bytes) {
    if (ok_ && size_ - pos_ >= bytes) pos_ += bytes; else ok_ = false;
    return *this;
  }
  // An LCM string: int32 length (with the terminating NUL, so >= 1), then the bytes.
  WireCheck& string() {
    const std::int32_t length = read_int32();
    if (length < 1) ok_ = false;
    return skip(ok_ ? static_cast<std::size_t>(length) : 0);
  }
  // An int32 array count in [0, max_count]; returns it (0 when the check has failed).
  std::int32_t count(std::int32_t max_count) {
    const std::int32_t n = read_int32();
    if (n < 0 || n > max_count) ok_ = false;
    return ok_ ? n : 0;
  }
  // True when every field was there and nothing is left over.
  bool exact() const { return ok_ && pos_ == size_; }

 private:
  std::int32_t read_int32() {
    if (!ok_ || size_ - pos_ < 4) {
      ok_ = false;
      return 0;
    }
    const std::uint8_t* p = data_ + pos_;
    pos_ += 4;
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
                                     static_cast<std::uint32_t>(p[2]) << 8 | static_cast<std::uint32_t>(p[3]));
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace esm
