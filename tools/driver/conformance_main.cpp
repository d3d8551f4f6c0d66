// esm-conformance: starts a robot driver process on a private LCM URL (it must honour
// LCM_DEFAULT_URL), drives it over LCM as controllers, tools and a hostile peer would, and checks
// every rule of the driver contract (docs/drivers.md). One line per rule, a summary, exit 0 only if
// every rule passes.
//
// What it reads back: DRIVER_STATUS (state, counters, the limits the driver enforces) and CAMERA_POSE
// (the applied camera twist and the pose, at the driver's pose rate). Accelerations are measured
// between consecutive CAMERA_POSE messages on the driver's own utime (a sender's utime is compared
// only with its own earlier ones).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "esm/camera_pose_t.hpp"
#include "esm/channels.hpp"
#include "esm/driver_messages.hpp"
#include "esm/flag_parser.hpp"
#include "esm/process_clock.hpp"
#include "esm/safe_decode.hpp"

namespace esm {
namespace {

constexpr std::int64_t kControllerA = 1001;
constexpr std::int64_t kControllerB = 2002;
constexpr double kTwistPeriod = 0.01;  // s: a 100 Hz controller
// At rest: the applied twist below these (a hardware driver may report sensor noise).
constexpr double kRestLinear = 1e-6, kRestAngular = 1e-6;
// Measured accelerations may exceed the limit by this factor (the pose period's jitter).
constexpr double kAccelerationSlack = 1.15;

struct PoseSample {
  std::int64_t utime;
  Twist twist;
  Eigen::Vector3d position;
};

class Bus {
 public:
  explicit Bus(const std::string& url) : lcm_(url) {
    lcm_.subscribe(std::string(channel::kDriverStatus), &Bus::on_status, this);
    lcm_.subscribe(std::string(channel::kCameraPose), &Bus::on_pose, this);
  }
  bool good() { return lcm_.good(); }

  // Runs for `seconds`, publishing `twist` from `controller` every 10 ms when controller != 0.
  void run(double seconds, std::int64_t controller = 0, const Twist& twist = Twist::Zero()) {
    const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
    std::int64_t next = monotonic_ns();
    while (monotonic_ns() < end) {
      if (controller != 0 && monotonic_ns() >= next) {
        send_twist(controller, seq_[controller]++, twist);
        next += static_cast<std::int64_t>(kTwistPeriod * 1e9);
      }
      lcm_.handleTimeout(1);
    }
  }
  // Runs until pred() or the timeout; false on the timeout.
  bool until(double seconds, const std::function<bool()>& pred) {
    const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
    while (!pred()) {
      if (monotonic_ns() > end) return false;
      lcm_.handleTimeout(5);
    }
    return true;
  }
  void send_twist(std::int64_t controller, std::int64_t seq, const Twist& xi) {
    twist_t t{};
    t.utime = realtime_us();
    t.seq = seq;
    t.controller_id = controller;
    t.features_seq = -1;
    for (int i = 0; i < 3; ++i) {
      t.v[i] = xi(i);
      t.omega[i] = xi(3 + i);
    }
    t.law = "conformance";
    lcm_.publish(std::string(channel::kTwist), &t);
  }
  std::int64_t next_seq(std::int64_t controller) const { return seq_.count(controller) ? seq_.at(controller) : 0; }
  void set_seq(std::int64_t controller, std::int64_t seq) { seq_[controller] = seq; }
  void send_command(DriverCommand c, std::int64_t controller = kAnyController) {
    const driver_command_t m = driver_command_message(c, controller, realtime_us(), command_seq_++, "esm-conformance");
    lcm_.publish(std::string(channel::kDriverCommand), &m);
  }
  void send_raw(const std::string& channel, const std::vector<std::uint8_t>& bytes) {
    lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
  }

  std::optional<driver_status_t> status;
  std::int64_t statuses = 0;
  std::vector<PoseSample> poses;

