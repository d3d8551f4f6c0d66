#include "esm/pushed_frame_source.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace esm {

namespace {

struct Layout {
  int type;
  int bytes_per_pixel;
  int to_bgr;  // cv::COLOR_ code to reach OpenCV's channel order, or -1
};

Layout layout(PixelFormat format) {
  switch (format) {
    case PixelFormat::grey8: return {CV_8UC1, 1, -1};
    case PixelFormat::grey16: return {CV_16UC1, 2, -1};
    case PixelFormat::rgb8: return {CV_8UC3, 3, cv::COLOR_RGB2BGR};
    case PixelFormat::bgr8: return {CV_8UC3, 3, -1};
    case PixelFormat::rgba8: return {CV_8UC4, 4, cv::COLOR_RGBA2BGRA};
    case PixelFormat::bgra8: return {CV_8UC4, 4, -1};
  }
  return {CV_8UC1, 1, -1};
}

}  // namespace

Frame frame_from_buffer(const RawFrame& raw) {
  const Layout l = layout(raw.format);
  if (raw.width <= 0 || raw.height <= 0) {
    return failed_frame(raw.utime, raw.name,
                        "empty image (" + std::to_string(raw.width) + "x" + std::to_string(raw.height) + ")");
  }
  if (raw.stride < raw.width * l.bytes_per_pixel) {
    return failed_frame(raw.utime, raw.name,
                        "stride " + std::to_string(raw.stride) + " is less than width x bytes per pixel (" +
                            std::to_string(raw.width * l.bytes_per_pixel) + ")");
  }
  const std::size_t needed = static_cast<std::size_t>(raw.stride) * (raw.height - 1) +
                             static_cast<std::size_t>(raw.width) * l.bytes_per_pixel;
  if (raw.data.size() < needed) {
    return failed_frame(raw.utime, raw.name,
                        std::to_string(raw.data.size()) + " bytes, " + std::to_string(needed) + " needed");
  }
  // A view of the caller's bytes; make_frame converts (which copies) or we clone before returning.
  const cv::Mat view(raw.height, raw.width, l.type, const_cast<std::uint8_t*>(raw.data.data()),
                     static_cast<std::size_t>(raw.stride));
  cv::Mat image = view;
  if (l.to_bgr >= 0) cv::cvtColor(view, image, l.to_bgr);
  Frame frame = make_frame(image, raw.utime, raw.name);
  if (!frame.grey.empty() && frame.grey.data == view.data) frame.grey = frame.grey.clone();
  return frame;
}

PushedFrameSource::PushedFrameSource(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

void PushedFrameSource::push(const RawFrame& raw) {
  if (queue_.size() >= capacity_) {
    queue_.pop_front();
    ++dropped_;
  }
  Frame frame = frame_from_buffer(raw);
  frame.seq = raw.seq;
  queue_.push_back(std::move(frame));
}

std::optional<Frame> PushedFrameSource::next() {
  if (queue_.empty()) return std::nullopt;
  Frame frame = std::move(queue_.front());
  queue_.pop_front();
  return frame;
}

}  // namespace esm
