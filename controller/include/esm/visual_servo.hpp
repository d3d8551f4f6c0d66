#pragma once
// Image-based visual servoing with point features: one control step, from the current and desired
// features to the camera twist.
//
// Conventions: Delta s = s(current) - s(desired) (paper Sec. III), stacked as in point_features.hpp;
// the twist v = -lambda d is in the current camera frame (se3.hpp), with d the law's direction
// (least_squares_laws.hpp). J1 is the interaction matrix at the desired features, J2 at the current.
//
// servo_step allocates nothing once the state is made for the number of points, and its output
// depends only on its inputs and the state: replaying the same features gives the same twists,
// bit for bit.

#include <optional>
#include <string>
#include <string_view>

#include "esm/gain.hpp"
#include "esm/least_squares_laws.hpp"
#include "esm/point_features.hpp"

namespace esm {

struct ServoConfig {
  const Law<6>* law = find_law<6>("pmj");
  Gain gain;
  std::optional<Saturation> saturation = Saturation{};
  LawOptions options;
  double period = 0.01;  // s between steps: the step applied is twist * period (quasi-Newton's secant)
};

// Throws std::invalid_argument naming what is wrong when the configuration is not usable.
void validate(const ServoConfig& config);

enum class ServoStatus {
  ok,
  rank_deficient,      // some directions dropped by the pseudo-inverse (see LawStatus)
  conundrum,           // MJP/PMJ turned out of the Chaumette Conundrum
  too_few_points,      // fewer than kMinimumPoints
  size_mismatch,       // current, desired and the state disagree on the number of points
  non_finite_input,    // NaN or infinity in a coordinate or a depth
  non_positive_depth,  // Z <= 0: a point on or behind the camera
  singular,            // the law's matrix cannot be inverted
  non_finite_output,   // the law produced NaN or infinity
};

// Whether the twist of a step with this status may be sent to a robot. Otherwise it is zero.
bool commands_motion(ServoStatus status);
std::string_view describe(ServoStatus status);

// Three points give six equations for the six twist components.
inline constexpr Eigen::Index kMinimumPoints = 3;

// Buffers sized for a number of points, and the history of the quasi-Newton laws.
struct ServoState {
  InteractionMatrix J_desired, J_current;
  Eigen::VectorXd error;
  QuasiNewtonMemory<6> memory;

  explicit ServoState(Eigen::Index points)
      : J_desired(2 * points, 6), J_current(2 * points, 6), error(2 * points) {}
  Eigen::Index points() const { return error.size() / 2; }
};

struct ServoOutput {
  Twist twist = Twist::Zero();
  ServoStatus status = ServoStatus::ok;
  double error_norm = 0.0;  // |Delta s| in normalised units, or NaN when the input was unusable
  double gain = 0.0;
  double saturation = 1.0;  // the factor applied, 1 when the twist was within the limits
};

ServoOutput servo_step(const ServoConfig& config, const PointFeatures& current, const PointFeatures& desired,
                       ServoState& state);

}  // namespace esm
