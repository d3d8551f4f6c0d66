#include "esm/controller_messages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "esm/features_message.hpp"

namespace esm {
namespace {

constexpr bool same(TwistStatus s, std::int8_t constant) { return static_cast<std::int8_t>(s) == constant; }
static_assert(same(TwistStatus::ok, twist_t::STATUS_OK));
static_assert(same(TwistStatus::rank_deficient, twist_t::STATUS_RANK_DEFICIENT));
static_assert(same(TwistStatus::conundrum, twist_t::STATUS_CONUNDRUM));
static_assert(same(TwistStatus::no_features, twist_t::STATUS_NO_FEATURES));
static_assert(same(TwistStatus::stale, twist_t::STATUS_STALE));
static_assert(same(TwistStatus::too_few_points, twist_t::STATUS_TOO_FEW_POINTS));
static_assert(same(TwistStatus::malformed, twist_t::STATUS_MALFORMED));
static_assert(same(TwistStatus::non_finite_input, twist_t::STATUS_NON_FINITE_INPUT));
static_assert(same(TwistStatus::non_positive_depth, twist_t::STATUS_NON_POSITIVE_DEPTH));
static_assert(same(TwistStatus::singular, twist_t::STATUS_SINGULAR));
static_assert(same(TwistStatus::non_finite_output, twist_t::STATUS_NON_FINITE_OUTPUT));

constexpr bool same(ControllerState s, std::int8_t constant) { return static_cast<std::int8_t>(s) == constant; }
static_assert(same(ControllerState::waiting, controller_status_t::STATE_WAITING));
static_assert(same(ControllerState::servoing, controller_status_t::STATE_SERVOING));
static_assert(same(ControllerState::converged, controller_status_t::STATE_CONVERGED));
static_assert(same(ControllerState::stale, controller_status_t::STATE_STALE));
static_assert(same(ControllerState::fault, controller_status_t::STATE_FAULT));

}  // namespace

void fill_twist_message(const TickResult& tick, std::int64_t utime, std::int64_t seq, std::int64_t tick_ns, twist_t& msg) {
  msg.utime = utime;
  msg.seq = seq;
  msg.features_seq = tick.step->features_seq;
  msg.features_utime = tick.step->features_utime;
  msg.features_age_us = tick.step->features_seq >= 0 ? std::llround(tick.features_age * 1e6) : -1;
  msg.tick_us = static_cast<std::int32_t>(std::clamp<std::int64_t>((tick_ns + 500) / 1000, 0, INT32_MAX));
  for (int i = 0; i < 3; ++i) {
    msg.v[i] = tick.twist(i);
    msg.omega[i] = tick.twist(3 + i);
  }
  msg.status = static_cast<std::int8_t>(tick.status);
}

void fill_status_message(const TickResult& tick, const LoopSummary& timing, const LoopCounters& counters,
                         std::int64_t utime, controller_status_t& msg) {
  const StepResult& step = *tick.step;
  msg.utime = utime;
  msg.state = static_cast<std::int8_t>(tick.state);
  msg.twist_status = static_cast<std::int8_t>(tick.status);
  const std::string_view words =
      step.problem != FrameProblem::none && tick.status != TwistStatus::stale ? describe(step.problem) : describe(tick.status);
  msg.message.assign(words.data(), words.size());
  msg.features_seq = step.features_seq;
  msg.features_age = tick.features_age;
  msg.stale_after = tick.stale_after;
  msg.frame_interval = tick.frame_interval;
  msg.error_norm = step.error_norm;
  msg.error_px_max = step.error_px_max;
  msg.error_px_rms = step.error_px_rms;
  msg.points_seen = step.points_seen;
  msg.points_used = step.points_used;
  msg.ticks = counters.ticks;
  msg.period_mean = timing.period_mean;
  msg.period_min = timing.period_min;
  msg.period_max = timing.period_max;
  msg.jitter_p99 = timing.jitter_p99;
  msg.deadline_misses = counters.deadline_misses;
  msg.frames_refused = counters.frames_refused;
  msg.packets_refused = counters.packets_refused;
  msg.step_time_mean = timing.step_time_mean;
  msg.step_time_max = timing.step_time_max;
}

std::string_view describe_state(std::int8_t state) {
  if (state < controller_status_t::STATE_WAITING || state > controller_status_t::STATE_FAULT) return "unknown state";
  return describe(static_cast<ControllerState>(state));
}

controller_config_t config_message(const ControllerConfig& c, std::int64_t controller_id, std::int64_t utime) {
  controller_config_t m{};
  m.utime = utime;
  m.controller_id = controller_id;
  m.law = std::string(c.servo.law->info.name);
  m.gain = c.servo.gain.constant;
  m.adaptive_gain = c.servo.gain.adaptive;
  m.gain_at_zero = c.servo.gain.at_zero;
  m.gain_at_infinity = c.servo.gain.at_infinity;
  m.gain_slope = c.servo.gain.slope_at_zero;
  m.saturate = c.servo.saturation.has_value();
  m.max_linear = c.servo.saturation ? c.servo.saturation->max_linear : 0.0;
  m.max_angular = c.servo.saturation ? c.servo.saturation->max_angular : 0.0;
  m.pinv_threshold = c.servo.options.pinv_threshold;
  m.damping = c.servo.options.damping;
  m.damping_matrix = c.servo.options.damping_matrix == DampingMatrix::marquardt ? 1 : 0;
  m.quasi_newton_start = c.servo.options.quasi_newton_start == QuasiNewtonStart::gauss_newton ? 1 : 0;
  m.step_period = c.servo.period;
  m.min_points = c.min_points;
  m.max_points = c.max_points;
  m.stale_after = c.stale_after;
  m.converged_px = c.converged_px;
  m.converged_frames = c.converged_frames;
  m.fx = c.fx;
  m.fy = c.fy;
  m.n = static_cast<std::int32_t>(c.desired.size());
  for (const FeaturePoint& p : c.desired) m.desired.push_back(message_from_point(p));
  return m;
}

ControllerConfig config_from_message(const controller_config_t& m) {
  ControllerConfig c;
  c.servo.law = find_law<6>(m.law);
  if (c.servo.law == nullptr) throw std::invalid_argument("unknown control law '" + m.law + "'");
  c.servo.gain.constant = m.gain;
  c.servo.gain.adaptive = m.adaptive_gain;
  c.servo.gain.at_zero = m.gain_at_zero;
  c.servo.gain.at_infinity = m.gain_at_infinity;
  c.servo.gain.slope_at_zero = m.gain_slope;
  c.servo.saturation = m.saturate ? std::optional<Saturation>(Saturation{m.max_linear, m.max_angular}) : std::nullopt;
  c.servo.options.pinv_threshold = m.pinv_threshold;
  c.servo.options.damping = m.damping;
  c.servo.options.damping_matrix = m.damping_matrix == 1 ? DampingMatrix::marquardt : DampingMatrix::levenberg;
  c.servo.options.quasi_newton_start = m.quasi_newton_start == 1 ? QuasiNewtonStart::gauss_newton : QuasiNewtonStart::identity;
  c.servo.period = m.step_period;
  c.min_points = m.min_points;
  c.max_points = m.max_points;
  c.stale_after = m.stale_after;
  c.converged_px = m.converged_px;
  c.converged_frames = m.converged_frames;
  c.fx = m.fx;
  c.fy = m.fy;
  if (m.n < 0 || static_cast<std::size_t>(m.n) != m.desired.size()) {
    throw std::invalid_argument("controller_config_t: n disagrees with the desired points sent");
  }
  for (const feature_point_t& p : m.desired) c.desired.push_back(point_from_message(p));
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("controller_config_t: ") + e.what());
  }
  return c;
}

}  // namespace esm
