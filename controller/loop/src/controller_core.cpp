#include "esm/controller_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace esm {
namespace {

TwistStatus from_servo(ServoStatus s) {
  switch (s) {
    case ServoStatus::ok: return TwistStatus::ok;
    case ServoStatus::rank_deficient: return TwistStatus::rank_deficient;
    case ServoStatus::conundrum: return TwistStatus::conundrum;
    case ServoStatus::too_few_points: return TwistStatus::too_few_points;
    case ServoStatus::size_mismatch: return TwistStatus::malformed;
    case ServoStatus::non_finite_input: return TwistStatus::non_finite_input;
    case ServoStatus::non_positive_depth: return TwistStatus::non_positive_depth;
    case ServoStatus::singular: return TwistStatus::singular;
    case ServoStatus::non_finite_output: return TwistStatus::non_finite_output;
  }
  return TwistStatus::singular;
}

TwistStatus from_problem(FrameProblem p) {
  switch (p) {
    case FrameProblem::non_finite: return TwistStatus::non_finite_input;
    case FrameProblem::non_positive_depth: return TwistStatus::non_positive_depth;
    default: return TwistStatus::malformed;
  }
}

const ControllerConfig& checked(const ControllerConfig& config) {
  validate(config);
  return config;
}

}  // namespace

bool commands_motion(TwistStatus s) {
  return s == TwistStatus::ok || s == TwistStatus::rank_deficient || s == TwistStatus::conundrum;
}

std::string_view describe(TwistStatus s) {
  switch (s) {
    case TwistStatus::ok: return "ok";
    case TwistStatus::rank_deficient: return "rank-deficient interaction matrix: minimum-norm step";
    case TwistStatus::conundrum: return "Chaumette Conundrum: turning about the blind axis";
    case TwistStatus::no_features: return "no features received yet";
    case TwistStatus::stale: return "features stale: commanding zero";
    case TwistStatus::too_few_points: return "too few matched points: commanding zero";
    case TwistStatus::malformed: return "malformed features message: commanding zero";
    case TwistStatus::non_finite_input: return "NaN or infinity in the features: commanding zero";
    case TwistStatus::non_positive_depth: return "a feature depth is zero or negative: commanding zero";
    case TwistStatus::singular: return "the law's matrix is singular: commanding zero";
    case TwistStatus::non_finite_output: return "the law produced a non-finite twist: commanding zero";
  }
  return "unknown";
}

std::string_view describe(ControllerState s) {
  switch (s) {
    case ControllerState::waiting: return "waiting";
    case ControllerState::servoing: return "servoing";
    case ControllerState::converged: return "converged";
    case ControllerState::stale: return "stale";
    case ControllerState::fault: return "fault";
  }
  return "unknown";
}

ControllerCore::ControllerCore(ControllerConfig config)
    : config_(checked(config)), stale_(config_.servo.period, config_.stale_after) {
  const int most = std::min(static_cast<int>(config_.desired.size()), config_.max_points);
  workspaces_.reserve(static_cast<std::size_t>(most - config_.min_points + 1));
  for (int n = config_.min_points; n <= most; ++n) workspaces_.emplace_back(n);
  match_.assign(config_.desired.size(), -1);
}

const StepResult& ControllerCore::step(const FeatureFrame& frame) {
  StepResult& r = last_;
  const int frames_below = r.frames_below;
  r = StepResult{};
  r.features_seq = frame.seq;
  r.features_utime = frame.utime;
  r.points_seen = frame.sent;
  r.error_norm = std::nan("");
  stepped_any_ = true;
  if (frame.problem != FrameProblem::none) {
    r.problem = frame.problem;
    r.status = from_problem(frame.problem);
    return r;
  }

  // Desired points are sorted by key: a binary search per current point, then the matched pairs in
  // desired order, so the rows of the servo step do not depend on the order of the message.
  std::fill(match_.begin(), match_.end(), -1);
  int matched = 0;
  for (int i = 0; i < frame.n; ++i) {
    const CornerKey key = frame.points[static_cast<std::size_t>(i)].key;
    const auto it = std::lower_bound(config_.desired.begin(), config_.desired.end(), key,
                                     [](const FeaturePoint& d, const CornerKey& k) { return d.key < k; });
    if (it != config_.desired.end() && it->key == key) {
      match_[static_cast<std::size_t>(it - config_.desired.begin())] = i;
      ++matched;
    }
  }
  r.points_used = matched;
  if (matched < config_.min_points) {
    r.status = TwistStatus::too_few_points;
    return r;
  }

  Workspace& w = workspaces_[static_cast<std::size_t>(matched - config_.min_points)];
  double sum_sq_px = 0.0, max_px = 0.0;
  Eigen::Index k = 0;
  for (std::size_t d = 0; d < match_.size(); ++d) {
    if (match_[d] < 0) continue;
    const FeaturePoint& c = frame.points[static_cast<std::size_t>(match_[d])];
    const FeaturePoint& g = config_.desired[d];
    w.current.xy.col(k) << c.x, c.y;
    w.current.depth(k) = c.z;
    w.desired.xy.col(k) << g.x, g.y;
    w.desired.depth(k) = g.z;
    const double px = std::hypot(config_.fx * (c.x - g.x), config_.fy * (c.y - g.y));
    sum_sq_px += px * px;
    max_px = std::max(max_px, px);
    ++k;
  }
  // The quasi-Newton memory belongs to the task, not to a point count: carry it across.
  if (last_workspace_ != nullptr && last_workspace_ != &w) w.state.memory = last_workspace_->state.memory;
  last_workspace_ = &w;

  const ServoOutput out = servo_step(config_.servo, w.current, w.desired, w.state);
  r.status = from_servo(out.status);
  r.error_norm = out.error_norm;
  r.error_px_max = max_px;
  r.error_px_rms = std::sqrt(sum_sq_px / matched);
  if (commands_motion(r.status)) {
    r.twist = out.twist;
    r.frames_below = max_px < config_.converged_px ? frames_below + 1 : 0;
  }
  return r;
}

const TickResult& ControllerCore::tick(const FeatureFrame* latest, std::int64_t now_ns) {
  TickResult& t = tick_;
  t = TickResult{};
  t.step = &last_;
  if (latest != nullptr && (!stepped_any_ || !same_image(*latest, last_.features_seq, last_.features_utime))) {
    step(*latest);
    stale_.on_frame(latest->arrival_ns);
    t.stepped = true;
  }
  t.stale_after = stale_.seconds();
  t.frame_interval = stale_.typical_interval();
  if (latest == nullptr) return t;
  t.features_age = static_cast<double>(now_ns - latest->arrival_ns) * 1e-9;
  if (t.features_age > t.stale_after) {
    t.status = TwistStatus::stale;
    t.state = ControllerState::stale;
    return t;
  }
  t.status = last_.status;
  if (!commands_motion(t.status)) {
    t.state = ControllerState::fault;
    return t;
  }
  t.twist = last_.twist;
  t.state = last_.frames_below >= config_.converged_frames ? ControllerState::converged : ControllerState::servoing;
  return t;
}

}  // namespace esm
