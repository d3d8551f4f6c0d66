#pragma once
// The shape of an LCM message on the wire, as lcmtypes/wire_layout.py reads it from the .lcm files:
// what messages/ needs to check a packet before LCM's generated decode trusts its counts.
//
// LCM's encoding: an 8-byte type hash, then the fields in order, big-endian; a string is an int32
// length that counts its terminating NUL, then the bytes; a nested type has no hash of its own.

#include <cstdint>
#include <span>

namespace esm::wire {

enum class Kind : std::uint8_t { i8, i16, i32, i64, f32, f64, boolean, byte, string, message };

struct Layout;

struct Field {
  const char* name;
  Kind kind;
  int fixed_count;               // elements of a fixed-size array; -1 for a single value
  int count_field;               // index of the earlier field that holds the size of a variable array; -1
  const Layout& (*nested)();     // the layout of a nested type (Kind::message), else nullptr
};

struct Layout {
  const char* type_name;
  std::span<const Field> fields;
};

// Specialised for every type of package esm in the generated esm/wire_layout.hpp.
template <typename Message>
const Layout& layout();

}  // namespace esm::wire
