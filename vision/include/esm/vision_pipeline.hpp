#pragma once
// The vision pipeline: frame -> AprilTag detections -> corner features. It never throws on a bad
// frame: the problem lands in ImageFeatures::problem and the next frame is processed as usual.

#include "esm/apriltag_detector.hpp"
#include "esm/camera_calibration.hpp"
#include "esm/corner_features.hpp"
#include "esm/image_source.hpp"
#include "esm/scene.hpp"

namespace esm {

class VisionPipeline {
 public:
  // Throws std::invalid_argument on a bad calibration or bad options.
  VisionPipeline(const CameraCalibration& camera, TagSizes sizes, const AprilTagOptions& options = {});
  // The scene's camera and its tags of options.family.
  explicit VisionPipeline(const Scene& scene, const AprilTagOptions& options = {});

  ImageFeatures process(const Frame& frame);

  const CameraCalibration& camera() const { return camera_; }

 private:
  CameraCalibration camera_;
  TagSizes sizes_;
  AprilTagDetector detector_;
};

}  // namespace esm
