#pragma once
// What the controller's twists depend on besides the features: the servo step's configuration, the
// desired features, and the safety thresholds. It is logged (controller_config_t) so that
// verify-log can recompute every twist of a run.

#include <optional>
#include <string>

#include "esm/desired_features.hpp"
#include "esm/stale_threshold.hpp"
#include "esm/visual_servo.hpp"

namespace esm {

struct ControllerConfig {
  ServoConfig servo;             // law, gain, saturation; servo.period is the time a twist is held (s)
  DesiredFeatures desired;
  int min_points = 4;            // fewer matched points command zero
  int max_points = 64;           // points per message accepted, at most kFrameCapacity
  double stale_after = 0.1;      // s, the ceiling of the stale threshold (stale_threshold.hpp), in [kMinStaleAfter, kMaxStaleAfter]
  double converged_px = 0.5;     // px, largest point error below which the task is done
  int converged_frames = 10;     // consecutive frames below converged_px before the state is converged
  double fx = 600.0, fy = 600.0; // px, the camera's focal lengths, for errors in pixels
};

// Throws std::invalid_argument naming the first problem when the configuration is not usable.
void validate(const ControllerConfig& config);

}  // namespace esm
