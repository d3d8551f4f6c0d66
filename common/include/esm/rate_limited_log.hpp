#pragma once
// One line per reason per interval on stderr, with the count of lines held back since the last one,
// so a rogue publisher at 200 packets/s cannot flood a process's log (or slow it down writing).

#include <cstdint>
#include <string_view>

namespace esm {

class RateLimitedLog {
 public:
  RateLimitedLog(std::string_view process, std::int64_t interval_ns = 1'000'000'000);
  // Writes "process: what" unless a line went out less than the interval ago; then counts it.
  // now_ns on CLOCK_MONOTONIC. Thread-compatible: one log per thread.
  void report(std::string_view what, std::int64_t now_ns);
  std::int64_t held_back() const { return held_back_total_; }

 private:
  std::string_view process_;
  std::int64_t interval_ns_;
  std::int64_t last_ns_ = -1;
  std::int64_t held_back_ = 0, held_back_total_ = 0;
};

}  // namespace esm
