#include "esm/scene.hpp"

#include <opencv2/core.hpp>

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "esm/yaml_file.hpp"

namespace esm {

void validate(const Scene& scene) {
  validate(scene.camera);
  if (scene.tags.empty()) throw std::invalid_argument("the scene lists no tags");
  std::set<int> ids;
  for (std::size_t i = 0; i < scene.tags.size(); ++i) {
    const Tag& tag = scene.tags[i];
    const std::string name = "tag " + std::to_string(i) + " (id " + std::to_string(tag.id) + ")";
    if (tag.family.empty()) throw std::invalid_argument(name + ": empty family");
    if (tag.id < 0) throw std::invalid_argument(name + ": the id must be >= 0");
    if (!(tag.side > 0.0 && tag.side < 100.0)) {
      throw std::invalid_argument(name + ": side must be in (0, 100) (metres, the black square)");
    }
    if (!tag.T_world_tag.matrix().allFinite()) throw std::invalid_argument(name + ": the pose is not finite");
    if (tag.family != scene.tags.front().family) {
      throw std::invalid_argument(name + ": family " + tag.family + " differs from " + scene.tags.front().family +
                                  "; a scene holds one tag family (the detector looks for one)");
    }
    if (!ids.insert(tag.id).second) throw std::invalid_argument(name + ": id listed twice");
  }
}

namespace {

double read_number(const cv::FileNode& node, const std::string& what) {
  if (!node.isReal() && !node.isInt()) throw std::runtime_error(what + " must be a number");
  const double value = static_cast<double>(node);
  if (!std::isfinite(value)) throw std::runtime_error(what + " must be finite");
  return value;
}

// A tag id: a whole number that fits an int, never truncated (0.7 is not 0).
int read_id(const cv::FileNode& node, const std::string& what) {
  const double value = read_number(node, what);
  if (value != std::floor(value) || value < 0 || value > 2147483647.0) {
    throw std::runtime_error(what + " must be a whole number from 0 to 2147483647");
  }
  return static_cast<int>(value);
}

std::vector<double> read_numbers(const cv::FileNode& node, const std::string& what) {
  if (!node.isSeq()) throw std::runtime_error(what + " must be a list of numbers");
  std::vector<double> values;
  for (const auto& item : node) values.push_back(read_number(item, what));
  return values;
}

CameraCalibration read_camera(const cv::FileNode& node, const std::filesystem::path& scene_dir) {
  if (node.empty()) throw std::runtime_error("missing 'camera'");
  if (!node["calibration"].empty()) {
    std::filesystem::path calibration = static_cast<std::string>(node["calibration"]);
    if (calibration.is_relative()) calibration = scene_dir / calibration;
    return load_camera_calibration(calibration.string());
  }
  CameraCalibration camera;
  auto number = [&](const char* key) {
    if (node[key].empty()) throw std::runtime_error(std::string("camera: missing '") + key + "'");
    return read_number(node[key], std::string("camera.") + key);
  };
  auto side = [&](const char* key) {
    if (node[key].empty()) throw std::runtime_error(std::string("camera: missing '") + key + "'");
    try {
      return read_image_side(node[key], std::string("camera.") + key);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  };
  camera.pinhole = {number("fx"), number("fy"), number("cx"), number("cy"), side("width"), side("height")};
  if (!node["distortion"].empty()) camera.distortion = read_numbers(node["distortion"], "camera.distortion");
  return camera;
}

Tag read_tag(const cv::FileNode& node, std::size_t index) {
  const std::string name = "tags[" + std::to_string(index) + "]";
  Tag tag;
  if (node["id"].empty()) throw std::runtime_error(name + ": missing 'id'");
  if (node["side"].empty()) throw std::runtime_error(name + ": missing 'side' (metres, the black square)");
  tag.id = read_id(node["id"], name + ".id");
  tag.side = read_number(node["side"], name + ".side");
  if (!node["family"].empty()) tag.family = static_cast<std::string>(node["family"]);
  if (!node["pose"].empty()) {
    const auto pose = read_numbers(node["pose"], name + ".pose");
    if (pose.size() != 6) throw std::runtime_error(name + ".pose must be [tx, ty, tz, rx, ry, rz]");
    tag.T_world_tag = pose_from_vector(Vector6d(pose.data()));
  }
  return tag;
}

}  // namespace

Scene load_scene(const std::string& path) {
  const std::string where = "scene '" + path + "': ";
  try {
    const cv::FileStorage fs = open_yaml_file(path);
    Scene scene;
    scene.camera = read_camera(fs["camera"], std::filesystem::path(path).parent_path());
    const cv::FileNode tags = fs["tags"];
    if (!tags.isSeq()) throw std::runtime_error("'tags' must be a list");
    std::size_t index = 0;
    for (const auto& node : tags) scene.tags.push_back(read_tag(node, index++));
    validate(scene);
    return scene;
  } catch (const cv::Exception& e) {
    throw std::runtime_error(where + "not a readable scene: " + e.msg);
  } catch (const std::exception& e) {
    throw std::runtime_error(where + e.what());
  }
}

const Tag* find_tag(const Scene& scene, int id) {
  for (const Tag& tag : scene.tags) {
    if (tag.id == id) return &tag;
  }
  return nullptr;
}

std::array<Eigen::Vector3d, 4> tag_corners(double side) {
  const double h = side / 2.0;
  return {Eigen::Vector3d(-h, h, 0), Eigen::Vector3d(h, h, 0), Eigen::Vector3d(h, -h, 0), Eigen::Vector3d(-h, -h, 0)};
}

std::map<CornerKey, Eigen::Vector3d> world_corners(const Scene& scene) {
  std::map<CornerKey, Eigen::Vector3d> corners;
  for (const Tag& tag : scene.tags) {
    const auto in_tag = tag_corners(tag.side);
    for (int k = 0; k < 4; ++k) corners[{tag.id, k}] = tag.T_world_tag * in_tag[k];
  }
  return corners;
}

SceneFeatures features_seen_from(const Scene& scene, const Eigen::Isometry3d& T_world_camera) {
  const auto corners = world_corners(scene);
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  SceneFeatures out;
  Eigen::Matrix3Xd in_camera(3, static_cast<Eigen::Index>(corners.size()));
  Eigen::Index i = 0;
  for (const auto& [key, p_world] : corners) {
    out.keys.push_back(key);
    in_camera.col(i++) = T_camera_world * p_world;
  }
  project_points(in_camera, out.features);
  return out;
}

std::map<CornerKey, Visibility> corner_visibility(const Scene& scene, const Eigen::Isometry3d& T_world_camera,
                                                  double margin_px) {
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  std::map<CornerKey, Visibility> out;
  for (const auto& [key, p_world] : world_corners(scene)) {
    out[key] = visibility(scene.camera.pinhole, T_camera_world * p_world, margin_px);
  }
  return out;
}

}  // namespace esm
