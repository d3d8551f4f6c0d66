#include "commands.hpp"
#include "io.hpp"

namespace esm::cli {

Eigen::Matrix3Xd target_from(const Flags& flags) {
  const auto path = flags.text("points");
  return path ? read_points_csv(*path) : default_target();
}

IbvsRunOptions camera_run_options(const Flags& flags) {
  IbvsRunOptions options;
  options.servo.gain.constant = flags.number("gain", options.servo.gain.constant);
  options.servo.period = flags.number("dt", options.servo.period);
  options.max_iterations = flags.integer("max-iter", options.max_iterations);
  options.tolerance = flags.number("tol", options.tolerance);
  if (flags.has("no-saturation")) options.servo.saturation.reset();
  if (const auto problem = validate(options.servo)) throw UsageError(*problem);
  if (options.max_iterations < 0) throw UsageError("--max-iter must be non-negative");
  if (!(options.tolerance > 0.0)) throw UsageError("--tol must be positive");
  return options;
}

}  // namespace esm::cli
