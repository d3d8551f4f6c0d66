#include "esm/controller_config.hpp"

#include <cmath>

namespace esm {

std::optional<std::string> validate(const ControllerConfig& c) {
  if (auto problem = validate(c.servo)) return problem;
  if (c.min_points < 4) return "--min-points must be at least 4";
  if (c.max_points < c.min_points || c.max_points > kFrameCapacity) {
    return "--max-points must be between --min-points and " + std::to_string(kFrameCapacity);
  }
  if (static_cast<int>(c.desired.size()) < c.min_points) {
    return "only " + std::to_string(c.desired.size()) + " desired points; at least --min-points (" +
           std::to_string(c.min_points) + ") are needed";
  }
  for (std::size_t i = 1; i < c.desired.size(); ++i) {
    if (!(c.desired[i - 1].key < c.desired[i].key)) return "the desired features must be sorted by key, without repeats";
  }
  if (!(c.stale_after > 0.0 && std::isfinite(c.stale_after))) return "--stale-after must be positive";
  if (!(c.converged_px > 0.0 && std::isfinite(c.converged_px))) return "--converged-px must be positive";
  if (c.converged_frames < 1) return "--converged-frames must be at least 1";
  if (!(c.fx > 0.0 && c.fy > 0.0 && std::isfinite(c.fx + c.fy))) return "the focal lengths must be positive";
  return std::nullopt;
}

}  // namespace esm
