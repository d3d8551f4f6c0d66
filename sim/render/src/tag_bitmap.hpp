#pragma once
// A tag's bitmap from AprilTag's family codes, with the geometry needed to place it.

#include <string>

#include <opencv2/core/mat.hpp>

namespace esm {

struct TagBitmap {
  cv::Mat pixels;             // CV_8UC1, total_width x total_width: 0 black, 255 white
  int width_at_border = 0;    // cells across the black square (the tag's side)
  int total_width = 0;        // cells across the whole bitmap, its white border included
};

// Throws std::invalid_argument for an unknown family or an id the family does not have.
TagBitmap tag_bitmap(const std::string& family, int id);

}  // namespace esm
