#include "esm/features_message.hpp"

#include <algorithm>

namespace esm {
namespace {

FrameProblem frame_problem(PointProblem problem) {
  switch (problem) {
    case PointProblem::none: return FrameProblem::none;
    case PointProblem::bad_corner: return FrameProblem::bad_corner;
    case PointProblem::non_finite: return FrameProblem::non_finite;
    case PointProblem::non_positive_depth: return FrameProblem::non_positive_depth;
    case PointProblem::out_of_range: return FrameProblem::out_of_range;
  }
  return FrameProblem::non_finite;
}

// Quadratic, but a frame holds at most kFrameCapacity points and this runs on the LCM thread.
bool has_duplicate(const FeatureFrame& f) {
  for (int i = 0; i < f.n; ++i) {
    for (int j = i + 1; j < f.n; ++j) {
      if (f.points[static_cast<std::size_t>(i)].key == f.points[static_cast<std::size_t>(j)].key) return true;
    }
  }
  return false;
}

}  // namespace

FeaturePoint point_from_message(const feature_point_t& p) {
  return {{p.tag_id, p.corner}, p.u, p.v, p.x, p.y, p.z};
}

feature_point_t message_from_point(const FeaturePoint& p) {
  feature_point_t m{};
  m.tag_id = p.key.tag_id;
  m.corner = static_cast<std::int8_t>(p.key.corner);
  m.u = p.u;
  m.v = p.v;
  m.x = p.x;
  m.y = p.y;
  m.z = p.z;
  return m;
}

void frame_from_message(const features_t& msg, std::int64_t arrival_ns, int max_points, FeatureFrame& frame) {
  frame.seq = msg.seq;
  frame.utime = msg.utime;
  frame.arrival_ns = arrival_ns;
  frame.camera_id = msg.camera_id;
  frame.sent = msg.n;
  frame.n = 0;
  frame.problem = FrameProblem::none;
  if (msg.n < 0) {
    frame.problem = FrameProblem::negative_count;
  } else if (static_cast<std::size_t>(msg.n) != msg.points.size()) {
    frame.problem = FrameProblem::count_mismatch;
  } else if (msg.n > std::min(max_points, kFrameCapacity)) {
    frame.problem = FrameProblem::too_many_points;
  }
  if (frame.problem != FrameProblem::none) return;

  for (int i = 0; i < msg.n; ++i) {
    const FeaturePoint p = point_from_message(msg.points[static_cast<std::size_t>(i)]);
    if (const FrameProblem problem = frame_problem(check_point(p)); problem != FrameProblem::none) {
      frame.problem = problem;
      frame.n = 0;
      return;
    }
    frame.points[static_cast<std::size_t>(i)] = p;
  }
  frame.n = msg.n;
  if (has_duplicate(frame)) {
    frame.problem = FrameProblem::duplicate_key;
    frame.n = 0;
  }
}

features_t message_from_points(std::span<const FeaturePoint> points, std::int64_t utime, std::int64_t seq,
                               int camera_id) {
  features_t m{};
  m.utime = utime;
  m.seq = seq;
  m.camera_id = camera_id;
  m.n = static_cast<std::int32_t>(points.size());
  m.points.reserve(points.size());
  for (const FeaturePoint& p : points) m.points.push_back(message_from_point(p));
  return m;
}

}  // namespace esm
