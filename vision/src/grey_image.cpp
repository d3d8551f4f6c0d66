#include "esm/grey_image.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace esm {

namespace {

std::string depth_name(int depth) {
  switch (depth) {
    case CV_8S: return "8-bit signed";
    case CV_16S: return "16-bit signed";
    case CV_32S: return "32-bit integer";
    case CV_32F: return "32-bit float";
    case CV_64F: return "64-bit float";
    default: return "depth " + std::to_string(depth);
  }
}

}  // namespace

GreyImage to_grey8(const cv::Mat& image) {
  GreyImage out;
  if (image.empty()) {
    out.problem = "empty image";
    return out;
  }
  const int channels = image.channels();
  if (channels != 1 && channels != 3 && channels != 4) {
    out.problem = "unsupported image with " + std::to_string(channels) + " channels (expected 1, 3 or 4)";
    return out;
  }
  if (image.depth() != CV_8U && image.depth() != CV_16U) {
    out.problem = "unsupported " + depth_name(image.depth()) + " image (expected 8 or 16 bits unsigned)";
    return out;
  }
  cv::Mat grey = image;
  if (channels != 1) {
    cv::cvtColor(image, grey, channels == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    out.note = "colour image (" + std::to_string(channels) + " channels) converted to grey";
  }
  if (grey.depth() == CV_16U) {
    double max_value = 0.0;
    cv::minMaxLoc(grey, nullptr, &max_value);
    int bits = 8;
    while (bits < 16 && max_value > (1 << bits) - 1) ++bits;
    grey.convertTo(grey, CV_8U, 255.0 / ((1 << bits) - 1));
    if (!out.note.empty()) out.note += "; ";
    out.note += "16-bit image scaled to 8 bits (its values fit in " + std::to_string(bits) + " bits)";
  }
  out.grey = grey;
  return out;
}

}  // namespace esm
