#pragma once
// Where images come from: rendered scenes, image files, a video file, a live camera, or frames pushed
// in by a process (LCM). Every source hands out the same Frame.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace esm {

struct Frame {
  std::int64_t utime = 0;          // microseconds; 0 when the source has no clock (image files)
  std::int64_t seq = -1;           // the sender's frame number when it has one (IMAGE messages), else -1
  std::string name;                // where it came from: a path, "camera 0 #12", "render #3"
  cv::Mat grey;                    // CV_8UC1; empty when the frame could not be had, see problem
  std::string problem;             // why grey is empty
  std::vector<std::string> notes;  // conversions made on the way (colour, 16-bit)
};

// A frame of any OpenCV image, converted to 8-bit grey (grey_image.hpp); an empty or unconvertible
// image gives a frame with a problem.
Frame make_frame(const cv::Mat& image, std::int64_t utime, std::string name);

// A frame that could not be had, with why.
Frame failed_frame(std::int64_t utime, std::string name, std::string problem);

class ImageSource {
 public:
  virtual ~ImageSource() = default;
  // The next frame, or nullopt when there is none: for files and videos, at the end; for a live
  // source, none yet. A frame that cannot be read comes back with a problem instead of ending the
  // stream, so one bad file does not stop a run.
  virtual std::optional<Frame> next() = 0;
  // A live source's frames come from outside (pushed images, poses to render): its nullopt means
  // "not yet", and the process keeps handling messages until one arrives.
  virtual bool live() const { return false; }
};

}  // namespace esm
