#include "esm/process_clock.hpp"

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <ctime>
#include <stdexcept>
#include <string>

namespace esm {
namespace {

std::int64_t read_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

std::int64_t parse_clock_offset_us(const char* text) {
  if (text == nullptr || *text == '\0') return 0;
  const auto refuse = [text](std::string_view why) {
    throw std::invalid_argument(std::string(kClockOffsetVariable) + "='" + text + "': " + std::string(why));
  };
  std::string_view digits = text;
  // from_chars takes a '-' but no '+'; one sign at most.
  if (digits.front() == '+') {
    digits.remove_prefix(1);
    if (digits.starts_with('-')) refuse("not an integer number of microseconds");
  }
  std::int64_t offset = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), offset);
  if (ec == std::errc::result_out_of_range) refuse("beyond +-" + std::to_string(kMaxClockOffsetUs) + " us (a day)");
  if (ec != std::errc() || end != digits.data() + digits.size()) refuse("not an integer number of microseconds");
  if (offset > kMaxClockOffsetUs || offset < -kMaxClockOffsetUs) {
    refuse("beyond +-" + std::to_string(kMaxClockOffsetUs) + " us (a day)");
  }
  return offset;
}

std::int64_t clock_offset_us() {
  // A throwing initialiser leaves the static uninitialised: every call then refuses the same value.
  static const std::int64_t offset = parse_clock_offset_us(std::getenv(std::string(kClockOffsetVariable).c_str()));
  return offset;
}

std::int64_t realtime_us() { return read_ns(CLOCK_REALTIME) / 1000 + clock_offset_us(); }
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
