#include "esm/desired_features.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <type_traits>
#include <vector>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "esm/text_file.hpp"

namespace esm {

void normalise(DesiredFeatures& desired) {
  std::sort(desired.begin(), desired.end(), [](const FeaturePoint& a, const FeaturePoint& b) { return a.key < b.key; });
  for (std::size_t i = 0; i < desired.size(); ++i) {
    const FeaturePoint& p = desired[i];
    const std::string name = "desired point (tag " + std::to_string(p.key.tag_id) + ", corner " +
                             std::to_string(p.key.corner) + ")";
    if (i > 0 && desired[i - 1].key == p.key) throw std::invalid_argument(name + " is listed twice");
    if (const PointProblem problem = check_point(p); problem != PointProblem::none) {
      throw std::invalid_argument(name + ": " + std::string(describe(problem)));
    }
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

namespace {

// One whitespace-separated field, whole: "1,5" is not the integer 1, and "l" is not 1.
template <typename Number>
Number parse_field(const std::string& field, const char* what, const std::string& where) {
  Number value{};
  if constexpr (std::is_integral_v<Number>) {
    const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (error == std::errc() && end == field.data() + field.size()) return value;
  } else {
    char* end = nullptr;
    value = std::strtod(field.c_str(), &end);
    if (!field.empty() && end == field.c_str() + field.size()) return value;
  }
  throw std::runtime_error(where + ": the " + what + " '" + field + "' is not " +
                           (std::is_integral_v<Number> ? "an integer" : "a number"));
}

}  // namespace

DesiredFeatures load_desired_features(const std::string& path) {
  std::istringstream in;
  try {
    in.str(read_text_file(path));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("desired features '" + path + "': " + e.what());
  }
  DesiredFeatures desired;
  std::string line;
  static constexpr const char* kNames[] = {"tag_id", "corner", "u", "v", "x", "y", "z"};
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream stream(line);
    std::vector<std::string> fields;
    for (std::string field; stream >> field;) fields.push_back(field);
    if (fields.empty()) continue;
    const std::string where = path + ":" + std::to_string(number);
    if (fields.size() != 7) {
      throw std::runtime_error(where + ": expected 'tag_id corner u v x y z', got " + std::to_string(fields.size()) +
                               " fields");
    }
    FeaturePoint p;
    p.key.tag_id = parse_field<int>(fields[0], kNames[0], where);
    p.key.corner = parse_field<int>(fields[1], kNames[1], where);
    double* values[] = {&p.u, &p.v, &p.x, &p.y, &p.z};
    for (std::size_t k = 0; k < 5; ++k) *values[k] = parse_field<double>(fields[2 + k], kNames[2 + k], where);
    if (const PointProblem problem = check_point(p); problem != PointProblem::none) {
      throw std::runtime_error(where + ": " + std::string(describe(problem)));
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
