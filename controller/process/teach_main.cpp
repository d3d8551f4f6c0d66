// esm-teach: teach-by-showing. Records the features the camera sees now (the camera held at the goal)
// and saves them as the controller's desired features (--desired-file of esm-controller).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "esm/channels.hpp"
#include "esm/desired_features.hpp"
#include "esm/features_message.hpp"
#include "esm/flag_parser.hpp"
#include "esm/lcm_url.hpp"
#include "esm/process_clock.hpp"
#include "esm/process_main.hpp"
#include "esm/rate_limited_log.hpp"
#include "esm/receiver.hpp"
#include "esm/stop_signal.hpp"

namespace esm {
namespace {

struct TeachConfig {
  std::string lcm_url = default_lcm_url();
  std::string out;
  std::string features_channel{channel::kFeatures};
  int frames = 10;    // averaged
  int skip = 3;       // first frames ignored, while the pipeline settles
  double timeout = 10.0;
  int camera_id = 0;
  double max_spread_px = 2.0;  // a point that moves more than this between frames: not a still camera
};

struct Sum {
  FeaturePoint mean;
  int count = 0;
  double u_min = 1e300, u_max = -1e300, v_min = 1e300, v_max = -1e300;
  double spread_px() const { return std::max(u_max - u_min, v_max - v_min); }
};

class Recorder {
 public:
  explicit Recorder(const TeachConfig& c) : config_(c), new_frames_(c.camera_id) {}
  void on_features(const features_t& msg) {
    if (const auto verdict = new_frames_.check(msg.camera_id, msg.seq, msg.utime, monotonic_ns()); verdict != NewFrameFilter::Verdict::accepted) {
      log_.report("skipping features " + std::to_string(msg.seq) + " of camera " + std::to_string(msg.camera_id) + ": " +
                      std::string(describe(verdict)),
                  monotonic_ns());
      return;
    }
    FeatureFrame& frame = *frame_;
    frame_from_message(msg, monotonic_ns(), kFrameCapacity, frame);
    if (frame.problem != FrameProblem::none) {
      std::cerr << "esm-teach: skipping features " << msg.seq << ": " << describe(frame.problem) << "\n";
      return;
    }
    if (seen_++ < config_.skip) return;
    for (int i = 0; i < frame.n; ++i) {
      const FeaturePoint& p = frame.points[static_cast<std::size_t>(i)];
      Sum& s = sums_[p.key];
      s.mean.key = p.key;
      s.mean.u += p.u;
      s.mean.v += p.v;
      s.mean.x += p.x;
      s.mean.y += p.y;
      s.mean.z += p.z;
      s.u_min = std::min(s.u_min, p.u);
      s.u_max = std::max(s.u_max, p.u);
      s.v_min = std::min(s.v_min, p.v);
      s.v_max = std::max(s.v_max, p.v);
      ++s.count;
    }
    ++recorded_;
  }
  bool done() const { return recorded_ >= config_.frames; }
  int recorded() const { return recorded_; }

  // The point whose pixels moved most between the recorded frames, and by how much.
  std::pair<CornerKey, double> largest_spread() const {
    std::pair<CornerKey, double> worst{{}, 0.0};
    for (const auto& [key, s] : sums_) {
      if (s.spread_px() > worst.second) worst = {key, s.spread_px()};
    }
    return worst;
  }

  // The points seen in every recorded frame, averaged.
  DesiredFeatures desired() const {
    DesiredFeatures out;
    for (const auto& [key, s] : sums_) {
      if (s.count != recorded_) continue;
      const double k = 1.0 / s.count;
      out.push_back({key, s.mean.u * k, s.mean.v * k, s.mean.x * k, s.mean.y * k, s.mean.z * k});
    }
    return out;
  }

 private:
  const TeachConfig& config_;
  NewFrameFilter new_frames_;
  RateLimitedLog log_{"esm-teach"};
  std::unique_ptr<FeatureFrame> frame_ = std::make_unique<FeatureFrame>();
  std::map<CornerKey, Sum> sums_;
  int seen_ = 0;
  int recorded_ = 0;
};

int run(const TeachConfig& c) {
  lcm::LCM lcm(c.lcm_url);
  require_good(lcm, c.lcm_url);
  Recorder recorder(c);
  Receiver<features_t> features(lcm, c.features_channel, "esm-teach",
                                [&recorder](const features_t& msg) { recorder.on_features(msg); });
  install_stop_handlers();
  const std::int64_t end_ns = monotonic_ns() + static_cast<std::int64_t>(c.timeout * 1e9);
  while (!recorder.done() && !stop_requested() && monotonic_ns() < end_ns) lcm.handleTimeout(100);
  if (!recorder.done()) {
    std::cerr << "esm-teach: only " << recorder.recorded() << " of " << c.frames << " frames on "
              << c.features_channel << " within " << c.timeout << " s; is esm-vision running?\n";
    return 1;
  }
  if (const auto [key, spread] = recorder.largest_spread(); spread > c.max_spread_px) {
    std::cerr << "esm-teach: the frames disagree: corner " << key.corner << " of tag " << key.tag_id << " moved "
              << spread << " px (more than --max-spread-px " << c.max_spread_px
              << "); hold the camera still, and check that one camera publishes on " << c.features_channel << "\n";
    return 1;
  }
  DesiredFeatures desired = recorder.desired();
  try {
    normalise(desired);
    if (desired.size() < 4) throw std::runtime_error("fewer than 4 points were seen in every frame");
    save_desired_features(c.out, desired);
  } catch (const std::exception& e) {
    std::cerr << "esm-teach: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "esm-teach: " << desired.size() << " desired points, the mean of " << recorder.recorded()
            << " frames, written to " << c.out << "\n";
  return 0;
}

}  // namespace
}  // namespace esm

int main(int argc, char** argv) {
  return esm::run_main("esm-teach", [&] {
    esm::TeachConfig c;
    esm::FlagParser flags("esm-teach",
                          "Teach-by-showing: averages the features on FEATURES over a few frames and saves them as\n"
                          "desired features for esm-controller --desired-file. Hold the camera at the goal first.");
    flags.add("out", "file to write (required)", c.out);
    flags.add("lcm-url", "LCM URL (else LCM_DEFAULT_URL)", c.lcm_url);
    flags.add("features-channel", "input channel", c.features_channel);
    flags.add("frames", "frames to average", c.frames);
    flags.add("skip", "frames to ignore first", c.skip);
    flags.add("timeout", "seconds to wait for the frames", c.timeout);
    flags.add("camera-id", "the camera to record: features of any other camera_id are skipped", c.camera_id);
    flags.add("max-spread-px", "refuse when a corner moves more than this between the frames", c.max_spread_px);
    if (auto code = flags.parse(argc, argv)) return *code;
    if (c.out.empty()) throw std::invalid_argument("--out FILE is required");
    if (c.frames < 1) throw std::invalid_argument("--frames must be at least 1");
    if (c.skip < 0) throw std::invalid_argument("--skip must be non-negative");
    if (!(c.timeout > 0.0)) throw std::invalid_argument("--timeout must be positive");
    if (!(c.max_spread_px > 0.0)) throw std::invalid_argument("--max-spread-px must be positive");
    return esm::run(c);
  });
}
