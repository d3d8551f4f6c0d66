// The rules of the driver contract (docs/drivers.md), one test each, on the gate alone.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "esm/command_gate.hpp"

namespace esm {
namespace {

constexpr std::int64_t kTick = 1'000'000;  // ns: a 1 kHz driver
constexpr double kDt = 1e-3;
constexpr std::int64_t kController = 1111;
constexpr std::int64_t kRogue = 2222;
const Twist kForward = (Twist() << 0.2, 0, 0, 0, 0, 0.3).finished();

// A gate and its clock; twist(id, seq) sends at the current time.
struct Driver {
  CommandGate gate{CommandGateConfig{}};
  std::int64_t now = 1'000'000'000;
  TwistVerdict twist(std::int64_t id, std::int64_t seq, const Twist& xi = kForward) {
    return gate.on_twist({id, seq, xi}, now);
  }
  void arm(std::int64_t id = kAnyController) { gate.on_command(DriverCommand::arm, id, now); }
  // Runs for `seconds`, the controller sending a new twist every 10 ms when id != 0.
  void run(double seconds, std::int64_t id = 0, std::int64_t* seq = nullptr, const Twist& xi = kForward) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds / kDt)); ++i) {
      if (id != 0 && i % 10 == 0) twist(id, (*seq)++, xi);
      gate.step(kDt, now);
      now += kTick;
    }
  }
};

TEST(CommandGate, StartsDisarmedAndIgnoresTwistsUntilArmed) {
  Driver d;
  EXPECT_EQ(d.gate.state(), GateState::disarmed);
  std::int64_t seq = 1;
  d.run(0.5, kController, &seq);
  EXPECT_TRUE(d.gate.applied().isZero(0.0));
  EXPECT_EQ(d.gate.counters().count(TwistVerdict::not_armed), 50);
  d.arm();
  EXPECT_EQ(d.twist(kController, seq++), TwistVerdict::accepted);
  d.run(0.5, kController, &seq);
  EXPECT_GT(d.gate.applied()(0), 0.0);
}

TEST(CommandGate, FollowsOneCommanderAndCountsOthers) {
  Driver d;
  d.arm();
  std::int64_t seq = 1;
  EXPECT_EQ(d.twist(kController, seq++), TwistVerdict::accepted);
  EXPECT_EQ(d.gate.commander(), kController);
  EXPECT_EQ(d.twist(kRogue, 100, -kForward), TwistVerdict::other_controller);
  d.run(0.5, kController, &seq);
  EXPECT_GT(d.gate.applied()(0), 0.0);
  EXPECT_EQ(d.gate.counters().count(TwistVerdict::other_controller), 1);
}

TEST(CommandGate, ArmedForANamedControllerRefusesEveryOther) {
  Driver d;
  d.arm(kController);
  EXPECT_EQ(d.twist(kRogue, 1), TwistVerdict::other_controller);
  EXPECT_EQ(d.gate.commander(), kAnyController);
  EXPECT_EQ(d.twist(kController, 1), TwistVerdict::accepted);
}

TEST(CommandGate, ANewControllerTakesOverOnlyAfterTheCommanderFellSilentPastTheWatchdog) {
  Driver d;
  d.arm();
  std::int64_t seq = 1;
  d.run(0.2, kController, &seq);
  d.run(0.05);  // silent for half the watchdog
  EXPECT_EQ(d.twist(kRogue, 1), TwistVerdict::other_controller);
  d.run(0.06);  // now past it
  EXPECT_EQ(d.twist(kRogue, 2), TwistVerdict::accepted);
  EXPECT_EQ(d.gate.commander(), kRogue);
  EXPECT_EQ(d.gate.counters().takeovers, 1);
}

TEST(CommandGate, ArmedForANamedControllerNoOtherTakesOverEvenAfterItFellSilent) {
  Driver d;
  d.arm(kController);
  std::int64_t seq = 1;
  d.run(0.2, kController, &seq);
  d.run(0.5);
  EXPECT_EQ(d.twist(kRogue, 1), TwistVerdict::other_controller);
  EXPECT_EQ(d.gate.commander(), kController);
  EXPECT_EQ(d.twist(kController, seq++), TwistVerdict::accepted) << "the named one may resume";
}

TEST(CommandGate, ANewControllerTakesOverAfterReArming) {
  Driver d;
  d.arm();
  std::int64_t seq = 1;
  d.run(0.2, kController, &seq);
  d.arm();
  EXPECT_EQ(d.twist(kRogue, 1), TwistVerdict::accepted);
  EXPECT_EQ(d.gate.commander(), kRogue);
}

TEST(CommandGate, ReplayedDuplicatedOrReorderedTwistsAreDropped) {
  Driver d;
  d.arm();
  EXPECT_EQ(d.twist(kController, 10), TwistVerdict::accepted);
  EXPECT_EQ(d.twist(kController, 10, -kForward), TwistVerdict::stale_seq);
  EXPECT_EQ(d.twist(kController, 9, -kForward), TwistVerdict::stale_seq);
  EXPECT_EQ(d.twist(kController, 11), TwistVerdict::accepted);
  EXPECT_EQ(d.gate.counters().count(TwistVerdict::stale_seq), 2);
  EXPECT_TRUE(d.gate.target().isApprox(kForward));
}