 private:
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    driver_status_t s;
    if (safe_decode(std::span<const std::uint8_t>(static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size), s) !=
        DecodeStatus::ok) {
      return;
    }
    status = s;
    ++statuses;
  }
  void on_pose(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    camera_pose_t p;
    if (safe_decode(std::span<const std::uint8_t>(static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size), p) !=
        DecodeStatus::ok) {
      return;
    }
    PoseSample s{p.utime, Twist(), Eigen::Vector3d(p.position[0], p.position[1], p.position[2])};
    s.twist << p.v[0], p.v[1], p.v[2], p.omega[0], p.omega[1], p.omega[2];
    poses.push_back(s);
  }

  lcm::LCM lcm_;
  std::map<std::int64_t, std::int64_t> seq_;
  std::int64_t command_seq_ = 0;
};

bool at_rest(const Twist& xi) { return xi.head<3>().norm() <= kRestLinear && xi.tail<3>().norm() <= kRestAngular; }

// The largest linear and angular accelerations (norm changes per second) over poses[from, to).
std::pair<double, double> peak_acceleration(const std::vector<PoseSample>& p, std::size_t from, std::size_t to) {
  double linear = 0.0, angular = 0.0;
  for (std::size_t i = from + 1; i < std::min(to, p.size()); ++i) {
    const double dt = static_cast<double>(p[i].utime - p[i - 1].utime) * 1e-6;
    if (dt <= 0.0) continue;
    linear = std::max(linear, (p[i].twist.head<3>() - p[i - 1].twist.head<3>()).norm() / dt);
    angular = std::max(angular, (p[i].twist.tail<3>() - p[i - 1].twist.tail<3>()).norm() / dt);
  }
  return {linear, angular};
}

class Report {
 public:
  bool rule(const std::string& name, bool ok, const std::string& detail) {
    std::printf("%-4s %-28s %s\n", ok ? "ok" : "FAIL", name.c_str(), detail.c_str());
    std::fflush(stdout);
    (ok ? passed_ : failed_)++;
    return ok;
  }
  int summary() const {
    std::printf("%d of %d rules passed%s\n", passed_, passed_ + failed_, failed_ ? "" : ": the driver conforms");
    return failed_ == 0 ? 0 : 1;
  }

 private:
  int passed_ = 0, failed_ = 0;
};

std::string fmt(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c, d);
  return text;
}

