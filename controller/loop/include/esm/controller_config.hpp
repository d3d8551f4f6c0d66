#pragma once
// What the controller's twists depend on besides the features: the servo step's configuration, the
// desired features, and the safety thresholds. It is logged (controller_config_t) so that
// verify-log can recompute every twist of a run.

#include <optional>
#include <string>

#include "esm/desired_features.hpp"
#include "esm/visual_servo.hpp"

namespace esm {

// s: the longest a controller may keep commanding from the same features. A camera slower than 3 Hz
// cannot servo an arm safely; a larger value is a typo, not a choice.
inline constexpr double kMaxStaleAfter = 1.0;

struct ControllerConfig {
  ServoConfig servo;             // law, gain, saturation; servo.period is the time a twist is held (s)
  DesiredFeatures desired;
  int min_points = 4;            // fewer matched points command zero
  int max_points = 64;           // points per message accepted, at most kFrameCapacity
  double stale_after = 0.1;      // s since the latest features arrived; older commands zero
  double converged_px = 0.5;     // px, largest point error below which the task is done
  int converged_frames = 10;     // consecutive frames below converged_px before the state is converged
  double fx = 600.0, fy = 600.0; // px, the camera's focal lengths, for errors in pixels
};

// Throws std::invalid_argument naming the first problem when the configuration is not usable.
void validate(const ControllerConfig& config);

}  // namespace esm
