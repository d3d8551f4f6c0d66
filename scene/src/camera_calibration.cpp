#include "esm/camera_calibration.hpp"

#include <opencv2/core.hpp>

#include <filesystem>
#include <stdexcept>

namespace esm {

bool CameraCalibration::has_distortion() const {
  for (double k : distortion) {
    if (k != 0.0) return true;
  }
  return false;
}

void validate(const CameraCalibration& calibration) {
  const PinholeCamera& c = calibration.pinhole;
  if (!(c.fx > 0.0) || !(c.fy > 0.0)) throw std::invalid_argument("camera: fx and fy must be > 0");
  if (c.width <= 0 || c.height <= 0) throw std::invalid_argument("camera: width and height must be > 0");
  const auto n = calibration.distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    throw std::invalid_argument("camera: OpenCV takes 4, 5, 8, 12 or 14 distortion coefficients, not " +
                                std::to_string(n));
  }
}

CameraCalibration load_camera_calibration(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("calibration '" + path + "': no such file");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("calibration '" + path + "': not a readable YAML/XML file (" + e.msg + ")");
  }
  if (!fs.isOpened()) throw std::runtime_error("calibration '" + path + "': cannot open the file");
  auto require = [&](const char* key) {
    cv::FileNode node = fs[key];
    if (node.empty()) throw std::runtime_error("calibration '" + path + "': missing key '" + key + "'");
    return node;
  };
  cv::Mat K;
  cv::Mat D;
  require("camera_matrix") >> K;
  if (K.rows != 3 || K.cols != 3) throw std::runtime_error("calibration '" + path + "': camera_matrix is not 3x3");
  K.convertTo(K, CV_64F);
  CameraCalibration calibration;
  calibration.pinhole = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2),
                         static_cast<int>(require("image_width")), static_cast<int>(require("image_height"))};
  if (!fs["distortion_coefficients"].empty()) {
    fs["distortion_coefficients"] >> D;
    D.convertTo(D, CV_64F);
    calibration.distortion.assign(D.begin<double>(), D.end<double>());
  }
  try {
    validate(calibration);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("calibration '" + path + "': " + e.what());
  }
  return calibration;
}

}  // namespace esm
