#pragma once
// Why a simulated run stopped before reaching its tolerance.

#include <optional>
#include <string_view>

namespace esm {

enum class RunFailure {
  none,            // converged
  behind_camera,   // a point came closer than the minimum depth (or behind the camera)
  left_fov,        // a point left the camera's image
  diverged,        // the error or the distance blew up, or the law could not produce a step
  max_iterations,  // still above the tolerance after the last iteration
  invalid_input,   // the scenario or the options were unusable; the message says why
};

// The names of the CLI's JSON summaries: "", "behind_camera", "left_fov", "diverged",
// "max_iterations", "invalid_input".
std::string_view failure_name(RunFailure failure);

// The failure that failure_name names; nullopt for any other text.
std::optional<RunFailure> failure_from_name(std::string_view name);

}  // namespace esm
