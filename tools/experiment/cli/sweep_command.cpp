#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "esm/least_squares_laws.hpp"
#include "esm/advance_retreat_study.hpp"
#include "esm/csv_writer.hpp"
#include "io.hpp"

namespace esm::cli {
namespace {

// The (tz, rz) window of the isolines: tz from 1.5 m behind to just before the target plane, and both
// turns, since a run from rz = pi may come back through -pi.
void write_cost_grid(const std::filesystem::path& path, const Eigen::Matrix3Xd& target) {
  const Eigen::VectorXd tz = Eigen::VectorXd::LinSpaced(151, -1.5, 0.9);
  const Eigen::VectorXd rz = Eigen::VectorXd::LinSpaced(181, -std::numbers::pi - 0.3, std::numbers::pi + 0.3);
  const Eigen::MatrixXd cost = cost_over_tz_rz(target, tz, rz);
  CsvWriter out(path, {"tz", "rz", "cost"});
  for (Eigen::Index i = 0; i < tz.size(); ++i) {
    for (Eigen::Index j = 0; j < rz.size(); ++j) out.row(tz(i), rz(j), cost(i, j));
  }
}

std::string run_name(std::string_view law, double rz) {
  std::ostringstream name;
  name << law << "-rz" << std::setw(3) << std::setfill('0') << std::lround(rz * 180.0 / std::numbers::pi) << ".csv";
  return name.str();
}

}  // namespace

int sweep_command(int argc, const char* const* argv) {
  std::string out_dir;
  std::string sweep_laws;  // kSweepLaws as --laws takes them
  for (const std::string_view name : kSweepLaws) sweep_laws.append(sweep_laws.empty() ? "" : ",").append(name);
  std::vector<const Law<6>*> chosen = laws_named(sweep_laws);
  CameraRunFlags run;
  FlagParser flags("esm-experiment sweep",
                   "The advance/retreat study of Sec. VI: starts rotated by rz in {pi/6, pi/3, pi/2, 2pi/3, 5pi/6, "
                   "pi} about the optical axis (tz = 0), and rz = pi/4 for the detail plots, for each law. Also "
                   "writes the cost over the (tz, rz) plane for the isolines of Figs. 2-5.");
  flags.add("out", "where to write (required): runs/LAW-rzDEG.csv, summary.csv, cost_grid.csv", out_dir, "DIR");
  flags.add_custom("laws", "A,B,...", "the laws", sweep_laws,
                   [&chosen](std::string_view list) { chosen = laws_named(list); });
  add_camera_run_flags(flags, run);
  if (const auto exit = flags.parse(argc, argv)) return *exit;
  if (out_dir.empty()) throw std::invalid_argument("--out DIR is required");
  IbvsRunOptions options = camera_run_options(run);
  IbvsScenario scenario = camera_scenario(run);
  const std::filesystem::path dir(out_dir);

  write_cost_grid(dir / "cost_grid.csv", scenario.target);
  CsvWriter summary(dir / "summary.csv",
                    {"law", "rz", "converged", "iterations", "final_error", "max_abs_tz", "path_length", "rotation_path",
                     "failure"});
  std::cout << std::left << std::setw(12) << "law" << std::setw(8) << "rz/deg" << std::setw(11) << "converged"
            << std::setw(7) << "steps" << std::setw(13) << "max|tz|/m" << std::setw(11) << "path/m" << "failure\n";

  std::vector<double> rotations(kSweepRotations.begin(), kSweepRotations.end());
  rotations.push_back(kDetailRotation);
  std::vector<IbvsSample> trajectory;
  for (const Law<6>* law : chosen) {
    options.servo.law = law;
    for (const double rz : rotations) {
      scenario.start = tz_rz_pose(0.0, rz);
      const IbvsResult result = run_ibvs(scenario, options, &trajectory);
      if (result.failure == RunFailure::invalid_input) throw std::invalid_argument(result.message);
      write_trajectory_csv(dir / "runs" / run_name(law->info.name, rz), trajectory);
      summary.row(law->info.name, rz, result.converged, result.iterations, result.final_error, result.max_abs_tz,
                  result.path_length, result.rotation_path, failure_name(result.failure));
      std::cout << std::setw(12) << law->info.name << std::setw(8) << std::lround(rz * 180.0 / std::numbers::pi)
                << std::setw(11) << (result.converged ? "yes" : "no") << std::setw(7) << result.iterations
                << std::setw(13) << std::setprecision(3) << result.max_abs_tz << std::setw(11) << result.path_length
                << failure_name(result.failure) << '\n';
    }
  }
  return 0;
}

}  // namespace esm::cli
