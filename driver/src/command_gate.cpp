#include "esm/command_gate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace esm {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("command gate: " + what);
}

void validate_limits(const MotionLimits& l, const std::string& name) {
  require(std::isfinite(l.speed) && l.speed > 0.0, name + " speed limit must be positive and finite");
  require(std::isfinite(l.acceleration) && l.acceleration > 0.0, name + " acceleration limit must be positive and finite");
  require(std::isfinite(l.jerk) && l.jerk > 0.0, name + " jerk limit must be positive and finite");
}

}  // namespace

void validate(const CommandGateConfig& c) {
  require(c.watchdog > 0.0 && c.watchdog <= kMaxWatchdog,
          "watchdog must be in (0, " + std::to_string(kMaxWatchdog) + "] s, got " + std::to_string(c.watchdog));
  validate_limits(c.linear, "linear");
  validate_limits(c.angular, "angular");
  require(c.absurd_linear > c.linear.speed, "absurd_linear must be above the linear speed limit");
  require(c.absurd_angular > c.angular.speed, "absurd_angular must be above the angular speed limit");
}

std::string_view describe(GateState state) {
  switch (state) {
    case GateState::disarmed: return "disarmed";
    case GateState::armed: return "armed, waiting for a commander";
    case GateState::following: return "following the commander";
    case GateState::watchdog: return "watchdog: the commander is silent, decelerating";
    case GateState::stopped: return "stopped: STOP latched until the next ARM";
  }
  return "unknown gate state";
}

std::string_view describe(TwistVerdict verdict) {
  switch (verdict) {
    case TwistVerdict::accepted: return "accepted";
    case TwistVerdict::not_armed: return "refused: not armed";
    case TwistVerdict::stopped: return "refused: stopped (STOP latched)";
    case TwistVerdict::other_controller: return "refused: another controller is the commander";
    case TwistVerdict::stale_seq: return "dropped: seq not newer than the last applied";
    case TwistVerdict::non_finite: return "refused: non-finite twist";
    case TwistVerdict::absurd: return "refused: twist beyond the absurd limits";
  }
  return "unknown twist verdict";
}

std::string_view describe(DriverCommand command) {
  switch (command) {
    case DriverCommand::arm: return "ARM";
    case DriverCommand::disarm: return "DISARM";
    case DriverCommand::stop: return "STOP";
  }
  return "unknown driver command";
}

std::int64_t GateCounters::refused() const {
  std::int64_t total = 0;
  for (int i = 1; i < kTwistVerdicts; ++i) total += verdicts[i];
  return total;
}

CommandGate::CommandGate(const CommandGateConfig& config)
    : config_((validate(config), config)),
      watchdog_ns_(static_cast<std::int64_t>(std::llround(config.watchdog * 1e9))),
      limiter_(config.linear, config.angular) {}

bool CommandGate::commander_silent(std::int64_t now_ns) const { return now_ns - last_accepted_ns_ > watchdog_ns_; }

TwistVerdict CommandGate::judge(const TwistCommand& c, std::int64_t now_ns) {
  if (state_ == GateState::stopped) return TwistVerdict::stopped;
  if (state_ == GateState::disarmed) return TwistVerdict::not_armed;
  if (c.controller_id == kAnyController) return TwistVerdict::other_controller;  // 0 names no controller
  const bool is_commander = commander_ != kAnyController && c.controller_id == commander_;
  if (!is_commander) {
    // Armed for a named controller, no other ever takes over: a replayed log or a stray controller
    // must not inherit the arm when the named one dies.
    const bool may_take_over = armed_for_ == kAnyController
                                   ? commander_ == kAnyController || commander_silent(now_ns)
                                   : commander_ == kAnyController && c.controller_id == armed_for_;
    if (!may_take_over) return TwistVerdict::other_controller;
  }
  // Kept across ARM: re-arming for the same controller does not let its old twists replay.
  if (c.controller_id == seq_owner_ && c.seq <= last_seq_) return TwistVerdict::stale_seq;
  if (!c.twist.allFinite()) return TwistVerdict::non_finite;
  if (c.twist.head<3>().norm() > config_.absurd_linear || c.twist.tail<3>().norm() > config_.absurd_angular) {
    return TwistVerdict::absurd;
  }
  if (!is_commander) {
    if (commander_ != kAnyController) ++counters_.takeovers;
    commander_ = c.controller_id;
  }
  return TwistVerdict::accepted;
}

TwistVerdict CommandGate::on_twist(const TwistCommand& c, std::int64_t now_ns) {
  const TwistVerdict verdict = judge(c, now_ns);
  ++counters_.verdicts[static_cast<int>(verdict)];
  last_verdict_ = verdict;
  const bool from_commander = commander_ != kAnyController && c.controller_id == commander_;
  if (verdict == TwistVerdict::accepted) {
    const double scale = std::min({1.0, config_.linear.speed / std::max(c.twist.head<3>().norm(), 1e-300),
                                   config_.angular.speed / std::max(c.twist.tail<3>().norm(), 1e-300)});
    if (scale < 1.0) ++counters_.saturated;
    target_ = c.twist * scale;
    seq_owner_ = c.controller_id;
    last_seq_ = c.seq;
    last_accepted_ns_ = now_ns;
    state_ = GateState::following;
  } else if (from_commander && (verdict == TwistVerdict::non_finite || verdict == TwistVerdict::absurd)) {
    target_.setZero();  // the commander sent garbage: unsure, so stop
  }
  return verdict;
}

void CommandGate::on_command(DriverCommand command, std::int64_t controller_id, std::int64_t /*now_ns*/) {
  ++counters_.commands;
  target_.setZero();
  commander_ = kAnyController;
  switch (command) {
    case DriverCommand::arm:
      state_ = GateState::armed;
      armed_for_ = controller_id;
      break;
    case DriverCommand::disarm: state_ = GateState::disarmed; break;
    case DriverCommand::stop: state_ = GateState::stopped; break;
  }
}

const Twist& CommandGate::step(double dt, std::int64_t now_ns) {
  if (state_ == GateState::following && commander_silent(now_ns)) {
    state_ = GateState::watchdog;
    ++counters_.watchdog_trips;
    target_.setZero();
  }
  return limiter_.step(target_, dt);
}

}  // namespace esm
