// esm-sim: the simulated robot driver. The camera is either free-flying (the default) or on the
// flange of a simulated arm (--robot ur5e). Both run the command gate (driver/command_gate.hpp,
// docs/drivers.md): disarmed at start, one commander, seq order, STOP latch, watchdog, and twists
// followed within speed, acceleration and jerk limits. Subscribes TWIST and DRIVER_COMMAND; publishes
// CAMERA_POSE (and, for the arm, JOINT_STATE) at --publish-rate and DRIVER_STATUS at 10 Hz; reports
// on stderr when the gate's state or the arm's condition changes and when a corner leaves the view.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "esm/arm_motion.hpp"
#include "esm/camera_pose_message.hpp"
#include "esm/channels.hpp"
#include "esm/command_gate.hpp"
#include "esm/data_files.hpp"
#include "esm/driver_messages.hpp"
#include "esm/flag_parser.hpp"
#include "esm/lcm_url.hpp"
#include "esm/process_clock.hpp"
#include "esm/process_main.hpp"
#include "esm/publisher.hpp"
#include "esm/rate_limited_log.hpp"
#include "esm/receiver.hpp"
#include "esm/scene.hpp"
#include "esm/stop_signal.hpp"
#include "esm/visibility_monitor.hpp"

namespace esm {
namespace {

struct SimConfig {
  std::string lcm_url = default_lcm_url();
  std::string scene = default_scene_path().string();
  std::string robot;       // empty: the free camera; else a robot file's name (share/esmservo/robots)
  std::string robot_file;  // a robot file's path (implies the arm)
  Vector6d start = (Vector6d() << 0.0, 0.0, -1.0, 0.0, 0.0, 0.0).finished();
  Vector6d start_joints = Vector6d::Constant(std::nan(""));  // rad; NaN: the arm starts at --start (IK)
  bool arm = false;
  CommandGateConfig gate;
  double rate = 1000.0;          // Hz, integration
  double publish_rate = 200.0;   // Hz, CAMERA_POSE and JOINT_STATE
  double status_rate = 10.0;     // Hz, DRIVER_STATUS
  double margin_px = 0.0;
  double duration = 0.0;
  std::string twist_channel{channel::kTwist}, pose_channel{channel::kCameraPose};
  std::string joint_channel{channel::kJointState}, command_channel{channel::kDriverCommand};
  std::string status_channel{channel::kDriverStatus};
};

void validate(const SimConfig& c) {
  if (!(c.rate > 0.0 && c.rate <= 10000.0)) throw std::invalid_argument("--rate must be in (0, 10000] Hz");
  if (!(c.publish_rate > 0.0 && c.publish_rate <= c.rate)) throw std::invalid_argument("--publish-rate must be in (0, --rate]");
  if (!(c.status_rate > 0.0 && c.status_rate <= c.rate)) throw std::invalid_argument("--status-rate must be in (0, --rate]");
  if (!(c.margin_px >= 0.0)) throw std::invalid_argument("--margin-px must be non-negative");
  if (!(c.duration >= 0.0)) throw std::invalid_argument("--duration must be non-negative");
  if (!c.robot.empty() && !c.robot_file.empty()) throw std::invalid_argument("give --robot or --robot-file, not both");
  validate(c.gate);
}

std::optional<int> parse(int argc, char** argv, SimConfig& c) {
  FlagParser flags("esm-sim",
                   "Simulated robot driver: a free camera (default) or a UR5e with the camera on its flange\n"
                   "(--robot ur5e). Starts disarmed: arm it with --arm, 'tools/esm arm' or DRIVER_COMMAND. Follows\n"
                   "one controller's TWIST within the limits of docs/drivers.md; publishes CAMERA_POSE,\n"
                   "JOINT_STATE (arm) and DRIVER_STATUS.");
  flags.add("lcm-url", "LCM URL (else LCM_DEFAULT_URL)", c.lcm_url);
  flags.add("scene", "scene file, for the visibility reports", c.scene);
  flags.add("robot", "robot file by name in share/esmservo/robots (e.g. ur5e); empty = free camera", c.robot);
  flags.add("robot-file", "robot file by path (implies the arm)", c.robot_file);
  flags.add("start", "initial T_world_camera: translation (m), rotation vector (rad); the arm solves it by IK",
            std::span<double>(c.start.data(), 6), "TX,TY,TZ,RX,RY,RZ");
  flags.add("start-joints", "arm only: initial joint angles, rad (instead of --start)",
            std::span<double>(c.start_joints.data(), 6), "Q1,...,Q6");
  flags.add_switch("arm", "arm at start, for the first controller heard (tests, hand use)", c.arm);
  flags.add("watchdog", "s without an accepted twist before decelerating to rest (at most 1)", c.gate.watchdog);
  flags.add("max-linear", "linear speed limit, m/s", c.gate.linear.speed);
  flags.add("max-angular", "angular speed limit, rad/s", c.gate.angular.speed);
  flags.add("linear-acceleration", "linear acceleration limit, m/s^2", c.gate.linear.acceleration);
  flags.add("angular-acceleration", "angular acceleration limit, rad/s^2", c.gate.angular.acceleration);
  flags.add("linear-jerk", "linear jerk limit, m/s^3", c.gate.linear.jerk);
  flags.add("angular-jerk", "angular jerk limit, rad/s^3", c.gate.angular.jerk);
  flags.add("rate", "integration rate, Hz", c.rate);
  flags.add("publish-rate", "CAMERA_POSE and JOINT_STATE rate, Hz", c.publish_rate);
  flags.add("status-rate", "DRIVER_STATUS rate, Hz", c.status_rate);
  flags.add("margin-px", "border width, px, inside which a corner counts as out of view", c.margin_px);
  flags.add("duration", "seconds to run, 0 = until SIGINT/SIGTERM", c.duration);
  flags.add("twist-channel", "channel of the commands", c.twist_channel);
  flags.add("pose-channel", "channel of the camera pose", c.pose_channel);
  flags.add("joint-channel", "channel of the joint state", c.joint_channel);
  flags.add("command-channel", "channel of ARM / DISARM / STOP", c.command_channel);
  flags.add("status-channel", "channel of the driver status", c.status_channel);
  if (auto code = flags.parse(argc, argv)) return code;
  validate(c);
  return std::nullopt;
}

// The body the gate moves: the free camera, or the arm through its joints.
struct Body {
  std::optional<ArmMotion> arm;
  Eigen::Isometry3d free_camera = Eigen::Isometry3d::Identity();
  Twist free_twist = Twist::Zero();