TEST(CommandGate, ReArmingForTheSameControllerDoesNotLetItsOldTwistsReplay) {
  Driver d;
  d.arm();
  EXPECT_EQ(d.twist(kController, 50), TwistVerdict::accepted);
  d.arm(kController);
  EXPECT_EQ(d.twist(kController, 20), TwistVerdict::stale_seq);
  EXPECT_EQ(d.twist(kController, 51), TwistVerdict::accepted);
}

TEST(CommandGate, StopIsLatchedUntilReArmedAndDecelerates) {
  Driver d;
  d.arm();
  std::int64_t seq = 1;
  d.run(1.0, kController, &seq);
  const double speed = d.gate.applied()(0);
  ASSERT_NEAR(speed, kForward(0), 1e-9);
  d.gate.on_command(DriverCommand::stop, 0, d.now);
  d.gate.step(kDt, d.now);
  EXPECT_GT(d.gate.applied()(0), 0.0) << "a stop decelerates, it does not step";
  d.run(1.0, kController, &seq);
  EXPECT_TRUE(d.gate.at_rest());
  EXPECT_EQ(d.gate.state(), GateState::stopped);
  EXPECT_EQ(d.gate.counters().count(TwistVerdict::stopped), 100);
  d.arm();
  EXPECT_EQ(d.twist(kController, seq++), TwistVerdict::accepted);
}

TEST(CommandGate, WatchdogDeceleratesWithinTheLimitsWhenTheCommanderFallsSilent) {
  Driver d;
  d.arm();
  std::int64_t seq = 1;
  d.run(1.0, kController, &seq);  // the last twist 10 ms before its end
  d.run(0.085);
  EXPECT_EQ(d.gate.state(), GateState::following);
  d.run(0.01);
  EXPECT_EQ(d.gate.state(), GateState::watchdog);
  EXPECT_EQ(d.gate.counters().watchdog_trips, 1);
  double previous = d.gate.applied()(0);
  EXPECT_GT(previous, 0.0);
  for (int i = 0; i < 1000; ++i) {
    const double v = d.gate.step(kDt, d.now)(0);
    EXPECT_LE(previous - v, d.gate.config().linear.acceleration * kDt * 1.0001);
    previous = v;
    d.now += kTick;
  }
  EXPECT_TRUE(d.gate.at_rest());
  EXPECT_EQ(d.twist(kController, seq++), TwistVerdict::accepted) << "the commander may resume";
  EXPECT_EQ(d.gate.state(), GateState::following);
}

TEST(CommandGate, NonFiniteOrAbsurdTwistsAreRefusedAndStopTheTarget) {
  Driver d;
  d.arm();
  EXPECT_EQ(d.twist(kController, 1), TwistVerdict::accepted);
  Twist nan = kForward;
  nan(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(d.twist(kController, 2, nan), TwistVerdict::non_finite);
  EXPECT_TRUE(d.gate.target().isZero(0.0));
  EXPECT_EQ(d.twist(kController, 3, kForward * 1000.0), TwistVerdict::absurd);
  EXPECT_EQ(d.gate.counters().count(TwistVerdict::non_finite), 1);
  EXPECT_EQ(d.gate.counters().count(TwistVerdict::absurd), 1);
  EXPECT_EQ(d.gate.counters().refused(), 2);
  d.run(0.05);
  EXPECT_TRUE(d.gate.applied().allFinite());
}

TEST(CommandGate, FastTwistsAreScaledByOneFactorThatKeepsTheirDirection) {
  Driver d;
  d.arm();
  const Twist fast = (Twist() << 2.0, 1.0, 0, 0, 0, 1.0).finished();
  EXPECT_EQ(d.twist(kController, 1, fast), TwistVerdict::accepted);
  const Twist& target = d.gate.target();
  EXPECT_NEAR(target.head<3>().norm(), d.gate.config().linear.speed, 1e-12);
  EXPECT_NEAR(target.normalized().dot(fast.normalized()), 1.0, 1e-12);
  EXPECT_EQ(d.gate.counters().saturated, 1);
}

TEST(CommandGate, ControllerIdZeroNamesNoController) {
  Driver d;
  d.arm();
  EXPECT_EQ(d.twist(kAnyController, 1), TwistVerdict::other_controller);
}

TEST(CommandGate, RejectsAWatchdogBeyondTheDocumentedMaximum) {
  CommandGateConfig config;
  config.watchdog = 1.5;
  EXPECT_THROW(CommandGate{config}, std::invalid_argument);
  config.watchdog = 0.0;
  EXPECT_THROW(CommandGate{config}, std::invalid_argument);
  config.watchdog = kMaxWatchdog;
  EXPECT_NO_THROW(CommandGate{config});
}

TEST(CommandGate, EveryStateAndVerdictHasADescription) {
  for (int s = 0; s <= 4; ++s) EXPECT_NE(describe(static_cast<GateState>(s)).find("unknown"), 0u);
  for (int v = 0; v < kTwistVerdicts; ++v) EXPECT_NE(describe(static_cast<TwistVerdict>(v)), "unknown twist verdict");
}

}  // namespace
}  // namespace esm
