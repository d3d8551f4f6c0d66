#pragma once
// The controller's logic, without LCM or clocks: matching, the servo step, staleness and the state
// machine. The process calls tick() at a fixed rate with the latest frame and the time; verify-log
// calls step() with the frames a log's twists name.
//
// Determinism: a twist depends only on the frames stepped so far, in order, and the configuration.
// A frame is stepped once, the first time a tick sees it; the time only decides whether the result is
// sent (fresh) or replaced by zero (stale), against a threshold that follows the frames' arrivals
// (stale_threshold.hpp). Replaying the same frames reproduces the twists bit for bit.
//
// No allocation after construction: servo states for every point count are made up front.

#include <cstdint>
#include <string_view>
#include <vector>

#include "esm/controller_config.hpp"
#include "esm/feature_frame.hpp"
#include "esm/stale_threshold.hpp"

namespace esm {

// Why a twist is what it is; the values are twist_t's STATUS_* constants.
enum class TwistStatus : std::int8_t {
  ok = 0,
  rank_deficient = 1,
  conundrum = 2,
  no_features = 3,
  stale = 4,
  too_few_points = 5,
  malformed = 6,
  non_finite_input = 7,
  non_positive_depth = 8,
  singular = 9,
  non_finite_output = 10,
};

bool commands_motion(TwistStatus status);
std::string_view describe(TwistStatus status);

// The values are controller_status_t's STATE_* constants.
enum class ControllerState : std::int8_t { waiting = 0, servoing = 1, converged = 2, stale = 3, fault = 4 };
std::string_view describe(ControllerState state);

// The outcome of stepping one frame.
struct StepResult {
  Twist twist = Twist::Zero();
  TwistStatus status = TwistStatus::no_features;
  FrameProblem problem = FrameProblem::none;
  std::int64_t features_seq = -1;
  std::int64_t features_utime = 0;
  int points_seen = 0;
  int points_used = 0;
  double error_norm = 0.0;    // normalised; NaN when no error could be formed
  double error_px_max = 0.0;  // px
  double error_px_rms = 0.0;  // px
  int frames_below = 0;       // consecutive stepped frames with error_px_max < converged_px
};

// What a tick sends.
struct TickResult {
  Twist twist = Twist::Zero();
  TwistStatus status = TwistStatus::no_features;
  ControllerState state = ControllerState::waiting;
  bool stepped = false;        // this tick stepped a new frame
  double features_age = 0.0;   // s since the latest frame arrived
  double stale_after = 0.0;    // s, the stale threshold this tick used (stale_threshold.hpp)
  double frame_interval = 0.0; // s, the typical interval between stepped frames; 0 until measured
  const StepResult* step = nullptr;
};

class ControllerCore {
 public:
  // config must pass validate(); throws std::invalid_argument otherwise.
  explicit ControllerCore(ControllerConfig config);

  // latest: the newest frame received, or nullptr before any. now_ns on the clock of arrival_ns.
  const TickResult& tick(const FeatureFrame* latest, std::int64_t now_ns);

  // Steps one frame: matching by (tag id, corner), then the servo step. Advances the state.
  const StepResult& step(const FeatureFrame& frame);

  const ControllerConfig& config() const { return config_; }
  const StepResult& last_step() const { return last_; }
  const StaleThreshold& stale_threshold() const { return stale_; }

 private:
  struct Workspace {
    PointFeatures current, desired;
    ServoState state;
    explicit Workspace(Eigen::Index n) : current(n), desired(n), state(n) {}
  };

  ControllerConfig config_;
  std::vector<Workspace> workspaces_;   // index n - min_points holds n matched points
  std::vector<int> match_;              // per desired point: index in the frame, or -1
  const Workspace* last_workspace_ = nullptr;
  bool stepped_any_ = false;
  StaleThreshold stale_;
  StepResult last_;
  TickResult tick_;
};

}  // namespace esm
