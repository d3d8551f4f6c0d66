#include "esm/image_source.hpp"

#include "esm/grey_image.hpp"

namespace esm {

Frame make_frame(const cv::Mat& image, std::int64_t utime, std::string name) {
  GreyImage grey = to_grey8(image);
  Frame frame;
  frame.utime = utime;
  frame.name = std::move(name);
  frame.grey = grey.grey;
  frame.problem = std::move(grey.problem);
  if (!grey.note.empty()) frame.notes.push_back(std::move(grey.note));
  return frame;
}

Frame failed_frame(std::int64_t utime, std::string name, std::string problem) {
  Frame frame;
  frame.utime = utime;
  frame.name = std::move(name);
  frame.problem = std::move(problem);
  return frame;
}

}  // namespace esm
