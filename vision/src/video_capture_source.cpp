#include "esm/video_capture_source.hpp"

#include <opencv2/videoio.hpp>

#include <filesystem>

#include "esm/process_clock.hpp"

namespace esm {

VideoCaptureSource::VideoCaptureSource(std::string name, bool live, int max_failures)
    : capture_(std::make_unique<cv::VideoCapture>()), name_(std::move(name)), live_(live),
      max_failures_(max_failures) {}

VideoCaptureSource VideoCaptureSource::video_file(const std::string& path) {
  VideoCaptureSource source("video '" + path + "'", false, 1);
  // Checked here: OpenCV's backends would each log their own failure to stderr.
  if (!std::filesystem::exists(path)) {
    source.missing_ = true;
    return source;
  }
  try {
    source.capture_->open(path);
  } catch (const cv::Exception&) {
    source.capture_->release();
  }
  return source;
}

VideoCaptureSource VideoCaptureSource::camera(int index, int max_failures) {
  VideoCaptureSource source("camera " + std::to_string(index), true, max_failures < 1 ? 1 : max_failures);
  try {
    source.capture_->open(index);
  } catch (const cv::Exception&) {
    source.capture_->release();
  }
  return source;
}

VideoCaptureSource::~VideoCaptureSource() = default;
VideoCaptureSource::VideoCaptureSource(VideoCaptureSource&&) noexcept = default;
VideoCaptureSource& VideoCaptureSource::operator=(VideoCaptureSource&&) noexcept = default;

std::optional<Frame> VideoCaptureSource::next() {
  if (!capture_->isOpened()) {
    if (open_reported_) return std::nullopt;
    open_reported_ = true;
    return failed_frame(0, name_, missing_ ? name_ + ": no such file" : "cannot open " + name_);
  }
  const std::string name = name_ + " #" + std::to_string(frame_index_);
  cv::Mat image;
  const bool ok = capture_->read(image) && !image.empty();
  const std::int64_t utime = live_ ? realtime_us() : static_cast<std::int64_t>(capture_->get(cv::CAP_PROP_POS_MSEC) * 1000.0);
  if (!ok) {
    // A video file's end is its last failed read; a camera may recover from a few.
    if (!live_ || ++failures_ >= max_failures_) {
      capture_->release();
      open_reported_ = true;
      return std::nullopt;
    }
    return failed_frame(utime, name, name_ + " returned no frame");
  }
  failures_ = 0;
  ++frame_index_;
  return make_frame(image, utime, name);
}

}  // namespace esm
