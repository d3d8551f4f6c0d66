// esm-controller: the visual servo. LCM runs on its own thread and hands the latest FEATURES to a
// fixed-rate loop (absolute CLOCK_MONOTONIC deadlines) through a triple buffer; the loop publishes
// TWIST on every tick, CONTROLLER_STATUS at 10 Hz and CONTROLLER_CONFIG once a second.
#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "esm/data_files.hpp"
#include "esm/channels.hpp"
#include "esm/controller_core.hpp"
#include "esm/controller_messages.hpp"
#include "esm/driver_status_t.hpp"
#include "esm/features_message.hpp"
#include "esm/flag_parser.hpp"
#include "esm/latest_value.hpp"
#include "esm/lcm_url.hpp"
#include "esm/log_reader.hpp"
#include "esm/loop_statistics.hpp"
#include "esm/process_clock.hpp"
#include "esm/process_main.hpp"
#include "esm/publisher.hpp"
#include "esm/rate_limited_log.hpp"
#include "esm/receiver.hpp"
#include "esm/stop_signal.hpp"

namespace esm {
namespace {

struct ProcessConfig {
  std::string lcm_url = default_lcm_url();
  double rate = 100.0;         // Hz, control loop
  double camera_rate = 30.0;   // Hz, the features' nominal rate: the step period, the stale threshold's start and ceiling
  double stale_after = 0.0;    // s, the stale threshold's ceiling; 0 = 3 camera periods (at least kMinStaleAfter)
  double status_rate = 10.0;   // Hz
  std::string law = "pmj";
  double gain = 0.5;
  bool adaptive_gain = false;
  double max_linear = 0.5, max_angular = 1.0;
  bool no_saturation = false;
  std::string desired_file;    // teach file; empty = from the scene and desired pose
  std::string config_from_log; // an LCM log: run with its first CONTROLLER_CONFIG instead of the flags
  std::string scene = default_scene_path().string();
  Vector6d desired_pose = (Vector6d() << 0.0, 0.0, -1.0, 0.0, 0.0, 0.0).finished();
  int min_points = 4, max_points = 64;
  int camera_id = 0;
  std::int64_t controller_id = 0;  // 0: the start time in us
  double converged_px = 0.5;
  int converged_frames = 10;
  std::string features_channel{channel::kFeatures}, twist_channel{channel::kTwist};
  std::string status_channel{channel::kControllerStatus}, config_channel{channel::kControllerConfig};
  std::string driver_status_channel{channel::kDriverStatus};
  bool realtime = false;
  int priority = 80;
  double duration = 0.0;
};

std::optional<int> parse(int argc, char** argv, ProcessConfig& c) {
  FlagParser flags("esm-controller",
                   "Visual servo: matches FEATURES to the desired features by (tag id, corner), runs the control\n"
                   "law at a fixed rate and publishes TWIST (every tick), CONTROLLER_STATUS and CONTROLLER_CONFIG.\n"
                   "Laws: " + law_names() + ".");
  flags.add("lcm-url", "LCM URL (else LCM_DEFAULT_URL)", c.lcm_url);
  flags.add("rate", "control loop rate, Hz (up to 1000)", c.rate);
  flags.add("camera-rate", "nominal rate of the features, Hz: the step period, and the stale threshold until the real "
            "frame interval is measured", c.camera_rate);
  flags.add("stale-after", "s: the ceiling of the stale threshold, which follows 3 real frame intervals (0 = 3 camera "
            "periods, at least " + std::to_string(kMinStaleAfter) + " s)", c.stale_after);
  flags.add("status-rate", "CONTROLLER_STATUS rate, Hz", c.status_rate);
  flags.add("law", "control law", c.law);
  flags.add("gain", "constant gain lambda, 1/s", c.gain);
  flags.add_switch("adaptive-gain", "ViSP's adaptive gain instead of a constant one", c.adaptive_gain);
  flags.add("max-linear", "velocity limit |v|, m/s", c.max_linear);
  flags.add("max-angular", "velocity limit |omega|, rad/s", c.max_angular);
  flags.add_switch("no-saturation", "do not limit the twist", c.no_saturation);
  flags.add("desired-file", "desired features saved by 'tools/esm teach' (else from --scene and --desired-pose)",
            c.desired_file);
  flags.add("config-from-log", "LCM log: use its first CONTROLLER_CONFIG (law, gains, desired features, ...)",
            c.config_from_log);
  flags.add("scene", "scene file, for desired features from a pose", c.scene);
  flags.add("desired-pose", "desired T_world_camera: translation (m), rotation vector (rad)",
            std::span<double>(c.desired_pose.data(), 6), "TX,TY,TZ,RX,RY,RZ");
  flags.add("camera-id", "the camera followed: features of any other camera_id are refused", c.camera_id);
  flags.add("controller-id", "the id stamped on every message, for drivers and monitors (0: the start time, us)",
            c.controller_id);
  flags.add("min-points", "fewer matched points command zero", c.min_points);
  flags.add("max-points", "largest features message accepted", c.max_points);
  flags.add("converged-px", "px: the state is converged when every point is closer than this", c.converged_px);
  flags.add("converged-frames", "consecutive frames below --converged-px before 'converged'", c.converged_frames);
  flags.add("features-channel", "input channel", c.features_channel);
  flags.add("twist-channel", "output channel of the twist", c.twist_channel);
  flags.add("status-channel", "output channel of the status", c.status_channel);
  flags.add("config-channel", "output channel of the configuration", c.config_channel);
  flags.add("driver-status-channel", "the robot driver's status: while it reports STOP, command zero",
            c.driver_status_channel);
  flags.add_switch("realtime", "SCHED_FIFO for the loop, mlockall, no deep CPU idle states (warns when not allowed)",
                   c.realtime);
  flags.add("priority", "SCHED_FIFO priority with --realtime", c.priority);
  flags.add("duration", "seconds to run, 0 = until SIGINT/SIGTERM", c.duration);
  if (auto code = flags.parse(argc, argv)) return code;
  if (!(c.rate > 0.0 && c.rate <= 1000.0)) throw std::invalid_argument("--rate must be in (0, 1000] Hz");
  if (!(c.camera_rate > 0.0)) throw std::invalid_argument("--camera-rate must be positive");
  if (!(c.stale_after == 0.0 || (c.stale_after >= kMinStaleAfter && c.stale_after <= kMaxStaleAfter))) {
    throw std::invalid_argument("--stale-after must be 0 or in [" + std::to_string(kMinStaleAfter) + ", " +
                                std::to_string(kMaxStaleAfter) + "] s");
  }
  if (!(c.status_rate > 0.0 && c.status_rate <= c.rate)) throw std::invalid_argument("--status-rate must be in (0, --rate]");
  if (find_law<6>(c.law) == nullptr) throw std::invalid_argument("unknown --law '" + c.law + "'; one of: " + law_names());
  if (c.realtime && !(c.priority >= 1 && c.priority <= 99)) throw std::invalid_argument("--priority must be in 1..99");
  if (!(c.duration >= 0.0)) throw std::invalid_argument("--duration must be non-negative");
  if (c.controller_id < 0) throw std::invalid_argument("--controller-id must be positive (or 0 for the start time)");
  return std::nullopt;
}

ControllerConfig logged_config(const std::string& path) {
  std::optional<controller_config_t> found;
  for_each_event(path, [&found](const LogEvent& event) {
    controller_config_t msg;
    if (!found && decode_as(event, msg)) found = std::move(msg);
  });
  if (!found) throw std::runtime_error("no CONTROLLER_CONFIG message in '" + path + "'");
  return config_from_message(*found);
}

// The one place where flags become the controller's configuration.
ControllerConfig controller_config(const ProcessConfig& c) {
  if (!c.config_from_log.empty()) return logged_config(c.config_from_log);
  ControllerConfig config;
  config.servo.law = find_law<6>(c.law);
  config.servo.gain.constant = c.gain;
  config.servo.gain.adaptive = c.adaptive_gain;
  config.servo.saturation =
      c.no_saturation ? std::nullopt : std::optional<Saturation>(Saturation{c.max_linear, c.max_angular});
  config.servo.period = 1.0 / c.camera_rate;
  config.min_points = c.min_points;
  config.max_points = c.max_points;
  config.stale_after = c.stale_after > 0.0 ? c.stale_after
                                           : std::clamp(StaleThreshold::kStalePeriods / c.camera_rate, kMinStaleAfter, kMaxStaleAfter);
  config.converged_px = c.converged_px;
  config.converged_frames = c.converged_frames;
  const Scene scene = load_scene(c.scene);
  config.fx = scene.camera.pinhole.fx;
  config.fy = scene.camera.pinhole.fy;
  config.desired = c.desired_file.empty() ? desired_from_scene(scene, pose_from_vector(c.desired_pose), c.min_points)
                                          : load_desired_features(c.desired_file);
  return config;
}

void go_realtime(int priority) {
  const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!locked) {
    std::cerr << "esm-controller: warning: mlockall failed (" << std::strerror(errno)
              << "); pages may be swapped out under memory pressure\n";
  }
  sched_param param{};
  param.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err != 0) {
    std::cerr << "esm-controller: warning: SCHED_FIFO refused (" << std::strerror(err)
              << "); the loop runs at normal priority (needs CAP_SYS_NICE or an rtprio limit)\n";
  }
  // PM QoS (the kernel's Documentation/power/pm_qos_interface.rst): while this file is open with 0
  // written to it, no CPU enters an idle state slower than 0 us to leave. Without it, waking a CPU
  // from its idle state (haltpoll, on this VM) put the 1 kHz loop's jitter p99 at 204-248 us; with
  // it, 24-40 us (tools/launch/realtime_floor.py, docs/benchmarks.md). Kept open until the process
  // exits.
  static const int cpu_latency = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  const std::int32_t no_idle_latency_us = 0;
  const bool low_latency = cpu_latency >= 0 && write(cpu_latency, &no_idle_latency_us, sizeof no_idle_latency_us) ==
                                                   static_cast<ssize_t>(sizeof no_idle_latency_us);
  if (!low_latency) {
    std::cerr << "esm-controller: warning: /dev/cpu_dma_latency refused (" << std::strerror(errno)
              << "); CPUs may sleep in idle states that wake the loop late\n";
  }
  if (locked && err == 0 && low_latency) {
    std::cerr << "esm-controller: loop at SCHED_FIFO priority " << priority << ", memory locked, CPU idle latency 0\n";
  }
}

