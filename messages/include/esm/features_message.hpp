#pragma once
// Between features_t (LCM) and FeatureFrame (the control loop's fixed-capacity copy).

#include <cstdint>
#include <span>

#include "esm/feature_frame.hpp"
#include "esm/features_t.hpp"

namespace esm {

// Copies and checks a message. The frame's problem says why a message is unusable: n negative or
// disagreeing with the points sent, more than max_points points, a corner outside 0..3, a key listed
// twice, a non-finite value or a depth <= 0. A refused frame holds no points.
void frame_from_message(const features_t& msg, std::int64_t arrival_ns, int max_points, FeatureFrame& frame);

features_t message_from_points(std::span<const FeaturePoint> points, std::int64_t utime, std::int64_t seq,
                               int camera_id = 0);

FeaturePoint point_from_message(const feature_point_t& p);
feature_point_t message_from_point(const FeaturePoint& p);

}  // namespace esm
