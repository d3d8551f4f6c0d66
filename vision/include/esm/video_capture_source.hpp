#pragma once
// A video file or a live camera, through cv::VideoCapture.

#include <memory>
#include <string>

#include "esm/image_source.hpp"

namespace cv {
class VideoCapture;
}

namespace esm {

class VideoCaptureSource : public ImageSource {
 public:
  // A video file: utime is the frame's position in the video.
  static VideoCaptureSource video_file(const std::string& path);
  // A live camera by index: utime is the wall clock when the frame arrived. The stream ends after
  // max_failures reads in a row return nothing.
  static VideoCaptureSource camera(int index, int max_failures = 10);

  ~VideoCaptureSource() override;
  VideoCaptureSource(VideoCaptureSource&&) noexcept;
  VideoCaptureSource& operator=(VideoCaptureSource&&) noexcept;

  std::optional<Frame> next() override;

 private:
  VideoCaptureSource(std::string name, bool live, int max_failures);

  std::unique_ptr<cv::VideoCapture> capture_;
  std::string name_;
  bool live_ = false;
  int max_failures_ = 0;
  int failures_ = 0;
  long frame_index_ = 0;
  bool open_reported_ = false;
  bool missing_ = false;
};

}  // namespace esm
