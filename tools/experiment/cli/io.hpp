#pragma once
// The files of esm-experiment: the points it reads, the CSV and JSON it writes.

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <vector>

#include "esm/ibvs_simulation.hpp"

namespace esm::cli {

// Rows "X,Y,Z" (m, desired camera frame); blank lines, '#' comments and a non-numeric header row
// are skipped. Throws std::runtime_error naming the file and line of any other problem.
Eigen::Matrix3Xd read_points_csv(const std::filesystem::path& path);

// A file for writing, its parent folders made; throws std::runtime_error when that fails.
std::ofstream open_output(const std::filesystem::path& path);

// iter,t,error_norm,tx,ty,tz,rx,ry,rz,vx,vy,vz,wx,wy,wz,min_depth
void write_trajectory_csv(std::ostream& out, const std::vector<IbvsSample>& trajectory);

// {"law", "converged", "iterations", "final_error", "max_abs_tz", "path_length", "failure", ...}
void write_summary_json(std::ostream& out, std::string_view law, const IbvsResult& result);

}  // namespace esm::cli
