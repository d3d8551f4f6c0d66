#pragma once
// Reading LCM logs with LCM's own LogFile API: every event in order, decoded by its type's hash
// (not by channel name, so renamed channels still read).

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

namespace esm {

// Whether the event holds a T (its fingerprint matches); if so, decodes it into msg.
template <typename T>
bool decode_as(const lcm::LogEvent& event, T& msg) {
  if (event.datalen < 8) return false;
  std::int64_t hash = 0;
  __int64_t_decode_array(event.data, 0, 8, &hash, 1);
  if (hash != T::getHash()) return false;
  return msg.decode(event.data, 0, event.datalen) >= 0;
}

// Calls visit(event) for every event of the log; throws std::runtime_error if it cannot be read.
template <typename Visit>
long for_each_event(const std::string& path, Visit visit) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error("cannot read the LCM log '" + path + "'");
  long count = 0;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    visit(*event);
    ++count;
  }
  return count;
}

}  // namespace esm
