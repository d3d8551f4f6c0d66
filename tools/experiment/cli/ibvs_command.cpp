#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "io.hpp"

namespace esm::cli {
namespace {

constexpr FlagSpec kFlags[] = {
    {"start", "tx,ty,tz,rx,ry,rz", "the camera in the desired camera frame: m, then a rotation vector in rad "
                                   "(default 0,0,0,0,0,0.785398: rz = pi/4)"},
    {"law", "NAME", "the law (default pmj); see esm-experiment laws"},
    kPointsFlag, kGainFlag, kDtFlag, kMaxIterFlag, kTolFlag, kNoSaturationFlag, kCameraFlag,
    {"csv", "FILE", "one row per iteration: iter,t,error_norm,tx,ty,tz,rx,ry,rz,vx,vy,vz,wx,wy,wz,min_depth"},
    {"json", "FILE", "the summary: law, converged, iterations, final_error, max_abs_tz, path_length, failure"},
};
constexpr Command kCommand{"ibvs",
                           "One image-based visual-servoing run: the camera starts at --start and the law brings it "
                           "back to the desired pose (the identity). Depths are the true ones.",
                           kFlags};

}  // namespace

int ibvs_command(std::span<const char* const> args) {
  const Flags flags(kCommand, args);
  if (flags.help()) {
    print_help(std::cout, kCommand);
    return 0;
  }
  const Law<6>& law = camera_law(flags.text("law", "pmj"));
  IbvsRunOptions options = camera_run_options(flags);
  options.servo.law = &law;
  IbvsScenario scenario;
  scenario.target = target_from(flags);
  const std::vector<double> start = flags.numbers("start", 6, {0, 0, 0, 0, 0, std::numbers::pi / 4});
  scenario.start = Eigen::Map<const Vector6d>(start.data());
  if (flags.has("camera")) scenario.camera = PinholeCamera{};

  std::vector<IbvsSample> trajectory;
  const IbvsResult result = run_ibvs(scenario, options, &trajectory);
  if (result.failure == RunFailure::invalid_input) {
    std::cerr << "esm-experiment ibvs: error: " << result.message << "\n";
    return 2;
  }
  if (const auto path = flags.text("csv")) {
    std::ofstream out = open_output(*path);
    write_trajectory_csv(out, trajectory);
  }
  if (const auto path = flags.text("json")) {
    std::ofstream out = open_output(*path);
    write_summary_json(out, law.info.name, result);
  }
  std::cout << law.info.name << ": " << (result.converged ? "converged" : "did not converge") << " after "
            << result.iterations << " steps (" << result.iterations * options.servo.period << " s), |Delta s| "
            << result.initial_error << " -> " << result.final_error << ", max |tz| " << result.max_abs_tz
            << " m, path " << result.path_length << " m and " << result.rotation_path << " rad"
            << (result.converged ? "" : ", failure: " + std::string(failure_name(result.failure))) << "\n";
  return 0;
}

}  // namespace esm::cli
