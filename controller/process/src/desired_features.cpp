#include "esm/desired_features.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace esm {

void normalise(DesiredFeatures& desired) {
  std::sort(desired.begin(), desired.end(), [](const FeaturePoint& a, const FeaturePoint& b) { return a.key < b.key; });
  for (std::size_t i = 0; i < desired.size(); ++i) {
    const FeaturePoint& p = desired[i];
    const std::string name = "desired point (tag " + std::to_string(p.key.tag_id) + ", corner " +
                             std::to_string(p.key.corner) + ")";
    if (i > 0 && desired[i - 1].key == p.key) throw std::invalid_argument(name + " is listed twice");
    if (p.key.corner < 0 || p.key.corner > 3) throw std::invalid_argument(name + ": the corner must be 0..3");
    if (!(std::isfinite(p.u) && std::isfinite(p.v) && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
      throw std::invalid_argument(name + " has a non-finite value");
    }
    if (!(p.z > 0.0)) throw std::invalid_argument(name + " has a depth <= 0");
  }
}

DesiredFeatures desired_from_scene(const Scene& scene, const Eigen::Isometry3d& T_world_camera, int min_points) {
  const SceneFeatures seen = features_seen_from(scene, T_world_camera);
  const std::map<CornerKey, Visibility> visible = corner_visibility(scene, T_world_camera);
  DesiredFeatures desired;
  for (std::size_t i = 0; i < seen.keys.size(); ++i) {
    if (visible.at(seen.keys[i]) != Visibility::visible) continue;
    const auto col = static_cast<Eigen::Index>(i);
    const Eigen::Vector2d xy = seen.features.xy.col(col);
    const Eigen::Vector2d uv = normalised_to_pixel(scene.camera.pinhole, xy);
    desired.push_back({seen.keys[i], uv.x(), uv.y(), xy.x(), xy.y(), seen.features.depth(col)});
  }
  if (static_cast<int>(desired.size()) < min_points) {
    throw std::invalid_argument("the camera sees only " + std::to_string(desired.size()) +
                                " scene corners from the desired pose; at least " + std::to_string(min_points) +
                                " are needed");
  }
  normalise(desired);
  return desired;
}

DesiredFeatures load_desired_features(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read desired features from '" + path + "'");
  DesiredFeatures desired;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream fields(line);
    FeaturePoint p;
    if (!(fields >> p.key.tag_id)) continue;
    if (!(fields >> p.key.corner >> p.u >> p.v >> p.x >> p.y >> p.z)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 'tag_id corner u v x y z'");
    }
    desired.push_back(p);
  }
  try {
    normalise(desired);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  if (desired.empty()) throw std::runtime_error(path + ": no desired features");
  return desired;
}

void save_desired_features(const std::string& path, const DesiredFeatures& desired) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write desired features to '" + path + "'");
  out << "# esmservo desired features (teach-by-showing): one point per line\n"
         "# tag_id corner u_px v_px x y z_m\n";
  char buf[256];
  for (const FeaturePoint& p : desired) {
    std::snprintf(buf, sizeof buf, "%d %d %.17g %.17g %.17g %.17g %.17g\n", p.key.tag_id, p.key.corner, p.u, p.v, p.x,
                  p.y, p.z);
    out << buf;
  }
  if (!out) throw std::runtime_error("failed writing '" + path + "'");
}

}  // namespace esm
