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

}  // namespace esm
