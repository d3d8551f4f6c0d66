#pragma once
// AprilTag detection (AprilTag 3): tags and their corners in pixels, nothing more.
//
// Pixel coordinates follow camera.hpp (pixel centres at integers). AprilTag's own output puts them at
// half-integers, so its corners are shifted by -0.5 px on both axes here: compare raw AprilTag numbers
// (ViSP's reference files, say) only after the same shift.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

struct apriltag_detector;

namespace esm {

// AprilTag's own knobs, plus the two thresholds that reject weak decodes.
struct AprilTagOptions {
  std::string family = "tag36h11";
  float quad_decimate = 1.0f;     // detect quads on an image this many times smaller (faster, misses small tags)
  float quad_sigma = 0.0f;        // Gaussian blur before segmentation, pixels (helps on noisy images)
  bool refine_edges = true;       // snap the quad's edges to the full-resolution gradients: keep it on
  double decode_sharpening = 0.25;
  int nthreads = 1;               // 2 was slower than 1 on a 2-core machine (docs/dependencies.md)
  float min_decision_margin = 20.0f;  // reject decodes whose bits are this close to the threshold
  int max_hamming = 2;            // bits the decoder may correct; >= 3 costs hundreds of MB
};

// The running system's quad_decimate (esm-vision's default): quads are segmented on a half-size image
// and their edges still refined on the full one (refine_edges), so on the 60 views of
// tests/vision/accuracy_test.cpp the corners are as accurate as at 1 (median 0.058 against 0.060 px)
// while detection takes 0.3 of the time (esm-bench-vision, docs/benchmarks.md). The cost is range,
// halved: a tag is found from about 16 px of side, against 8 px at 1. Offline tools keep 1.
inline constexpr float kRealTimeQuadDecimate = 2.0f;

// Throws std::invalid_argument naming the first bad option.
void validate(const AprilTagOptions& options);

struct TagDetection {
  int id = 0;
  int hamming = 0;
  float decision_margin = 0.0f;
  std::array<Eigen::Vector2d, 4> corners_px;  // AprilTag's corner order, camera.hpp's pixel coordinates
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
};

// Not thread-safe: one detector per thread.
class AprilTagDetector {
 public:
  explicit AprilTagDetector(const AprilTagOptions& options = {});
  ~AprilTagDetector();
  AprilTagDetector(AprilTagDetector&&) noexcept;
  AprilTagDetector& operator=(AprilTagDetector&&) noexcept;
  AprilTagDetector(const AprilTagDetector&) = delete;
  AprilTagDetector& operator=(const AprilTagDetector&) = delete;

  // grey must be CV_8UC1 (see to_grey8); it is read in place. Detections are sorted by id.
  std::vector<TagDetection> detect(const cv::Mat& grey);

  const AprilTagOptions& options() const;

  // AprilTag's own detector, configured from the options: the baseline the benchmarks measure this
  // wrapper against.
  apriltag_detector* native_handle();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};


}  // namespace esm
