#pragma once
// The vision pipeline: frame -> AprilTag detections -> corner features. It never throws on a bad
// frame: the problem lands in ImageFeatures::problem and the next frame is processed as usual.
// It times its two stages on the monotonic clock, so that a process can say where a frame's time went.

#include <cstdint>

#include "esm/apriltag_detector.hpp"
#include "esm/camera_calibration.hpp"
#include "esm/corner_features.hpp"
#include "esm/image_source.hpp"
#include "esm/scene.hpp"

namespace esm {

// ns spent by the last process() call in each stage; 0 for a stage it did not reach.
struct PipelineTimes {
  std::int64_t detect_ns = 0;    // the AprilTag detection
  std::int64_t features_ns = 0;  // detections -> corner features (undistortion, depth)
};

class VisionPipeline {
 public:
  // Throws std::invalid_argument on a bad calibration or bad options.
  VisionPipeline(const CameraCalibration& camera, TagSizes sizes, const AprilTagOptions& options = {});
  // The scene's camera and its tags of options.family.
  explicit VisionPipeline(const Scene& scene, const AprilTagOptions& options = {});

  ImageFeatures process(const Frame& frame);

  const CameraCalibration& camera() const { return camera_; }
  const PipelineTimes& last_times() const { return times_; }

 private:
  CameraCalibration camera_;
  TagSizes sizes_;
  AprilTagDetector detector_;
  PipelineTimes times_;
};

}  // namespace esm