// The contract, rule by rule, in the order a driver's life runs through it.
int check_driver(Bus& bus) {
  Report r;
  const Twist forward = (Twist() << 0.05, 0.0, 0.0, 0.0, 0.0, 0.1).finished();
  const Twist backward = -forward;

  const bool reporting = bus.until(5.0, [&] { return bus.statuses >= 3 && !bus.poses.empty(); });
  if (!r.rule("status reporting", reporting, "DRIVER_STATUS and CAMERA_POSE arrive")) return r.summary();
  const std::int64_t t0 = monotonic_ns();
  const std::int64_t s0 = bus.statuses;
  bus.run(1.0);
  const double status_rate = static_cast<double>(bus.statuses - s0) / (static_cast<double>(monotonic_ns() - t0) * 1e-9);
  const driver_status_t first = *bus.status;
  r.rule("status rate", status_rate >= 5.0, fmt("%.1f DRIVER_STATUS per second (>= 5)", status_rate));
  const bool limits_ok = first.linear_acceleration_limit > 0 && first.angular_acceleration_limit > 0 &&
                         first.linear_speed_limit > 0 && first.angular_speed_limit > 0 && first.watchdog_timeout > 0 &&
                         first.watchdog_timeout <= kMaxWatchdog;
  r.rule("limits reported", limits_ok,
         fmt("speed %.3g m/s %.3g rad/s, acceleration %.3g m/s^2 %.3g rad/s^2", first.linear_speed_limit,
             first.angular_speed_limit, first.linear_acceleration_limit, first.angular_acceleration_limit) +
             fmt(", watchdog %.3g s (<= %.3g)", first.watchdog_timeout, kMaxWatchdog));
  const double A = first.linear_acceleration_limit * kAccelerationSlack;
  const double W = first.angular_acceleration_limit * kAccelerationSlack;

  // Disarmed start.
  std::size_t mark = bus.poses.size();
  const std::int64_t not_armed_before = first.refused_not_armed;
  bus.run(0.5, kControllerA, forward);
  bus.run(0.2);
  bool still = true;
  for (std::size_t i = mark; i < bus.poses.size(); ++i) {
    still = still && at_rest(bus.poses[i].twist) && (bus.poses[i].position - bus.poses[mark].position).norm() < 1e-9;
  }
  r.rule("disarmed start", first.state == driver_status_t::STATE_DISARMED && !first.armed && still &&
                               bus.status->refused_not_armed > not_armed_before,
         fmt("starts disarmed, twists refused as 'not armed' (%.0f), no motion", double(bus.status->refused_not_armed)));

  // Arming, first motion without a step, rate limits.
  bus.send_command(DriverCommand::arm);
  const bool armed = bus.until(1.0, [&] { return bus.status && bus.status->armed; });
  r.rule("arming", armed, "ARM on DRIVER_COMMAND arms it (DRIVER_STATUS armed)");
  mark = bus.poses.size();
  bus.run(1.5, kControllerA, forward);
  std::size_t first_motion = mark;
  while (first_motion < bus.poses.size() && at_rest(bus.poses[first_motion].twist)) ++first_motion;
  const bool moved = first_motion < bus.poses.size();
  const auto [ramp_linear, ramp_angular] = peak_acceleration(bus.poses, first_motion == 0 ? 0 : first_motion - 1, bus.poses.size());
  r.rule("follows the commander", moved && bus.status->commander_id == kControllerA &&
                                      (bus.poses.back().twist - forward).norm() < 1e-3,
         fmt("moves, and reaches the commanded twist (error %.2g)", moved ? (bus.poses.back().twist - forward).norm() : -1.0));
  if (moved && first_motion > 0) {
    const PoseSample& a = bus.poses[first_motion - 1];
    const PoseSample& b = bus.poses[first_motion];
    const double dt = static_cast<double>(b.utime - a.utime) * 1e-6;
    const bool small = b.twist.head<3>().norm() <= A * dt && b.twist.tail<3>().norm() <= W * dt;
    r.rule("no step at first motion", small,
           fmt("first non-zero twist %.3g m/s, %.3g rad/s after %.1f ms from rest", b.twist.head<3>().norm(),
               b.twist.tail<3>().norm(), dt * 1e3));
  } else {
    r.rule("no step at first motion", false, "no motion, or moving before the first twist");
  }
  r.rule("rate limits", ramp_linear <= A && ramp_angular <= W,
         fmt("peak acceleration %.3g m/s^2 (limit %.3g), %.3g rad/s^2 (limit %.3g)", ramp_linear,
             first.linear_acceleration_limit, ramp_angular, first.angular_acceleration_limit));

  // One commander: B's twists refused while A is live.
  const std::int64_t other_before = bus.status->refused_other_controller;
  mark = bus.poses.size();
  {
    const std::int64_t end = monotonic_ns() + 500'000'000;
    while (monotonic_ns() < end) {
      bus.send_twist(kControllerB, bus.next_seq(kControllerB), backward);
      bus.set_seq(kControllerB, bus.next_seq(kControllerB) + 1);
      bus.run(kTwistPeriod, kControllerA, forward);
    }
  }
  bool kept = true;
  for (std::size_t i = mark; i < bus.poses.size(); ++i) kept = kept && bus.poses[i].twist.dot(forward) > 0.0;
  bus.run(0.15, kControllerA, forward);
  r.rule("one commander", kept && bus.status->commander_id == kControllerA &&
                              bus.status->refused_other_controller > other_before,
         fmt("another controller's twists refused (%.0f) and counted; motion stays the commander's",
             double(bus.status->refused_other_controller - other_before)));

  // Order: replayed twists (old seq) are dropped.
  const std::int64_t stale_before = bus.status->refused_stale_seq;
  mark = bus.poses.size();
  for (int i = 0; i < 20; ++i) {
    bus.send_twist(kControllerA, 1 + i, backward);  // seqs long since applied, between fresh ones
    bus.run(kTwistPeriod, kControllerA, forward);
  }
  bool ignored = true;
  for (std::size_t i = mark; i < bus.poses.size(); ++i) ignored = ignored && bus.poses[i].twist.dot(forward) > 0.0;
  bus.run(0.15, kControllerA, forward);
  // The count arrives with the driver's next status (10 Hz), later on a loaded machine.
  const std::int64_t status_end = monotonic_ns() + 1'000'000'000;
  while (bus.status->refused_stale_seq < stale_before + 20 && monotonic_ns() < status_end) bus.run(0.05, kControllerA, forward);
  r.rule("seq order", ignored && bus.status->refused_stale_seq >= stale_before + 20,
         fmt("20 replayed twists dropped as stale (%.0f counted), no reversal", double(bus.status->refused_stale_seq - stale_before)));

  // Refusals: non-finite, absurd, malformed; the driver survives and stops the target.
  const driver_status_t before_garbage = *bus.status;
  Twist nan = forward;
  nan(1) = std::nan("");
  bus.send_twist(kControllerA, bus.next_seq(kControllerA), nan);
  bus.set_seq(kControllerA, bus.next_seq(kControllerA) + 1);
  bus.send_twist(kControllerA, bus.next_seq(kControllerA), forward * 1e4);
  bus.set_seq(kControllerA, bus.next_seq(kControllerA) + 1);
  bus.send_raw(std::string(channel::kTwist), std::vector<std::uint8_t>(37, 0xff));
  bus.send_raw(std::string(channel::kDriverCommand), std::vector<std::uint8_t>(5, 0x01));
  bus.run(0.3, kControllerA, forward);
  const driver_status_t& after_garbage = *bus.status;
  r.rule("bad twists refused", after_garbage.refused_non_finite > before_garbage.refused_non_finite &&
                                   after_garbage.refused_absurd > before_garbage.refused_absurd &&
                                   after_garbage.refused_malformed >= before_garbage.refused_malformed + 2 &&
                                   bus.statuses > 0 && after_garbage.armed,
         fmt("non-finite %.0f, absurd %.0f, malformed %.0f counted; still running and armed",
             double(after_garbage.refused_non_finite - before_garbage.refused_non_finite),
             double(after_garbage.refused_absurd - before_garbage.refused_absurd),
             double(after_garbage.refused_malformed - before_garbage.refused_malformed)));

  // Stop latch.
  bus.run(0.5, kControllerA, forward);
  mark = bus.poses.size();
  bus.send_command(DriverCommand::stop);
  const std::int64_t stopped_before = bus.status->refused_stopped;
  bus.run(2.0, kControllerA, forward);
  std::size_t rest = mark;
  while (rest < bus.poses.size() && !at_rest(bus.poses[rest].twist)) ++rest;
  bool stays = rest < bus.poses.size();
  for (std::size_t i = rest; i < bus.poses.size(); ++i) stays = stays && at_rest(bus.poses[i].twist);
  const auto [stop_linear, stop_angular] = peak_acceleration(bus.poses, mark == 0 ? 0 : mark - 1, rest + 1);
  const double stop_time = rest < bus.poses.size() ? static_cast<double>(bus.poses[rest].utime - bus.poses[mark].utime) * 1e-6 : -1;
  r.rule("stop latch", stays && bus.status->stopped && bus.status->refused_stopped > stopped_before,
         fmt("STOP: at rest after %.3f s and stays there while twists keep coming (%.0f refused)", stop_time,
             double(bus.status->refused_stopped - stopped_before)));
  r.rule("stop decelerates within limits", stop_linear <= A && stop_angular <= W && stop_time > 0.0,
         fmt("peak deceleration %.3g m/s^2, %.3g rad/s^2", stop_linear, stop_angular));
  bus.send_command(DriverCommand::arm, kControllerA);
  bus.until(1.0, [&] { return bus.status && bus.status->armed; });
  bus.run(1.0, kControllerA, backward);
  r.rule("re-arming clears the stop", !bus.status->stopped && bus.status->commander_id == kControllerA &&
                                          !bus.poses.empty() && bus.poses.back().twist.dot(backward) > 0.0,
         "ARM after STOP: follows the commander again");

  // Watchdog: the commander falls silent.
  bus.run(0.5, kControllerA, forward);
  mark = bus.poses.size();
  const std::int64_t silent_at = bus.poses.empty() ? 0 : bus.poses.back().utime;
  bus.run(1.5);
  std::size_t quiet = mark;
  while (quiet < bus.poses.size() && !at_rest(bus.poses[quiet].twist)) ++quiet;
  const bool came_to_rest = quiet < bus.poses.size();
  const auto [dog_linear, dog_angular] = peak_acceleration(bus.poses, mark == 0 ? 0 : mark - 1, quiet + 1);
  const double rest_after = came_to_rest ? static_cast<double>(bus.poses[quiet].utime - silent_at) * 1e-6 : -1.0;
  const bool not_instant = mark + 1 < bus.poses.size() && !at_rest(bus.poses[mark].twist);
  r.rule("watchdog deceleration",
         came_to_rest && bus.status->watchdog && dog_linear <= A && dog_angular <= W && not_instant &&
             rest_after >= first.watchdog_timeout * 0.5,
         fmt("silent commander: at rest %.3f s after its last twist (watchdog %.3g s), peak %.3g m/s^2 %.3g rad/s^2",
             rest_after, first.watchdog_timeout, dog_linear, dog_angular));

  // Armed for A by name: nobody else inherits the arm, even with A silent.
  const std::int64_t refused_before = bus.status->refused_other_controller;
  bus.run(0.3, kControllerB, backward);
  r.rule("named commander kept", bus.status->commander_id == kControllerA &&
                                     bus.status->refused_other_controller > refused_before &&
                                     at_rest(bus.poses.back().twist),
         "armed for a named controller: another is refused even after it fell silent");

  // Armed for any controller: one takes over once the commander was silent past the watchdog.
  bus.send_command(DriverCommand::arm);
  bus.until(1.0, [&] { return bus.status && bus.status->armed && bus.status->armed_for == kAnyController; });
  bus.run(0.3, kControllerA, forward);
  bus.run(0.3);
  const std::int64_t takeovers_before = bus.status->takeovers;
  bus.run(0.3, kControllerB, backward);
  r.rule("takeover after silence", bus.status->commander_id == kControllerB && bus.status->takeovers > takeovers_before,
         "armed for any controller: a new one takes over once the commander was silent past the watchdog");
  bus.send_command(DriverCommand::disarm);
  bus.until(1.0, [&] { return bus.status && bus.status->state == driver_status_t::STATE_DISARMED; });
  bus.run(1.0);
  r.rule("disarm", bus.status->state == driver_status_t::STATE_DISARMED && !bus.poses.empty() && at_rest(bus.poses.back().twist),
         "DISARM brings it to rest, disarmed");
  return r.summary();
}

