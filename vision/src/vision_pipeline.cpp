#include "esm/vision_pipeline.hpp"

#include "esm/grey_image.hpp"
#include "esm/process_clock.hpp"

namespace esm {

namespace {

const CameraCalibration& validated(const CameraCalibration& camera) {
  validate(camera);
  return camera;
}

}  // namespace

VisionPipeline::VisionPipeline(const CameraCalibration& camera, TagSizes sizes, const AprilTagOptions& options)
    : camera_(validated(camera)), sizes_(std::move(sizes)), detector_(options) {}

VisionPipeline::VisionPipeline(const Scene& scene, const AprilTagOptions& options)
    : VisionPipeline(scene.camera, tag_sizes(scene, options.family), options) {}

ImageFeatures VisionPipeline::process(const Frame& frame) {
  times_ = PipelineTimes{};
  std::vector<std::string> notes = frame.notes;
  std::string problem = frame.problem;
  cv::Mat grey = frame.grey;
  // Frames from our sources are already grey; one made by hand may not be.
  if (problem.empty() && grey.type() != CV_8UC1) {
    GreyImage converted = to_grey8(grey);
    grey = converted.grey;
    problem = converted.problem;
    if (!converted.note.empty()) notes.push_back(converted.note);
  }
  if (problem.empty() && grey.empty()) problem = "empty image";
  // AprilTag 3.3 crashes on 1x1 and 2x2 images and asserts below 32768 px a side.
  if (problem.empty() && (grey.cols < kMinImageSide || grey.rows < kMinImageSide || grey.cols > kMaxImageSide ||
                          grey.rows > kMaxImageSide)) {
    problem = "image size " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) + " outside the " +
              std::to_string(kMinImageSide) + ".." + std::to_string(kMaxImageSide) + " px the detector supports";
  }
  if (!problem.empty()) {
    ImageFeatures out;
    out.utime = frame.utime;
    out.name = frame.name;
    out.problem = problem;
    out.notes = notes;
    return out;
  }
  const std::int64_t start_ns = monotonic_ns();
  const std::vector<TagDetection> detections = detector_.detect(grey);
  const std::int64_t detected_ns = monotonic_ns();
  ImageFeatures out = corner_features(detections, sizes_, camera_);
  times_.detect_ns = detected_ns - start_ns;
  times_.features_ns = monotonic_ns() - detected_ns;
  out.utime = frame.utime;
  out.name = frame.name;
  out.notes.insert(out.notes.begin(), notes.begin(), notes.end());
  const PinholeCamera& c = camera_.pinhole;
  if (grey.cols != c.width || grey.rows != c.height) {
    out.notes.push_back("image is " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                        " but the calibration is for " + std::to_string(c.width) + "x" + std::to_string(c.height));
  }
  return out;
}

}  // namespace esm
