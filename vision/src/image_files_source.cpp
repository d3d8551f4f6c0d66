#include "esm/image_files_source.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

namespace esm {

namespace {

bool is_image_name(const std::filesystem::path& path) {
  static constexpr std::array<std::string_view, 12> kExtensions = {
      ".png", ".jpg", ".jpeg", ".bmp", ".pgm", ".ppm", ".pnm", ".pbm", ".tif", ".tiff", ".webp", ".jp2"};
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::find(kExtensions.begin(), kExtensions.end(), ext) != kExtensions.end();
}

bool is_pattern(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

}  // namespace

ImageFilesSource::ImageFilesSource(const std::vector<std::string>& files_folders_or_globs) {
  namespace fs = std::filesystem;
  for (const std::string& arg : files_folders_or_globs) {
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      std::vector<std::string> files;
      for (const auto& entry : fs::directory_iterator(arg, ec)) {
        if (entry.is_regular_file() && is_image_name(entry.path())) files.push_back(entry.path().string());
      }
      std::sort(files.begin(), files.end());
      if (files.empty()) entries_.push_back({arg, "folder '" + arg + "' holds no image files"});
      for (auto& f : files) entries_.push_back({std::move(f), {}});
    } else if (is_pattern(arg)) {
      std::vector<cv::String> files;
      try {
        cv::glob(arg, files, false);
      } catch (const cv::Exception&) {
        files.clear();
      }
      if (files.empty()) entries_.push_back({arg, "no file matches '" + arg + "'"});
      for (auto& f : files) entries_.push_back({std::move(f), {}});
    } else {
      entries_.push_back({arg, {}});
    }
  }
}

std::optional<Frame> ImageFilesSource::next() {
  if (next_ >= entries_.size()) return std::nullopt;
  const Entry& entry = entries_[next_++];
  if (!entry.problem.empty()) return failed_frame(0, entry.path, entry.problem);
  std::error_code ec;
  if (!std::filesystem::exists(entry.path, ec)) return failed_frame(0, entry.path, "no such file");
  cv::Mat image;
  try {
    image = cv::imread(entry.path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return failed_frame(0, entry.path, "cannot decode the image: " + e.msg);
  }
  if (image.empty()) return failed_frame(0, entry.path, "not a readable image file");
  return make_frame(image, 0, entry.path);
}

}  // namespace esm
