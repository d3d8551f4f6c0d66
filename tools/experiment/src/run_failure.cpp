#include "esm/run_failure.hpp"

namespace esm {

std::string_view failure_name(RunFailure failure) {
  switch (failure) {
    case RunFailure::none: return "";
    case RunFailure::behind_camera: return "behind_camera";
    case RunFailure::left_fov: return "left_fov";
    case RunFailure::diverged: return "diverged";
    case RunFailure::max_iterations: return "max_iterations";
    case RunFailure::invalid_input: return "invalid_input";
  }
  return "invalid_input";
}

std::optional<RunFailure> failure_from_name(std::string_view name) {
  for (const RunFailure f : {RunFailure::none, RunFailure::behind_camera, RunFailure::left_fov, RunFailure::diverged,
                             RunFailure::max_iterations, RunFailure::invalid_input}) {
    if (failure_name(f) == name) return f;
  }
  return std::nullopt;
}

}  // namespace esm
