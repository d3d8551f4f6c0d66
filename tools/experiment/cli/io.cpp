#include "io.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace esm::cli {
namespace {

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

std::string json_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

Eigen::Matrix3Xd read_points_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open points file '" + path.string() + "'");
  std::vector<Eigen::Vector3d> points;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = path.string() + ":" + std::to_string(number);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    Eigen::Vector3d p;
    std::string field;
    int count = 0;
    bool numeric = true;
    while (std::getline(fields, field, ',')) {
      std::size_t used = 0;
      double value = 0.0;
      try {
        value = std::stod(field, &used);
      } catch (const std::exception&) {
        numeric = false;
      }
      if (numeric && field.find_first_not_of(" \t\r", used) != std::string::npos) numeric = false;
      if (numeric && count < 3) p(count) = value;
      ++count;
    }
    if (!numeric && points.empty() && count == 3) continue;  // a header row
    if (!numeric || count != 3) throw std::runtime_error(where + ": expected a row X,Y,Z of three numbers, got '" + line + "'");
    if (!p.allFinite()) throw std::runtime_error(where + ": the coordinates must be finite");
    points.push_back(p);
  }
  if (points.empty()) throw std::runtime_error("points file '" + path.string() + "' has no points");
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = points[i];
  return out;
}

std::ofstream open_output(const std::filesystem::path& path) {
  std::error_code ignored;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ignored);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  return out;
}

void write_trajectory_csv(std::ostream& out, const std::vector<IbvsSample>& trajectory) {
  out << "iter,t,error_norm,tx,ty,tz,rx,ry,rz,vx,vy,vz,wx,wy,wz,min_depth\n";
  for (const IbvsSample& s : trajectory) {
    out << s.iteration << ',' << s.time << ',' << s.error_norm;
    for (int i = 0; i < 6; ++i) out << ',' << s.pose(i);
    for (int i = 0; i < 6; ++i) out << ',' << s.twist(i);
    out << ',' << s.min_depth << '\n';
  }
}

void write_summary_json(std::ostream& out, std::string_view law, const IbvsResult& r) {
  out << "{\"law\": " << json_string(law) << ", \"converged\": " << (r.converged ? "true" : "false")
      << ", \"iterations\": " << r.iterations << ", \"final_error\": " << json_number(r.final_error)
      << ", \"max_abs_tz\": " << json_number(r.max_abs_tz) << ", \"path_length\": " << json_number(r.path_length)
      << ", \"rotation_path\": " << json_number(r.rotation_path) << ", \"failure\": " << json_string(failure_name(r.failure))
      << ", \"message\": " << json_string(r.message) << "}\n";
}

}  // namespace esm::cli
