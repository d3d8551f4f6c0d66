#include "esm/feature_point.hpp"

#include <cmath>

namespace esm {

PointProblem check_point(const FeaturePoint& p) {
  if (p.key.corner < 0 || p.key.corner > 3) return PointProblem::bad_corner;
  if (!(std::isfinite(p.u) && std::isfinite(p.v) && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
    return PointProblem::non_finite;
  }
  if (!(p.z > 0.0)) return PointProblem::non_positive_depth;
  if (p.z < kMinDepth || p.z > kMaxDepth || std::abs(p.x) > kMaxNormalised || std::abs(p.y) > kMaxNormalised ||
      std::abs(p.u) > kMaxPixel || std::abs(p.v) > kMaxPixel) {
    return PointProblem::out_of_range;
  }
  return PointProblem::none;
}

std::string_view describe(PointProblem problem) {
  switch (problem) {
    case PointProblem::none: return "usable";
    case PointProblem::bad_corner: return "the corner must be 0..3";
    case PointProblem::non_finite: return "a non-finite coordinate or depth";
    case PointProblem::non_positive_depth: return "a depth <= 0";
    case PointProblem::out_of_range: return "a depth outside 1 mm..1 km, |x| or |y| above 10, or a pixel beyond 1e5";
  }
  return "unknown point problem";
}

}  // namespace esm
