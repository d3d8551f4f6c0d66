#pragma once
// The safe command stream of a robot driver: what turns the twists heard on the bus into the twist
// the robot applies. Every driver runs it (esm-sim's free camera, the simulated UR5e, a hardware
// driver); docs/drivers.md is the contract it implements.
//
//  - Safe start: the gate starts disarmed and applies nothing until armed.
//  - One commander: armed for a controller_id, it follows that controller only, until the next ARM.
//    Armed for kAnyController, it follows the first controller heard; another id is refused and
//    counted, and takes over only after a new ARM or once the commander has been silent for longer
//    than the watchdog.
//  - Order: a twist whose seq is not newer than the last one applied from the same controller is
//    dropped (replayed, duplicated or reordered) and counted.
//  - Stop: STOP latches zero velocity until the next ARM; DISARM does the same as an ordinary stop.
//  - Watchdog: no accepted twist for `watchdog` seconds makes the target zero.
//  - Limits: a twist faster than the speed limits is scaled down by one common factor (direction
//    kept); a non-finite twist or one beyond the absurd limits is refused (and the target becomes
//    zero: unsure means stop). The applied twist follows the target within acceleration and jerk
//    limits (TwistRateLimiter): it never steps, also not at the first motion or at a stop.
//
// Times are the receiver's monotonic clock in nanoseconds, passed in by the caller; a sender's utime
// is never compared with them. Every call is allocation-free.

#include <cstdint>
#include <string_view>

#include "esm/se3.hpp"
#include "esm/twist_rate_limiter.hpp"

namespace esm {

inline constexpr std::int64_t kAnyController = 0;
// The longest watchdog a configuration may ask for: beyond it a dead controller keeps the robot
// moving for too long.
inline constexpr double kMaxWatchdog = 1.0;

struct CommandGateConfig {
  double watchdog = 0.1;  // s without an accepted twist before the target becomes zero; (0, kMaxWatchdog]
  // Jerk limits low enough to smooth every step, high enough to add little lag: 10 m/s^3 delayed
  // small corrections by up to 0.1 s and made the servo loop ring (measured, docs/drivers.md).
  MotionLimits linear{0.5, 1.0, 100.0};   // m/s, m/s^2, m/s^3
  MotionLimits angular{1.0, 2.0, 200.0};  // rad/s, rad/s^2, rad/s^3
  // A twist beyond these is not a command but garbage: refused, not scaled.
  double absurd_linear = 10.0;   // m/s
  double absurd_angular = 20.0;  // rad/s
};

// Throws std::invalid_argument naming the first bad field.
void validate(const CommandGateConfig& config);

enum class GateState : std::int8_t {
  disarmed = 0,  // applies nothing (decelerating to rest if it was moving)
  armed = 1,     // armed, no commander yet, or the commander is silent: at rest or decelerating
  following = 2, // applying the commander's twists
  watchdog = 3,  // the commander went silent: decelerating to rest, waiting for it or a successor
  stopped = 4,   // STOP latched until the next ARM
};
std::string_view describe(GateState state);

// What became of one twist.
enum class TwistVerdict : std::int8_t {
  accepted = 0,
  not_armed = 1,         // refused: the gate is disarmed
  stopped = 2,           // refused: STOP is latched
  other_controller = 3,  // refused: another controller is the commander
  stale_seq = 4,         // dropped: seq not newer than the last applied one from this controller
  non_finite = 5,        // refused: NaN or infinity in the twist
  absurd = 6,            // refused: beyond the absurd limits
};
inline constexpr int kTwistVerdicts = 7;
std::string_view describe(TwistVerdict verdict);

enum class DriverCommand : std::int8_t { arm = 1, disarm = 2, stop = 3 };
std::string_view describe(DriverCommand command);

struct TwistCommand {
  std::int64_t controller_id = 0;
  std::int64_t seq = 0;
  Twist twist = Twist::Zero();  // (v m/s, omega rad/s) in the current camera frame
};

struct GateCounters {
  std::int64_t verdicts[kTwistVerdicts] = {};  // by TwistVerdict
  std::int64_t saturated = 0;                  // accepted twists scaled down to the speed limits
  std::int64_t watchdog_trips = 0;
  std::int64_t takeovers = 0;                  // commanders replaced after the previous one fell silent
  std::int64_t commands = 0;                   // ARM, DISARM and STOP obeyed
  std::int64_t count(TwistVerdict v) const { return verdicts[static_cast<int>(v)]; }
  std::int64_t refused() const;                // every verdict but accepted
};

class CommandGate {
 public:
  explicit CommandGate(const CommandGateConfig& config);  // validates

  TwistVerdict on_twist(const TwistCommand& command, std::int64_t now_ns);
  // ARM (for controller_id, or kAnyController), DISARM or STOP.
  void on_command(DriverCommand command, std::int64_t controller_id, std::int64_t now_ns);

  // Advances the applied twist by dt seconds at now_ns (the watchdog is judged at now_ns).
  const Twist& step(double dt, std::int64_t now_ns);

  GateState state() const { return state_; }
  bool armed() const { return state_ != GateState::disarmed && state_ != GateState::stopped; }
  // The controller being followed; kAnyController when there is none.
  std::int64_t commander() const { return commander_; }
  std::int64_t armed_for() const { return armed_for_; }
  const Twist& target() const { return target_; }
  const Twist& applied() const { return limiter_.applied(); }
  const Twist& acceleration() const { return limiter_.acceleration(); }
  bool at_rest() const { return limiter_.at_rest(); }
  TwistVerdict last_verdict() const { return last_verdict_; }
  const GateCounters& counters() const { return counters_; }
  const CommandGateConfig& config() const { return config_; }

 private:
  TwistVerdict judge(const TwistCommand& command, std::int64_t now_ns);
  bool commander_silent(std::int64_t now_ns) const;

  CommandGateConfig config_;
  std::int64_t watchdog_ns_;
  TwistRateLimiter limiter_;
  GateState state_ = GateState::disarmed;
  std::int64_t armed_for_ = kAnyController;
  std::int64_t commander_ = kAnyController;
  std::int64_t seq_owner_ = kAnyController;  // the controller whose seq last_seq_ is
  std::int64_t last_seq_ = 0;
  std::int64_t last_accepted_ns_ = 0;
  Twist target_ = Twist::Zero();
  TwistVerdict last_verdict_ = TwistVerdict::not_armed;
  GateCounters counters_;
};

}  // namespace esm
