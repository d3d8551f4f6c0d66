#pragma once
// The two clocks of the processes. Message utimes are wall-clock microseconds (CLOCK_REALTIME, LCM's
// convention); loops, deadlines, watchdogs and every age run on CLOCK_MONOTONIC, which never jumps.
// Hosts' wall clocks differ, so no rule compares a sender's utime with the receiver's clock: ages are
// measured on the receiver's monotonic clock, and a sender's utime is compared only with that
// sender's earlier utimes.

#include <cstdint>
#include <string_view>

namespace esm {

// The utime every message stamp uses: CLOCK_REALTIME plus clock_offset_us().
std::int64_t realtime_us();
std::int64_t monotonic_ns();

// The environment variable that shifts every utime this process stamps, in microseconds (a test
// stands in for a host whose clock is off with it); the monotonic clock is never shifted.
inline constexpr std::string_view kClockOffsetVariable = "ESM_CLOCK_OFFSET_US";
// The largest offset accepted: a day. A larger one is a typo, not a clock.
inline constexpr std::int64_t kMaxClockOffsetUs = 86'400'000'000;

// The variable's value: nullptr or "" -> 0; otherwise a decimal integer (an optional sign) within
// +-kMaxClockOffsetUs, else std::invalid_argument naming the variable and the value.
std::int64_t parse_clock_offset_us(const char* text);
// The process's offset, read from the environment once, at the first call (FlagParser::parse makes
// that call, so a bad value stops every binary at start with exit 2). Throws like parse_clock_offset_us.
std::int64_t clock_offset_us();

// Sleeps until the absolute CLOCK_MONOTONIC time deadline_ns (clock_nanosleep with TIMER_ABSTIME),
// so a late tick does not push the following ones later.
void sleep_until_ns(std::int64_t deadline_ns);

// A fixed-rate schedule of absolute deadlines. After a wake-up later than the next deadline, the
// missed deadlines are skipped rather than run in a burst, and counted.
class PeriodicSchedule {
 public:
  PeriodicSchedule(std::int64_t period_ns, std::int64_t start_ns);
  // Sleeps until the next deadline; returns how late the wake-up was (ns, >= 0).
  std::int64_t wait();
  std::int64_t period_ns() const { return period_ns_; }
  std::int64_t deadline_ns() const { return deadline_ns_; }
  std::int64_t missed() const { return missed_; }

 private:
  std::int64_t period_ns_;
  std::int64_t deadline_ns_;
  std::int64_t missed_ = 0;
};

}  // namespace esm