int run(const ProcessConfig& pc) {
  const ControllerConfig config = controller_config(pc);
  validate(config);
  lcm::LCM lcm(pc.lcm_url);
  require_good(lcm, pc.lcm_url);
  const std::int64_t controller_id = pc.controller_id != 0 ? pc.controller_id : realtime_us();
  const controller_config_t config_msg = config_message(config, controller_id, controller_id);
  ControllerCore core(config);

  auto latest = std::make_unique<LatestValue<FeatureFrame>>();
  const int max_points = config.max_points;
  NewFrameFilter new_frames(pc.camera_id);
  std::atomic<std::int64_t> frames_refused{0};
  // Until when the loop commands zero: two senders publish frames for the camera followed
  // (NewFrameFilter). Neither is followed, since the frames mix two views; set by the LCM thread.
  std::atomic<std::int64_t> second_sender_until_ns{0};
  RateLimitedLog refusals("esm-controller");
  Receiver<features_t> features(lcm, pc.features_channel, "esm-controller", [&](const features_t& msg) {
    if (const auto verdict = new_frames.check(msg.camera_id, msg.seq, msg.utime, monotonic_ns()); verdict != NewFrameFilter::Verdict::accepted) {
      frames_refused.store(new_frames.refused(), std::memory_order_relaxed);
      second_sender_until_ns.store(new_frames.second_sender_until_ns(), std::memory_order_relaxed);
      refusals.report("features seq " + std::to_string(msg.seq) + " not stepped: " + std::string(describe(verdict)),
                      monotonic_ns());
      return;
    }
    frame_from_message(msg, monotonic_ns(), max_points, latest->write_slot());
    latest->publish();
  });
  // While the robot driver reports a latched STOP, the loop commands zero.
  std::atomic<bool> driver_stopped_flag{false};
  Receiver<driver_status_t> driver_status(lcm, pc.driver_status_channel, "esm-controller",
                                          [&](const driver_status_t& m) { driver_stopped_flag.store(m.stopped != 0); });
  install_stop_handlers();
  std::atomic<bool> running{true};
  std::thread lcm_thread([&lcm, &running] {
    while (running.load() && !stop_requested()) lcm.handleTimeout(50);
  });
  if (pc.realtime) go_realtime(pc.priority);

  twist_t twist{};
  twist.controller_id = controller_id;
  twist.law = config.servo.law->info.name;
  Publisher<twist_t> twist_out(lcm, pc.twist_channel, twist.getEncodedSize());
  controller_status_t status{};
  status.controller_id = controller_id;
  status.law = twist.law;
  status.message.reserve(128);
  status.period_nominal = 1.0 / pc.rate;
  Publisher<controller_status_t> status_out(lcm, pc.status_channel, status.getEncodedSize() + 128);
  Publisher<controller_config_t> config_out(lcm, pc.config_channel, config_msg.getEncodedSize());

  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / pc.rate));
  const int status_every = std::max(1, static_cast<int>(std::lround(pc.rate / pc.status_rate)));
  const int config_every = std::max(1, static_cast<int>(std::lround(pc.rate)));
  LoopStatistics stats(1.0 / pc.rate, 2 * status_every);
  if (!pc.config_from_log.empty()) std::cerr << "esm-controller: configuration from " << pc.config_from_log << "\n";
  std::cerr << "esm-controller: " << config.servo.law->info.name << ", " << config.desired.size()
            << " desired points, loop " << pc.rate << " Hz, stale after " << StaleThreshold::kStalePeriods
            << " frame intervals within ["
            << kMinStaleAfter << ", " << config.stale_after << "] s, id "
            << controller_id << "\n";
  config_out.publish(config_msg);

  const std::int64_t start_ns = monotonic_ns();
  PeriodicSchedule schedule(period_ns, start_ns);
  std::int64_t last_wake_ns = start_ns;
  bool have_frame = false;
  ControllerState last_state = ControllerState::waiting;
  bool was_driver_stopped = false;
  bool was_two_senders = false;
  std::int64_t seq = 0;
  for (; !stop_requested(); ++seq) {
    schedule.wait();
    const std::int64_t wake_ns = monotonic_ns();
    have_frame = latest->take() || have_frame;
    const TickResult& tick = core.tick(have_frame ? &latest->read() : nullptr, wake_ns);
    fill_twist_message(tick, realtime_us(), seq, monotonic_ns() - wake_ns, twist);
    const bool driver_stopped = driver_stopped_flag.load();
    const bool two_senders = !driver_stopped && wake_ns < second_sender_until_ns.load(std::memory_order_relaxed);
    if (two_senders) {
      for (int i = 0; i < 3; ++i) twist.v[i] = twist.omega[i] = 0.0;
      twist.status = twist_t::STATUS_TWO_SENDERS;
    }
    if (driver_stopped) {
      for (int i = 0; i < 3; ++i) twist.v[i] = twist.omega[i] = 0.0;
      twist.status = twist_t::STATUS_DRIVER_STOPPED;
    }
    twist_out.publish(twist);
    if (driver_stopped != was_driver_stopped) {
      was_driver_stopped = driver_stopped;
      std::fprintf(stderr, "esm-controller: %s\n", driver_stopped ? "the driver reports STOP: stopped, commanding zero"
                                                                   : "the driver is no longer stopped: servoing again");
    }

    if (two_senders != was_two_senders) {
      was_two_senders = two_senders;
      if (two_senders) {
        std::fprintf(stderr, "esm-controller: two senders publish features for camera %d (two systems on one LCM URL?): "
                             "commanding zero\n", pc.camera_id);
      } else {
        std::fprintf(stderr, "esm-controller: one sender of features again: servoing again\n");
      }
    }

    if (tick.state != last_state) {
      std::fprintf(stderr, "esm-controller: %.*s -> %.*s (error %.3f px, %d points)\n",
                   static_cast<int>(describe(last_state).size()), describe(last_state).data(),
                   static_cast<int>(describe(tick.state).size()), describe(tick.state).data(),
                   tick.step->error_px_max, tick.step->points_used);
      last_state = tick.state;
    }
    if (seq % status_every == 0) {
      const LoopSummary s = stats.take();
      fill_status_message(tick, s,
                          {seq + 1, schedule.missed(), frames_refused.load(std::memory_order_relaxed), features.refused()},
                          twist.utime, status);
      if (two_senders) {
        status.state = controller_status_t::STATE_FAULT;
        status.twist_status = twist.status;
        status.message = "two senders publish FEATURES for this camera (two systems on one LCM URL?): commanding zero";
      }
      if (driver_stopped) {
        status.state = controller_status_t::STATE_STOPPED;
        status.twist_status = twist.status;
        status.message = "the robot driver reports STOP: commanding zero until it is re-armed";
      }
      status_out.publish(status);
    }
    if (seq % config_every == 0 && seq > 0) config_out.publish(config_msg);
    const std::int64_t done_ns = monotonic_ns();
    if (seq > 0) stats.record(static_cast<double>(wake_ns - last_wake_ns) * 1e-9, static_cast<double>(done_ns - wake_ns) * 1e-9);
    last_wake_ns = wake_ns;
    if (pc.duration > 0.0 && static_cast<double>(done_ns - start_ns) * 1e-9 >= pc.duration) break;
  }
  // A clean stop commands zero rather than leaving the last twist to the robot's watchdog.
  TickResult stop;
  stop.step = &core.last_step();
  stop.status = stop.step->features_seq >= 0 ? TwistStatus::stale : TwistStatus::no_features;
  if (have_frame) stop.features_age = static_cast<double>(monotonic_ns() - latest->read().arrival_ns) * 1e-9;
  fill_twist_message(stop, realtime_us(), seq, 0, twist);
  twist_out.publish(twist);
  std::cerr << "esm-controller: stopped after " << seq << " ticks, " << schedule.missed() << " deadline misses, final "
            << describe(last_state) << " at " << core.last_step().error_px_max << " px\n";
  running.store(false);
  lcm_thread.join();
  return 0;
}

}  // namespace
}  // namespace esm

int main(int argc, char** argv) {
  return esm::run_main("esm-controller", [&] {
    esm::ProcessConfig config;
    if (auto code = esm::parse(argc, argv, config)) return *code;
    return esm::run(config);
  });
}
