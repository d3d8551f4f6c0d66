#include "esm/camera_calibration.hpp"

#include <opencv2/core.hpp>

#include <cmath>
#include <stdexcept>

#include "esm/yaml_file.hpp"

namespace esm {

int read_image_side(const cv::FileNode& node, const std::string& what) {
  if (!node.isInt() && !node.isReal()) throw std::invalid_argument(what + " must be a whole number of pixels");
  const double value = static_cast<double>(node);
  if (!(value == std::floor(value)) || !(value >= kMinImageSide && value <= kMaxImageSide)) {
    throw std::invalid_argument(what + " must be a whole number of pixels in " + std::to_string(kMinImageSide) + ".." +
                                std::to_string(kMaxImageSide));
  }
  return static_cast<int>(value);
}

bool CameraCalibration::has_distortion() const {
  for (double k : distortion) {
    if (k != 0.0) return true;
  }
  return false;
}

void validate(const CameraCalibration& calibration) {
  const PinholeCamera& c = calibration.pinhole;
  if (!(c.fx > 0.0 && c.fy > 0.0 && std::isfinite(c.fx) && std::isfinite(c.fy))) {
    throw std::invalid_argument("camera: fx and fy must be finite and > 0");
  }
  if (!(std::isfinite(c.cx) && std::isfinite(c.cy))) throw std::invalid_argument("camera: cx and cy must be finite");
  if (c.width < kMinImageSide || c.height < kMinImageSide || c.width > kMaxImageSide || c.height > kMaxImageSide) {
    throw std::invalid_argument("camera: width and height must be " + std::to_string(kMinImageSide) + ".." +
                                std::to_string(kMaxImageSide) + " px");
  }
  for (const double k : calibration.distortion) {
    if (!std::isfinite(k)) throw std::invalid_argument("camera: a distortion coefficient is not finite");
  }
  const auto n = calibration.distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    throw std::invalid_argument("camera: OpenCV takes 4, 5, 8, 12 or 14 distortion coefficients, not " +
                                std::to_string(n));
  }
}

CameraCalibration load_camera_calibration(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs = open_yaml_file(path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("calibration '" + path + "': " + e.what());
  }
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
  // The pinhole model has no skew, and a camera matrix with another last row is not one.
  if (K.at<double>(0, 1) != 0.0 || K.at<double>(1, 0) != 0.0 || K.at<double>(2, 0) != 0.0 || K.at<double>(2, 1) != 0.0 ||
      K.at<double>(2, 2) != 1.0) {
    throw std::runtime_error("calibration '" + path +
                             "': camera_matrix must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew, K[2][2] = 1)");
  }
  CameraCalibration calibration;
  try {
    calibration.pinhole = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2),
                           read_image_side(require("image_width"), "image_width"),
                           read_image_side(require("image_height"), "image_height")};
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("calibration '" + path + "': " + e.what());
  }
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
