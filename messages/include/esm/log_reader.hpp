#pragma once
// Reading LCM logs without trusting them. LCM's own reader (lcm_eventlog_read_next_event) believes
// each event's length field: an event that claims 0x7fffffff bytes makes it fread into a NULL
// buffer. This reader checks every header against the bytes left in the file, decodes payloads with
// safe_decode (by the type's hash, not the channel name, so renamed channels still read), and says
// how the log ended: complete, cut short, or damaged (with the byte offset).
//
// The file format (LCM's): per event a big-endian header, sync word 0xEDA1DA01, event number
// (int64), timestamp (int64, us), channel length (int32), data length (int32); then the channel
// name and the data.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "esm/safe_decode.hpp"

namespace esm {

struct LogEvent {
  std::int64_t number = 0;     // the logger's event counter
  std::int64_t timestamp = 0;  // us, the logger's receive time
  std::string channel;
  std::vector<std::uint8_t> data;
};

enum class LogEnd : std::uint8_t {
  complete,   // the last event ended exactly at the end of the file
  truncated,  // the file ends inside an event
  damaged,    // a header without the sync word, or with impossible lengths
};
std::string_view describe(LogEnd end);

struct LogSummary {
  std::int64_t events = 0;
  LogEnd end = LogEnd::complete;
  std::int64_t end_offset = 0;  // bytes read; where the damage or the cut starts
  std::string problem;          // what was wrong at end_offset, empty when complete
};

// LCM limits a channel name to 63 bytes.
inline constexpr std::int32_t kMaxChannelLength = 63;

// Calls visit(event) for every readable event in order and stops at the first damage. Throws
// std::runtime_error when the file cannot be opened or is not a regular file.
LogSummary for_each_event(const std::string& path, const std::function<void(const LogEvent&)>& visit);

// Whether the event holds a Message (its hash matches) that decodes safely; if so, decodes into msg.
template <typename Message>
bool decode_as(const LogEvent& event, Message& msg) {
  return safe_decode(std::span<const std::uint8_t>(event.data), msg) == DecodeStatus::ok;
}

}  // namespace esm
