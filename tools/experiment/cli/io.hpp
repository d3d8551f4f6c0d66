#pragma once
// The files of esm-experiment: the points it reads, the CSV and JSON it writes.

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <vector>

#include "esm/ibvs_simulation.hpp"

namespace esm::cli {

// Rows "X,Y,Z" (m, desired camera frame); blank lines and '#' comments are skipped, and the first
// row may be a header if none of its fields is a number. Every other row must be three finite
// numbers, and the points must be distinct. Throws std::runtime_error naming the file and line.
Eigen::Matrix3Xd read_points_csv(const std::filesystem::path& path);

// iter,t,error_norm,tx,ty,tz,rx,ry,rz,vx,vy,vz,wx,wy,wz,min_depth (csv_writer.hpp)
void write_trajectory_csv(const std::filesystem::path& path, const std::vector<IbvsSample>& trajectory);

// {"law", "converged", "iterations", "final_error", "max_abs_tz", "path_length", "failure", ...}, with
// null for a non-finite number. Parent folders are made; throws std::runtime_error when it cannot write.
void write_summary_json(const std::filesystem::path& path, std::string_view law, const IbvsResult& result);

}  // namespace esm::cli
