#pragma once
// The detector reads 8-bit grey images. This is the one place other images are converted.

#include <string>

#include <opencv2/core/mat.hpp>

namespace esm {

struct GreyImage {
  cv::Mat grey;         // CV_8UC1; empty when the input cannot be converted, see problem
  std::string problem;  // why grey is empty
  std::string note;     // what was converted, empty when the input was already 8-bit grey
};

// 8-bit grey passes through without a copy. Colour (BGR, BGRA: OpenCV's order) becomes grey. A 16-bit
// image is scaled by 255 / (2^b - 1), b the fewest bits that hold its largest value (at least 8), so
// that 10- and 12-bit sensor data stored in 16 bits fills the 8-bit range. Anything else is a problem.
GreyImage to_grey8(const cv::Mat& image);

}  // namespace esm
