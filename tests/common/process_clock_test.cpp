// The per-process clock offset (ESM_CLOCK_OFFSET_US): it shifts the utimes a process stamps and never
// its monotonic clock, and a bad value stops the process at its flags with exit 2.
#include <cstdlib>
#include <ctime>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "esm/flag_parser.hpp"
#include "esm/process_clock.hpp"

namespace esm {
namespace {

std::int64_t raw_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

TEST(ClockOffset, AnUnsetOrEmptyVariableIsNoOffset) {
  EXPECT_EQ(parse_clock_offset_us(nullptr), 0);
  EXPECT_EQ(parse_clock_offset_us(""), 0);
}

TEST(ClockOffset, SignedIntegersOfMicrosecondsWithinADayAreAccepted) {
  EXPECT_EQ(parse_clock_offset_us("2000000"), 2'000'000);
  EXPECT_EQ(parse_clock_offset_us("+2000000"), 2'000'000);
  EXPECT_EQ(parse_clock_offset_us("-2000000"), -2'000'000);
  EXPECT_EQ(parse_clock_offset_us("86400000000"), kMaxClockOffsetUs);
  EXPECT_EQ(parse_clock_offset_us("-86400000000"), -kMaxClockOffsetUs);
}

TEST(ClockOffset, NonIntegersAndAbsurdOffsetsAreRefusedNamingTheVariable) {
  for (const char* bad : {"2s", "2.5", "abc", " 5", "5 ", "++5", "+-5", "-", "+", "1e6", "86400000001",
                          "-86400000001", "99999999999999999999999"}) {
    try {
      parse_clock_offset_us(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("ESM_CLOCK_OFFSET_US='" + std::string(bad) + "'"), std::string::npos) << what;
    }
  }
}

// The process-wide offset is read once, so each case runs in a fresh process (a threadsafe death
// test re-executes the binary) that exits 0 only if every check held.
class ClockOffsetProcess : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, "threadsafe"); }
};

TEST_F(ClockOffsetProcess, AnOffsetShiftsStampedUtimesAndNotTheMonotonicClock) {
  EXPECT_EXIT(
      {
        setenv("ESM_CLOCK_OFFSET_US", "-2000000", 1);
        const std::int64_t real_before = raw_ns(CLOCK_REALTIME) / 1000;
        const std::int64_t mono_before = raw_ns(CLOCK_MONOTONIC);
        const std::int64_t stamped = realtime_us();
        const std::int64_t mono = monotonic_ns();
        const std::int64_t real_after = raw_ns(CLOCK_REALTIME) / 1000;
        const std::int64_t mono_after = raw_ns(CLOCK_MONOTONIC);
        const bool shifted = stamped >= real_before - 2'000'000 && stamped <= real_after - 2'000'000;
        const bool monotonic_untouched = mono >= mono_before && mono <= mono_after;
        std::exit(shifted && monotonic_untouched && clock_offset_us() == -2'000'000 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST_F(ClockOffsetProcess, TheOffsetIsReadOnceAndLaterChangesToTheEnvironmentAreIgnored) {
  EXPECT_EXIT(
      {
        setenv("ESM_CLOCK_OFFSET_US", "+2000000", 1);
        const std::int64_t first = clock_offset_us();
        setenv("ESM_CLOCK_OFFSET_US", "0", 1);
        std::exit(first == 2'000'000 && clock_offset_us() == 2'000'000 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

// The exit code a binary's flag parsing gives with ESM_CLOCK_OFFSET_US set to `offset`.
int exit_code_of_flags_with_offset(const char* offset) {
  setenv("ESM_CLOCK_OFFSET_US", offset, 1);
  double rate = 1.0;
  FlagParser flags("clock-test", "");
  flags.add("rate", "", rate);
  const char* argv[] = {"clock-test", "--rate", "5"};
  return flags.parse(3, argv).value_or(0);
}

TEST_F(ClockOffsetProcess, ABadOffsetStopsTheProcessAtItsFlagsWithExit2) {
  EXPECT_EXIT(std::exit(exit_code_of_flags_with_offset("2s")), ::testing::ExitedWithCode(2),
              "clock-test: ESM_CLOCK_OFFSET_US='2s': not an integer number of microseconds");
  EXPECT_EXIT(std::exit(exit_code_of_flags_with_offset("-2000000")), ::testing::ExitedWithCode(0), "");
}

TEST_F(ClockOffsetProcess, WithoutTheVariableStampsAreTheWallClock) {
  EXPECT_EXIT(
      {
        unsetenv("ESM_CLOCK_OFFSET_US");
        const std::int64_t before = raw_ns(CLOCK_REALTIME) / 1000;
        const std::int64_t stamped = realtime_us();
        const std::int64_t after = raw_ns(CLOCK_REALTIME) / 1000;
        std::exit(stamped >= before && stamped <= after ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace esm
