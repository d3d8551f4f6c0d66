#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "esm/advance_retreat_study.hpp"
#include "io.hpp"

namespace esm::cli {
namespace {

constexpr FlagSpec kFlags[] = {
    {"out", "DIR", "where to write (required): runs/LAW-rzDEG.csv, summary.csv, cost_grid.csv"},
    {"laws", "A,B,...", "the laws (default jp-desired,jp-current,mjp,pmj)"},
    kPointsFlag, kGainFlag, kDtFlag, kMaxIterFlag, kTolFlag, kNoSaturationFlag, kCameraFlag,
};
constexpr Command kCommand{"sweep",
                           "The advance/retreat study of Sec. VI: starts rotated by rz in {pi/6, pi/3, pi/2, 2pi/3, "
                           "5pi/6, pi} about the optical axis (tz = 0), and rz = pi/4 for the detail plots, for each "
                           "law. Also writes the cost over the (tz, rz) plane for the isolines of Figs. 2-5.",
                           kFlags};

// The (tz, rz) window of the isolines: tz from 1.5 m behind to just before the target plane, and both
// turns, since a run from rz = pi may come back through -pi.
void write_cost_grid(const std::filesystem::path& path, const Eigen::Matrix3Xd& target) {
  const Eigen::VectorXd tz = Eigen::VectorXd::LinSpaced(151, -1.5, 0.9);
  const Eigen::VectorXd rz = Eigen::VectorXd::LinSpaced(181, -std::numbers::pi - 0.3, std::numbers::pi + 0.3);
  const Eigen::MatrixXd cost = cost_over_tz_rz(target, tz, rz);
  std::ofstream out = open_output(path);
  out << "tz,rz,cost\n";
  for (Eigen::Index i = 0; i < tz.size(); ++i) {
    for (Eigen::Index j = 0; j < rz.size(); ++j) out << tz(i) << ',' << rz(j) << ',' << cost(i, j) << '\n';
  }
}

std::string run_name(std::string_view law, double rz) {
  std::ostringstream name;
  name << law << "-rz" << std::setw(3) << std::setfill('0') << std::lround(rz * 180.0 / std::numbers::pi) << ".csv";
  return name.str();
}

}  // namespace

int sweep_command(std::span<const char* const> args) {
  const Flags flags(kCommand, args);
  if (flags.help()) {
    print_help(std::cout, kCommand);
    return 0;
  }
  const auto out_dir = flags.text("out");
  if (!out_dir) throw UsageError("--out DIR is required");
  std::vector<const Law<6>*> chosen;
  for (const std::string& name : flags.list("laws", {kSweepLaws.begin(), kSweepLaws.end()})) {
    chosen.push_back(&camera_law(name));
  }
  IbvsRunOptions options = camera_run_options(flags);
  IbvsScenario scenario;
  scenario.target = target_from(flags);
  if (flags.has("camera")) scenario.camera = PinholeCamera{};
  const std::filesystem::path dir(*out_dir);

  write_cost_grid(dir / "cost_grid.csv", scenario.target);
  std::ofstream summary = open_output(dir / "summary.csv");
  summary << "law,rz,converged,iterations,final_error,max_abs_tz,path_length,rotation_path,failure\n";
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
      if (result.failure == RunFailure::invalid_input) throw UsageError(result.message);
      std::ofstream run = open_output(dir / "runs" / run_name(law->info.name, rz));
      write_trajectory_csv(run, trajectory);
      summary << law->info.name << ',' << rz << ',' << (result.converged ? 1 : 0) << ',' << result.iterations << ','
              << result.final_error << ',' << result.max_abs_tz << ',' << result.path_length << ','
              << result.rotation_path << ',' << failure_name(result.failure) << '\n';
      std::cout << std::setw(12) << law->info.name << std::setw(8) << std::lround(rz * 180.0 / std::numbers::pi)
                << std::setw(11) << (result.converged ? "yes" : "no") << std::setw(7) << result.iterations
                << std::setw(13) << std::setprecision(3) << result.max_abs_tz << std::setw(11) << result.path_length
                << failure_name(result.failure) << '\n';
    }
  }
  return 0;
}

}  // namespace esm::cli
