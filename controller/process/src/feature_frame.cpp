#include "esm/feature_frame.hpp"

namespace esm {

std::string_view describe(FrameProblem problem) {
  switch (problem) {
    case FrameProblem::none: return "ok";
    case FrameProblem::negative_count: return "malformed features: n is negative";
    case FrameProblem::count_mismatch: return "malformed features: n disagrees with the number of points sent";
    case FrameProblem::too_many_points: return "malformed features: more points than --max-points";
    case FrameProblem::bad_corner: return "malformed features: a corner index outside 0..3";
    case FrameProblem::duplicate_key: return "malformed features: a (tag id, corner) listed twice";
    case FrameProblem::non_finite: return "invalid features: NaN or infinity in a coordinate or a depth";
    case FrameProblem::non_positive_depth: return "invalid features: a depth is zero or negative";
  }
  return "unknown problem";
}

}  // namespace esm
