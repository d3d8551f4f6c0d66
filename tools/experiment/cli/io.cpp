#include "io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "esm/csv_writer.hpp"
#include "esm/text_file.hpp"

namespace esm::cli {

namespace {

// The whole field as a finite or infinite number, or nullopt when it is not a number at all.
std::optional<double> number(const std::string& field) {
  const auto first = field.find_first_not_of(" \t\r");
  if (first == std::string::npos) return std::nullopt;
  const auto last = field.find_last_not_of(" \t\r");
  const std::string text = field.substr(first, last - first + 1);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

Eigen::Matrix3Xd read_points_csv(const std::filesystem::path& path) {
  std::istringstream in;
  try {
    in.str(read_text_file(path));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("points file '" + path.string() + "': " + e.what());
  }
  std::vector<Eigen::Vector3d> points;
  std::string line;
  bool first_row = true;
  for (int number_of_line = 1; std::getline(in, line); ++number_of_line) {
    const std::string where = path.string() + ":" + std::to_string(number_of_line);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::vector<std::optional<double>> values;
    for (std::string field; std::getline(fields, field, ',');) values.push_back(number(field));
    const bool header = first_row && std::none_of(values.begin(), values.end(), [](const auto& v) { return v.has_value(); });
    first_row = false;
    if (header) continue;
    if (values.size() != 3 || !values[0] || !values[1] || !values[2]) {
      throw std::runtime_error(where + ": expected a row X,Y,Z of three numbers, got '" + line + "'");
    }
    const Eigen::Vector3d p(*values[0], *values[1], *values[2]);
    if (!p.allFinite()) throw std::runtime_error(where + ": the coordinates must be finite, got '" + line + "'");
    for (const Eigen::Vector3d& q : points) {
      if (q == p) throw std::runtime_error(where + ": the point " + line + " is listed twice");
    }
    points.push_back(p);
  }
  if (points.empty()) throw std::runtime_error("points file '" + path.string() + "' has no points");
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = points[i];
  return out;
}

void write_trajectory_csv(const std::filesystem::path& path, const std::vector<IbvsSample>& trajectory) {
  CsvWriter out(path, {"iter", "t", "error_norm", "tx", "ty", "tz", "rx", "ry", "rz", "vx", "vy", "vz", "wx", "wy",
                       "wz", "min_depth"});
  for (const IbvsSample& s : trajectory) {
    const Vector6d& p = s.pose;
    const Twist& v = s.twist;
    out.row(s.iteration, s.time, s.error_norm, p(0), p(1), p(2), p(3), p(4), p(5), v(0), v(1), v(2), v(3), v(4), v(5),
            s.min_depth);
  }
}

void write_summary_json(const std::filesystem::path& path, std::string_view law, const IbvsResult& r) {
  const auto finite = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  const nlohmann::json summary = {
      {"law", law},
      {"converged", r.converged},
      {"iterations", r.iterations},
      {"final_error", finite(r.final_error)},
      {"max_abs_tz", finite(r.max_abs_tz)},
      {"path_length", finite(r.path_length)},
      {"rotation_path", finite(r.rotation_path)},
      {"failure", failure_name(r.failure)},
      {"message", r.message},
  };
  std::error_code ignored;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ignored);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  out << summary.dump() << "\n";
}

}  // namespace esm::cli
