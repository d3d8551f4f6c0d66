#pragma once
// The subcommands of esm-experiment. Each parses its flags, runs, and returns the exit code;
// bad flags throw UsageError (exit 2), unusable files std::runtime_error (exit 1).

#include <span>

#include "esm/ibvs_simulation.hpp"
#include "flags.hpp"

namespace esm::cli {

int toy_command(std::span<const char* const> args);
int ibvs_command(std::span<const char* const> args);
int sweep_command(std::span<const char* const> args);
int convergence_command(std::span<const char* const> args);

// The flags every camera run shares; their help states the defaults of camera_run_options().
inline constexpr FlagSpec kPointsFlag{"points", "FILE",
                                      "CSV rows X,Y,Z (m, desired camera frame); default: 6 points, a 0.4 x 0.3 m grid "
                                      "at Z = 1 m"};
inline constexpr FlagSpec kGainFlag{"gain", "LAMBDA", "the gain lambda of v = -lambda d (default 1)"};
inline constexpr FlagSpec kDtFlag{"dt", "SECONDS", "the step: T <- T exp(v dt) (default 0.04)"};
inline constexpr FlagSpec kMaxIterFlag{"max-iter", "N", "the most twists applied (default 2000)"};
inline constexpr FlagSpec kTolFlag{"tol", "E", "converged when |Delta s| < E (default 1e-6)"};
inline constexpr FlagSpec kNoSaturationFlag{"no-saturation", "",
                                            "do not limit the twist (default: |v| <= 0.5 m/s and |w| <= 1 rad/s by one "
                                            "common factor, which keeps its direction)"};
inline constexpr FlagSpec kCameraFlag{"camera", "",
                                      "fail when a point leaves a 640 x 480 image with f = 600 px (default: an "
                                      "unbounded image plane)"};

// The target and the run options from those flags.
Eigen::Matrix3Xd target_from(const Flags& flags);
IbvsRunOptions camera_run_options(const Flags& flags);

}  // namespace esm::cli
