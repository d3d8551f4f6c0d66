#include "esm/calibration_file.hpp"

#include <opencv2/core.hpp>

#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace esm {

namespace {

std::string temporary_beside(const std::string& path) {
  const std::filesystem::path p(path);
  std::string name = p.filename().string();
  name.append(".tmp-").append(std::to_string(::getpid()));
  name.insert(name.begin(), '.');
  return (p.parent_path() / name).string();
}

void commit(const std::string& temporary, const std::string& path, const std::function<void(const std::string&)>& check) {
  try {
    check(temporary);
    std::filesystem::rename(temporary, path);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("not writing '" + path + "': " + e.what());
  }
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& text,
                           const std::function<void(const std::string&)>& check) {
  const std::string temporary = temporary_beside(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + temporary + "'");
  }
  commit(temporary, path, check);
}

void write_calibration_file(const std::string& path, const CameraCalibrationResult& r) {
  const std::string temporary = temporary_beside(path);
  try {
    cv::FileStorage fs(temporary, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw std::runtime_error("cannot open it for writing");
    const std::time_t now = std::time(nullptr);
    char when[64];
    std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    fs << "calibration_time" << when;
    fs << "image_width" << r.camera.pinhole.width << "image_height" << r.camera.pinhole.height;
    const PinholeCamera& c = r.camera.pinhole;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1));
    std::vector<double> distortion = r.camera.distortion;
    if (distortion.empty()) distortion.assign(5, 0.0);
    fs << "distortion_coefficients" << cv::Mat(distortion).t();
    fs << "distortion_model" << std::string(describe(r.model)) << "flags" << r.flags;
    fs.writeComment("Reprojection errors in pixels: overall RMS, then the RMS of each view (view_names).");
    fs << "rms_reprojection_error" << r.rms_px;
    fs << "nframes" << static_cast<int>(r.view_names.size());
    fs << "per_view_reprojection_errors" << cv::Mat(r.per_view_rms_px).t();
    fs << "view_names" << r.view_names;
    fs.writeComment("One standard deviation: [fx, fy, cx, cy] in pixels, then each distortion coefficient.");
    fs << "camera_matrix_std_deviations" << cv::Mat(std::vector<double>(r.intrinsics_stddev.begin(), r.intrinsics_stddev.end())).t();
    std::vector<double> distortion_stddev = r.distortion_stddev;
    if (distortion_stddev.empty()) distortion_stddev.assign(5, 0.0);
    fs << "distortion_std_deviations" << cv::Mat(distortion_stddev).t();
    std::vector<std::string> rejected;
    for (const RejectedView& v : r.rejected) rejected.push_back(v.name + ": " + v.reason);
    fs << "rejected_views" << rejected;
    fs << "warnings" << r.warnings;
    fs.release();
  } catch (const cv::Exception& e) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("not writing '" + path + "': " + e.msg);
  }
  commit(temporary, path, [&](const std::string& written) {
    const CameraCalibration back = load_camera_calibration(written);
    if (back.pinhole.fx != r.camera.pinhole.fx || back.pinhole.width != r.camera.pinhole.width) {
      throw std::runtime_error("the file read back differs from the calibration");
    }
  });
}

}  // namespace esm