pid_t start_driver(const std::string& command, const std::string& url) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    setenv("LCM_DEFAULT_URL", url.c_str(), 1);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

void stop_driver(pid_t pid) {
  kill(-pid, SIGINT);
  for (int i = 0; i < 30; ++i) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return;
    usleep(100'000);
  }
  kill(-pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

}  // namespace
}  // namespace esm

int main(int argc, char** argv) {
  std::string driver, url;
  int port = 7900 + static_cast<int>(getpid() % 90);
  esm::FlagParser flags("esm-conformance",
                        "Checks a robot driver against the contract of docs/drivers.md: starts --driver on a private\n"
                        "LCM URL (passed as LCM_DEFAULT_URL), drives it over LCM and prints one line per rule.\n"
                        "Exit 0 only if every rule passes.");
  flags.add("driver", "the driver's command line, run by /bin/sh (e.g. \"build/bin/esm-sim --robot ur5e\")", driver);
  flags.add("port", "udpm port of the private LCM URL (default from the process id, 7900-7989)", port);
  flags.add("lcm-url", "the private LCM URL (overrides --port)", url);
  if (auto code = flags.parse(argc, argv)) return *code;
  if (driver.empty()) {
    std::cerr << "esm-conformance: --driver is required (see --help)\n";
    return 2;
  }
  if (url.empty()) url = "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
  esm::Bus bus(url);
  if (!bus.good()) {
    std::cerr << "esm-conformance: cannot open LCM at '" << url << "'\n";
    return 1;
  }
  std::cout << "driver: " << driver << "\nLCM: " << url << "\n";
  const pid_t pid = esm::start_driver(driver, url);
  const int code = esm::check_driver(bus);
  esm::stop_driver(pid);
  return code;
}