  void step(const Twist& applied, double dt) {
    if (arm) {
      arm->step(applied, dt);
    } else {
      free_twist = applied;
      if (!applied.isZero(0.0)) free_camera = integrate_twist(free_camera, applied, dt);
    }
  }
  Eigen::Isometry3d T_world_camera() const { return arm ? arm->T_world_camera() : free_camera; }
  const Twist& camera_twist() const { return arm ? arm->camera_twist() : free_twist; }
  MotionCondition condition() const { return arm ? arm->last_tick().condition : MotionCondition::none; }
  int limiting_joint() const { return arm ? arm->last_tick().limiting_joint : -1; }
};

// The wall-clock utime of the monotonic instant at_ns. The wall clock is read between two monotonic
// reads, again while they are far apart: a preemption between the reads would shift the stamp by its
// length, and consecutive poses are only a millisecond apart at 1 kHz (--publish-rate 1000).
std::int64_t realtime_us_at(std::int64_t at_ns) {
  for (int attempt = 0;; ++attempt) {
    const std::int64_t before_ns = monotonic_ns();
    const std::int64_t utime = realtime_us();
    const std::int64_t after_ns = monotonic_ns();
    if (after_ns - before_ns <= 20'000 || attempt == 4) return utime - ((before_ns + after_ns) / 2 - at_ns) / 1000;
  }
}

Body make_body(const SimConfig& c) {
  Body body;
  if (c.robot.empty() && c.robot_file.empty()) {
    body.free_camera = pose_from_vector(c.start);
    return body;
  }
  const RobotModel robot = load_robot(c.robot_file.empty() ? default_robot_path(c.robot) : c.robot_file);
  const JointVector start = c.start_joints.allFinite() ? JointVector(c.start_joints)
                                                       : joints_for_camera_pose(robot, pose_from_vector(c.start));
  body.arm.emplace(robot, start);
  return body;
}

int run(const SimConfig& c) {
  const Scene scene = load_scene(c.scene);
  Body body = make_body(c);
  lcm::LCM lcm(c.lcm_url);
  require_good(lcm, c.lcm_url);
  CommandGate gate(c.gate);
  if (c.arm) gate.on_command(DriverCommand::arm, kAnyController, monotonic_ns());
  // Twists and commands reach the gate at the receiver's monotonic time; packets that do not decode
  // are refused by Receiver and counted in DRIVER_STATUS.
  // A second controller on the bus (two systems on one URL, a replayed log) is refused by the gate and
  // counted in DRIVER_STATUS; it is also said on stderr, once a second, without allocating.
  RateLimitedLog other_controllers("esm-sim");
  Receiver<twist_t> twists(lcm, c.twist_channel, "esm-sim", [&](const twist_t& m) {
    const std::int64_t now_ns = monotonic_ns();
    if (gate.on_twist(twist_command(m), now_ns) == TwistVerdict::other_controller) {
      char line[160];
      std::snprintf(line, sizeof line, "refusing twists of controller %lld: following %lld (another controller on this URL?)",
                    static_cast<long long>(m.controller_id), static_cast<long long>(gate.commander()));
      other_controllers.report(line, now_ns);
    }
  });
  std::int64_t unknown_commands = 0;  // decoded, but with a command code no driver knows
  Receiver<driver_command_t> commands(lcm, c.command_channel, "esm-sim", [&](const driver_command_t& m) {
    const std::optional<DriverCommand> command = driver_command(m);
    if (!command) {
      ++unknown_commands;
      std::cerr << "esm-sim: refused DRIVER_COMMAND with the unknown command " << int(m.command) << " from '" << m.sender
                << "'\n";
      return;
    }
    gate.on_command(*command, m.controller_id, monotonic_ns());
    std::cerr << "esm-sim: " << describe(*command) << " from '" << m.sender << "'";
    if (*command == DriverCommand::arm) {
      std::cerr << " for " << (m.controller_id == kAnyController ? std::string("the first controller heard")
                                                                  : "controller " + std::to_string(m.controller_id));
    }
    std::cerr << "\n";
  });
  const auto malformed = [&] { return twists.refused() + commands.refused() + unknown_commands; };
  VisibilityMonitor monitor(scene, c.margin_px);
  install_stop_handlers();

  joint_state_t joints{};
  driver_status_t status{};
  status.driver = body.arm ? body.arm->robot().name + "-sim" : "free-camera";
  status.message.reserve(192);
  // Buffers made once, so that publishing allocates nothing: a pose, six joints, the longest status.
  Publisher<camera_pose_t> pose_out(lcm, c.pose_channel, camera_pose_t{}.getEncodedSize());
  joints.n = kArmJoints;
  joints.position.resize(kArmJoints);
  joints.velocity.resize(kArmJoints);
  Publisher<joint_state_t> joints_out(lcm, c.joint_channel, joints.getEncodedSize());
  Publisher<driver_status_t> status_out(lcm, c.status_channel, status.getEncodedSize() + 256);
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / c.rate));
  const int publish_every = std::max(1, static_cast<int>(std::lround(c.rate / c.publish_rate)));
  const int status_every = std::max(1, static_cast<int>(std::lround(c.rate / c.status_rate)));
  const std::int64_t start_ns = monotonic_ns();
  PeriodicSchedule schedule(period_ns, start_ns);
  std::int64_t last_ns = start_ns, pose_seq = 0, status_seq = 0;
  GateState last_state = gate.state();
  MotionCondition last_condition = MotionCondition::none;
  std::cerr << "esm-sim: " << status.driver << ", camera at " << pose_to_vector(body.T_world_camera()).transpose();
  if (body.arm) std::cerr << ", joints " << body.arm->position().transpose();
  std::cerr << ", " << c.rate << " Hz, " << describe(gate.state()) << ", watchdog " << c.gate.watchdog << " s\n";
  for (std::int64_t tick = 0; !stop_requested(); ++tick) {
    schedule.wait();
    while (lcm.handleTimeout(0) > 0) {
    }
    const std::int64_t now_ns = monotonic_ns();
    // The real elapsed time, so that a late tick does not slow the simulated robot down.
    const double dt = std::min(static_cast<double>(now_ns - last_ns) * 1e-9, 10.0 / c.rate);
    last_ns = now_ns;
    body.step(gate.step(dt, now_ns), dt);
    if (gate.state() != last_state) {
      last_state = gate.state();
      std::cerr << "esm-sim: " << describe(last_state) << "\n";
    }
    if (body.condition() != last_condition) {
      last_condition = body.condition();
      std::cerr << "esm-sim: " << describe(last_condition);
      if (names_joint(last_condition)) std::cerr << " (joint " << body.limiting_joint() << ")";
      if (body.arm) std::cerr << ", condition number " << body.arm->last_tick().condition_number;
      std::cerr << "\n";
    }
    if (tick % publish_every == 0) {
      // The instant the pose holds at is this tick's wake-up, not the publication: stamped at the
      // publication, a tick preempted after its step would squeeze two stamps closer than the
      // simulated time between them.
      const std::int64_t utime = realtime_us_at(now_ns);
      const camera_pose_t pose =
          camera_pose_message(body.T_world_camera(), body.camera_twist(), gate.state() == GateState::watchdog, utime, pose_seq);
      pose_out.publish(pose);
      if (body.arm) {
        const ArmMotion& arm = *body.arm;
        const ArmTick& t = arm.last_tick();
        fill_joint_state({std::span<const double>(arm.position().data(), kArmJoints),
                          std::span<const double>(arm.velocity().data(), kArmJoints), arm.T_base_flange(), t.condition,
                          t.limiting_joint, t.condition_number, t.speed_scale},
                         utime, pose_seq, joints);
        joints_out.publish(joints);
      }
      ++pose_seq;
      for (const VisibilityChange& change : monitor.update(body.T_world_camera())) {
        std::cerr << "esm-sim: " << describe(change) << "\n";
      }
    }
    if (tick % status_every == 0) {
      fill_driver_status(gate, body.condition(), body.limiting_joint(), malformed(), realtime_us(), status_seq++,
                         status);
      status_out.publish(status);
    }
    if (c.duration > 0.0 && static_cast<double>(now_ns - start_ns) * 1e-9 >= c.duration) break;
  }
  const GateCounters& n = gate.counters();
  std::cerr << "esm-sim: stopped at " << pose_to_vector(body.T_world_camera()).transpose() << "; twists accepted "
            << n.count(TwistVerdict::accepted) << ", refused " << n.refused() << " (not armed "
            << n.count(TwistVerdict::not_armed) << ", stopped " << n.count(TwistVerdict::stopped) << ", other controller "
            << n.count(TwistVerdict::other_controller) << ", stale seq " << n.count(TwistVerdict::stale_seq)
            << ", non-finite " << n.count(TwistVerdict::non_finite) << ", absurd " << n.count(TwistVerdict::absurd)
            << "), malformed packets " << malformed() << ", watchdog trips " << n.watchdog_trips
            << ", corners gone behind " << monitor.went_behind() << ", out of view " << monitor.went_outside()
            << ", missed ticks " << schedule.missed() << "\n";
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
