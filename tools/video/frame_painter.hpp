#pragma once
// Draws one video frame: the camera image with the detected corners (dots), the desired corners
// (rings) and the error vectors from each detected corner to its desired place, coloured by tag, the
// paths the corners took so far, and below it a strip plot of the pixel error over the whole run
// with a cursor at the frame's time.

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "run_index.hpp"

namespace esm::video {

// The colour of a tag's overlays (BGR), the same for every frame and in docs/viewer.md.
cv::Scalar tag_colour(int tag_id);

class FramePainter {
 public:
  FramePainter(const RunIndex& run, int image_width);

  // camera: the camera image, grey or BGR; corners: the features detected in it (may be empty);
  // log_us: the frame's log time. Returns a BGR image, image_width wide, the image above the plot.
  cv::Mat paint(const cv::Mat& camera, const std::vector<Corner>& corners, std::int64_t log_us);

  int plot_height() const { return kPlotHeight; }

 private:
  static constexpr int kPlotHeight = 130;
  cv::Mat plot_strip(std::int64_t log_us) const;

  const RunIndex& run_;
  int width_;
  std::map<std::pair<int, int>, std::vector<cv::Point2d>> tails_;  // (tag, corner) -> path so far
  std::int64_t t0_us_ = 0;
  std::int64_t t1_us_ = 1;
};

}  // namespace esm::video
