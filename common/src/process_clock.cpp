#include "esm/process_clock.hpp"

#include <cerrno>
#include <ctime>

namespace esm {
namespace {

std::int64_t read_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

std::int64_t realtime_us() { return read_ns(CLOCK_REALTIME) / 1000; }
std::int64_t monotonic_ns() { return read_ns(CLOCK_MONOTONIC); }

void sleep_until_ns(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

PeriodicSchedule::PeriodicSchedule(std::int64_t period_ns, std::int64_t start_ns)
    : period_ns_(period_ns), deadline_ns_(start_ns) {}

std::int64_t PeriodicSchedule::wait() {
  deadline_ns_ += period_ns_;
  sleep_until_ns(deadline_ns_);
  const std::int64_t late = monotonic_ns() - deadline_ns_;
  if (late >= period_ns_) {
    const std::int64_t skipped = late / period_ns_;
    missed_ += skipped;
    deadline_ns_ += skipped * period_ns_;
  }
  return late;
}

}  // namespace esm
