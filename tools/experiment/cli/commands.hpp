#pragma once
// The subcommands of esm-experiment. Each parses its flags with esm::FlagParser (0 after --help, 2
// after a bad flag), runs, and returns the exit code; a bad combination of flags throws
// std::invalid_argument (exit 2), an unusable file std::runtime_error (exit 1): process_main.hpp.

#include <stdexcept>
#include <string>

#include "esm/flag_parser.hpp"
#include "esm/ibvs_simulation.hpp"

namespace esm::cli {

// argv[0] is the subcommand's name, as FlagParser::parse expects.
int toy_command(int argc, const char* const* argv);
int ibvs_command(int argc, const char* const* argv);
int sweep_command(int argc, const char* const* argv);
int convergence_command(int argc, const char* const* argv);

// --start tx,ty,tz,rx,ry,rz: a camera pose in the desired camera frame.
void add_start_flag(FlagParser& flags, std::string help, std::string shown_default, Vector6d& start);

// --points FILE, and the target it names: default_target() when none is given, otherwise the file's
// points (std::runtime_error naming the file and line when it is unusable).
void add_points_flag(FlagParser& flags, std::string& path);
Eigen::Matrix3Xd target_from(const std::string& path);

// The flags the ibvs and sweep runs share, as given; the defaults are those of IbvsRunOptions.
struct CameraRunFlags {
  std::string points;
  IbvsRunOptions options;
  bool no_saturation = false;
  bool camera = false;
};

// --points, --gain, --dt, --max-iter, --tol, --no-saturation, --camera.
void add_camera_run_flags(FlagParser& flags, CameraRunFlags& run);
// The options those flags set, validated (std::invalid_argument otherwise).
IbvsRunOptions camera_run_options(const CameraRunFlags& run);
// The target and the image they set; the caller sets the start.
IbvsScenario camera_scenario(const CameraRunFlags& run);

}  // namespace esm::cli
