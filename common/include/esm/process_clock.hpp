#pragma once
// The two clocks of the processes. Message utimes are wall-clock microseconds (CLOCK_REALTIME, LCM's
// convention, comparable across hosts with synchronised clocks); loops, deadlines and watchdogs run on
// CLOCK_MONOTONIC, which never jumps.

#include <cstdint>

namespace esm {

std::int64_t realtime_us();
std::int64_t monotonic_ns();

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
