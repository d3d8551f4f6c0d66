#pragma once
// Decoding a packet that anyone on the bus may have sent. LCM 1.3.1's generated decode resizes each
// array and string to the count written in the packet before it checks that the bytes are there: a
// 32-byte FEATURES claiming n = -1 throws std::length_error out of the LCM callback (the process
// aborts), and n = 10^8 allocates gigabytes. So every packet is first walked against its type's wire
// layout (esm/wire_layout.hpp, generated from the .lcm files): the hash must match, every count must
// be non-negative and fit in the bytes left, every string must carry its terminator, and the fields
// must use the packet exactly. Only then does LCM's decode run, and its exceptions are caught too.
//
// Memory: a packet can make decode allocate at most what its own bytes hold.

#include <cstdint>
#include <span>
#include <string_view>

#include "esm/wire_layout.hpp"

namespace esm {

enum class DecodeStatus : std::uint8_t {
  ok,
  too_short,       // fewer bytes than a type hash
  wrong_type,      // the hash is another type's
  bad_count,       // an array count is negative or claims more bytes than the packet has
  bad_string,      // a string length of 0 or less, past the end, or without its NUL
  trailing_bytes,  // bytes left after the last field
  truncated,       // the packet ends inside a field
  decode_failed,   // LCM's decode refused it (or threw) after the checks passed
};

std::string_view describe(DecodeStatus status);

// Walks bytes (hash first) against a layout. ok when LCM's decode may safely run on them.
DecodeStatus check_wire(std::span<const std::uint8_t> bytes, std::int64_t hash, const wire::Layout& layout);

template <typename Message>
DecodeStatus safe_decode(std::span<const std::uint8_t> bytes, Message& out) {
  const DecodeStatus status = check_wire(bytes, Message::getHash(), wire::layout<Message>());
  if (status != DecodeStatus::ok) return status;
  try {
    const int used = out.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
    return used == static_cast<int>(bytes.size()) ? DecodeStatus::ok : DecodeStatus::decode_failed;
  } catch (...) {
    return DecodeStatus::decode_failed;
  }
}

}  // namespace esm
