#include "esm/controller_config.hpp"

#include <stdexcept>
#include <cmath>

namespace esm {

void validate(const ControllerConfig& c) {
  validate(c.servo);
  if (c.min_points < 4) throw std::invalid_argument("--min-points must be at least 4");
  if (c.max_points < c.min_points || c.max_points > kFrameCapacity) {
    throw std::invalid_argument("--max-points must be between --min-points and " + std::to_string(kFrameCapacity));
  }
  if (static_cast<int>(c.desired.size()) < c.min_points) {
    throw std::invalid_argument("only " + std::to_string(c.desired.size()) + " desired points; at least --min-points (" +
           std::to_string(c.min_points) + ") are needed");
  }
  for (std::size_t i = 1; i < c.desired.size(); ++i) {
    if (!(c.desired[i - 1].key < c.desired[i].key)) throw std::invalid_argument("the desired features must be sorted by key, without repeats");
  }
  if (!(c.stale_after >= kMinStaleAfter && c.stale_after <= kMaxStaleAfter)) {
    throw std::invalid_argument("--stale-after must be in [" + std::to_string(kMinStaleAfter) + ", " +
                                std::to_string(kMaxStaleAfter) + "] s");
  }
  if (!(c.converged_px > 0.0 && std::isfinite(c.converged_px))) throw std::invalid_argument("--converged-px must be positive");
  if (c.converged_frames < 1) throw std::invalid_argument("--converged-frames must be at least 1");
  if (!(c.fx > 0.0 && c.fy > 0.0 && std::isfinite(c.fx + c.fy))) throw std::invalid_argument("the focal lengths must be positive");
}

}  // namespace esm
