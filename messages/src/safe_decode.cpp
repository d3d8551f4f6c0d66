#include "esm/safe_decode.hpp"

#include <array>
#include <limits>

namespace esm {
namespace {

// A generous bound on the fields of one type, so the counts seen so far live on the stack.
constexpr std::size_t kMaxFields = 64;

std::size_t primitive_size(wire::Kind kind) {
  switch (kind) {
    case wire::Kind::i8:
    case wire::Kind::boolean:
    case wire::Kind::byte: return 1;
    case wire::Kind::i16: return 2;
    case wire::Kind::i32:
    case wire::Kind::f32: return 4;
    case wire::Kind::i64:
    case wire::Kind::f64: return 8;
    case wire::Kind::string:
    case wire::Kind::message: return 0;
  }
  return 0;
}

class Walker {
 public:
  explicit Walker(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  DecodeStatus message(const wire::Layout& layout, int depth) {
    if (depth > 8 || layout.fields.size() > kMaxFields) return DecodeStatus::decode_failed;
    std::array<std::int64_t, kMaxFields> values{};
    for (std::size_t i = 0; i < layout.fields.size(); ++i) {
      const wire::Field& f = layout.fields[i];
      std::int64_t count = 1;
      if (f.fixed_count >= 0) count = f.fixed_count;
      if (f.count_field >= 0) count = values[static_cast<std::size_t>(f.count_field)];
      if (count < 0) return DecodeStatus::bad_count;
      const bool single = f.fixed_count < 0 && f.count_field < 0;
      if (f.kind == wire::Kind::string) {
        for (std::int64_t k = 0; k < count; ++k) {
          if (const DecodeStatus s = string(); s != DecodeStatus::ok) return s;
        }
      } else if (f.kind == wire::Kind::message) {
        // Each element takes at least one byte, so a count beyond the bytes left is a lie.
        if (static_cast<std::uint64_t>(count) > left()) return DecodeStatus::bad_count;
        for (std::int64_t k = 0; k < count; ++k) {
          if (const DecodeStatus s = message(f.nested(), depth + 1); s != DecodeStatus::ok) return s;
        }
      } else {
        const std::size_t size = primitive_size(f.kind);
        if (static_cast<std::uint64_t>(count) > left() / size) {
          return single ? DecodeStatus::truncated : DecodeStatus::bad_count;
        }
        if (single) values[i] = read_integer(f.kind);
        pos_ += static_cast<std::size_t>(count) * size;
      }
    }
    return DecodeStatus::ok;
  }

  std::size_t left() const { return bytes_.size() - pos_; }

 private:
  DecodeStatus string() {
    if (left() < 4) return DecodeStatus::truncated;
    const std::int64_t length = read_integer(wire::Kind::i32);
    pos_ += 4;
    if (length <= 0 || static_cast<std::uint64_t>(length) > left()) return DecodeStatus::bad_string;
    if (bytes_[pos_ + static_cast<std::size_t>(length) - 1] != 0) return DecodeStatus::bad_string;
    pos_ += static_cast<std::size_t>(length);
    return DecodeStatus::ok;
  }

  // The value of an integer field at pos_ (big-endian, sign-extended); 0 for other kinds.
  std::int64_t read_integer(wire::Kind kind) const {
    std::size_t size = 0;
    switch (kind) {
      case wire::Kind::i8: size = 1; break;
      case wire::Kind::i16: size = 2; break;
      case wire::Kind::i32: size = 4; break;
      case wire::Kind::i64: size = 8; break;
      default: return 0;
    }
    std::uint64_t raw = 0;
    for (std::size_t k = 0; k < size; ++k) raw = (raw << 8) | bytes_[pos_ + k];
    const unsigned shift = static_cast<unsigned>(64 - 8 * size);
    return static_cast<std::int64_t>(raw << shift) >> shift;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string_view describe(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::ok: return "ok";
    case DecodeStatus::too_short: return "shorter than a type hash";
    case DecodeStatus::wrong_type: return "another message type (hash mismatch)";
    case DecodeStatus::bad_count: return "an array count that is negative or larger than the packet";
    case DecodeStatus::bad_string: return "a string length that is not positive, too long, or unterminated";
    case DecodeStatus::trailing_bytes: return "bytes after the last field";
    case DecodeStatus::truncated: return "the packet ends inside a field";
    case DecodeStatus::decode_failed: return "LCM's decode refused it";
  }
  return "unknown decode status";
}

DecodeStatus check_wire(std::span<const std::uint8_t> bytes, std::int64_t hash, const wire::Layout& layout) {
  if (bytes.size() < 8) return DecodeStatus::too_short;
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) return DecodeStatus::bad_count;
  std::uint64_t sent = 0;
  for (std::size_t k = 0; k < 8; ++k) sent = (sent << 8) | bytes[k];
  if (static_cast<std::int64_t>(sent) != hash) return DecodeStatus::wrong_type;
  Walker walker(bytes.subspan(8));
  if (const DecodeStatus s = walker.message(layout, 0); s != DecodeStatus::ok) return s;
  return walker.left() == 0 ? DecodeStatus::ok : DecodeStatus::trailing_bytes;
}

}  // namespace esm
