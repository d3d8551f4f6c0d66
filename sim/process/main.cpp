// esm-sim: a simulated eye-in-hand camera. It integrates T_world_camera <- T * exp(xi dt) at a fixed
// rate from the latest twist on TWIST, publishes the pose on CAMERA_POSE, stops the camera when twists
// stop arriving (watchdog), and reports on stderr when a target corner leaves the view.
#include <stdexcept>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "esm/data_files.hpp"
#include "esm/camera_kinematics.hpp"
#include "esm/camera_pose_message.hpp"
#include "esm/channels.hpp"
#include "esm/flag_parser.hpp"
#include "esm/lcm_url.hpp"
#include "esm/process_clock.hpp"
#include "esm/process_main.hpp"
#include "esm/receiver.hpp"
#include "esm/scene.hpp"
#include "esm/stop_signal.hpp"
#include "esm/twist_t.hpp"
#include "esm/visibility_monitor.hpp"

namespace esm {
namespace {

struct SimConfig {
  std::string lcm_url = default_lcm_url();
  std::string scene = default_scene_path().string();
  Vector6d start = (Vector6d() << 0.0, 0.0, -1.0, 0.0, 0.0, 0.0).finished();
  double rate = 1000.0;          // Hz, integration
  double publish_rate = 200.0;   // Hz, CAMERA_POSE
  double watchdog = 0.1;         // s without a twist before the camera stops
  double margin_px = 0.0;        // corners closer than this to the border count as out of view
  double duration = 0.0;         // s, 0 = until stopped
  std::string twist_channel{channel::kTwist};
  std::string pose_channel{channel::kCameraPose};
};

void validate(const SimConfig& c) {
  if (!(c.rate > 0.0 && c.rate <= 10000.0)) throw std::invalid_argument("--rate must be in (0, 10000] Hz");
  if (!(c.publish_rate > 0.0 && c.publish_rate <= c.rate)) throw std::invalid_argument("--publish-rate must be in (0, --rate]");
  if (!(c.watchdog > 0.0 && c.watchdog <= 1.0)) throw std::invalid_argument("--watchdog must be in (0, 1] s");
  if (!(c.margin_px >= 0.0)) throw std::invalid_argument("--margin-px must be non-negative");
  if (!(c.duration >= 0.0)) throw std::invalid_argument("--duration must be non-negative");
  if (c.twist_channel.empty() || c.pose_channel.empty()) throw std::invalid_argument("channel names must not be empty");
}

std::optional<int> parse(int argc, char** argv, SimConfig& c) {
  FlagParser flags("esm-sim",
                   "Simulated camera: integrates the latest twist (TWIST) at a fixed rate and publishes the\n"
                   "camera pose (CAMERA_POSE). Stops the camera when no twist arrives for --watchdog seconds.");
  flags.add("lcm-url", "LCM URL (else LCM_DEFAULT_URL)", c.lcm_url);
  flags.add("scene", "scene file, for the visibility reports", c.scene);
  flags.add("start", "initial T_world_camera: translation (m), rotation vector (rad)", std::span<double>(c.start.data(), 6),
            "TX,TY,TZ,RX,RY,RZ");
  flags.add("rate", "integration rate, Hz", c.rate);
  flags.add("publish-rate", "CAMERA_POSE rate, Hz", c.publish_rate);
  flags.add("watchdog", "seconds without a twist before the camera stops", c.watchdog);
  flags.add("margin-px", "border width, px, inside which a corner counts as out of view", c.margin_px);
  flags.add("duration", "seconds to run, 0 = until SIGINT/SIGTERM", c.duration);
  flags.add("twist-channel", "channel of the commands", c.twist_channel);
  flags.add("pose-channel", "channel of the pose", c.pose_channel);
  if (auto code = flags.parse(argc, argv)) return code;
  validate(c);
  return std::nullopt;
}

int run(const SimConfig& c) {
  const Scene scene = load_scene(c.scene);
  lcm::LCM lcm(c.lcm_url);
  require_good(lcm, c.lcm_url);
  CameraKinematics kinematics(pose_from_vector(c.start), static_cast<std::int64_t>(std::llround(c.watchdog * 1e6)));
  VisibilityMonitor monitor(scene, c.margin_px);
  Receiver<twist_t> twists(lcm, c.twist_channel, "esm-sim", [&kinematics](const twist_t& m) {
    const Twist xi = (Twist() << m.v[0], m.v[1], m.v[2], m.omega[0], m.omega[1], m.omega[2]).finished();
    kinematics.command(xi, monotonic_ns() / 1000);
  });
  install_stop_handlers();

  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / c.rate));
  const int publish_every = std::max(1, static_cast<int>(std::lround(c.rate / c.publish_rate)));
  const std::int64_t start_ns = monotonic_ns();
  PeriodicSchedule schedule(period_ns, start_ns);
  std::int64_t last_ns = start_ns;
  std::int64_t seq = 0;
  bool was_tripped = false;
  std::cerr << "esm-sim: camera at " << c.start.transpose() << ", " << c.rate << " Hz, pose on " << c.pose_channel
            << " at " << c.rate / publish_every << " Hz, watchdog " << c.watchdog << " s\n";
  for (std::int64_t tick = 0; !stop_requested(); ++tick) {
    schedule.wait();
    while (lcm.handleTimeout(0) > 0) {
    }
    const std::int64_t now_ns = monotonic_ns();
    // The real elapsed time, so that a late tick does not slow the simulated camera down.
    const double dt = std::min(static_cast<double>(now_ns - last_ns) * 1e-9, 10.0 / c.rate);
    last_ns = now_ns;
    kinematics.step(dt, now_ns / 1000);
    if (kinematics.watchdog_tripped() != was_tripped) {
      was_tripped = kinematics.watchdog_tripped();
      std::cerr << "esm-sim: " << (was_tripped ? "watchdog: no twist for " + std::to_string(c.watchdog) + " s, camera stopped"
                                               : std::string("twists again, camera moving"))
                << "\n";
    }
    if (tick % publish_every == 0) {
      const camera_pose_t msg =
          camera_pose_message(kinematics.pose(), kinematics.applied(), kinematics.watchdog_tripped(), realtime_us(), seq++);
      lcm.publish(c.pose_channel, &msg);
      for (const VisibilityChange& change : monitor.update(kinematics.pose())) {
        std::cerr << "esm-sim: " << describe(change) << "\n";
      }
    }
    if (c.duration > 0.0 && static_cast<double>(now_ns - start_ns) * 1e-9 >= c.duration) break;
  }
  std::cerr << "esm-sim: stopped at " << pose_to_vector(kinematics.pose()).transpose() << "; twists received "
            << twists.accepted() << ", undecodable " << twists.refused() << ", refused " << kinematics.refused_twists() << ", watchdog trips "
            << kinematics.watchdog_trips() << ", corners gone behind " << monitor.went_behind() << ", out of view "
            << monitor.went_outside() << ", missed ticks " << schedule.missed() << "\n";
  return 0;
}

}  // namespace
}  // namespace esm

int main(int argc, char** argv) {
  return esm::run_main("esm-sim", [&] {
    esm::SimConfig config;
    if (auto code = esm::parse(argc, argv, config)) return *code;
    return esm::run(config);
  });
}
