#include "esm/controller_messages.hpp"

#include <stdexcept>

#include "esm/features_message.hpp"

namespace esm {

void fill_twist_message(const TickResult& tick, std::int64_t utime, std::int64_t seq, twist_t& msg) {
  msg.utime = utime;
  msg.seq = seq;
  msg.features_seq = tick.step->features_seq;
  msg.features_utime = tick.step->features_utime;
  for (int i = 0; i < 3; ++i) {
    msg.v[i] = tick.twist(i);
    msg.omega[i] = tick.twist(3 + i);
  }
  msg.status = static_cast<std::int8_t>(tick.status);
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
  if (auto problem = validate(c)) throw std::invalid_argument("controller_config_t: " + *problem);
  return c;
}

}  // namespace esm
