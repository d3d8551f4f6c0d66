#pragma once
// Image files, in order: each argument is a file, a folder (its image files, sorted by name) or a glob
// pattern (cv::glob, e.g. "shots/*.png").

#include <cstddef>
#include <string>
#include <vector>

#include "esm/image_source.hpp"

namespace esm {

class ImageFilesSource : public ImageSource {
 public:
  explicit ImageFilesSource(const std::vector<std::string>& files_folders_or_globs);
  std::optional<Frame> next() override;
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::string path;
    std::string problem;  // set when an argument matched nothing
  };
  std::vector<Entry> entries_;
  std::size_t next_ = 0;
};

}  // namespace esm
