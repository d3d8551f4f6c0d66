// esm-vision: the camera. Gets frames from a source, detects AprilTags, publishes their corners on
// FEATURES and, for each frame, where its time went and what was dropped on VISION_STATUS. Sources:
// render (the scene at a CAMERA_POSE, rendered on the pose's arrival and stamped with its utime), lcm
// (IMAGE messages, e.g. a log played back), files, video, camera.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "esm/apriltag_detector.hpp"
#include "esm/data_files.hpp"
#include "esm/camera_pose_message.hpp"
#include "esm/channels.hpp"
#include "esm/features_message.hpp"
#include "esm/image_message.hpp"
#include "esm/publisher.hpp"
#include "esm/vision_status_message.hpp"
#include "esm/flag_parser.hpp"
#include "esm/image_files_source.hpp"
#include "esm/lcm_url.hpp"
#include "esm/process_clock.hpp"
#include "esm/process_main.hpp"
#include "esm/rendered_source.hpp"
#include "esm/pose_intake.hpp"
#include "esm/pushed_frame_source.hpp"
#include "esm/rate_limited_log.hpp"
#include "esm/receiver.hpp"
#include "esm/render_flags.hpp"
#include "esm/renderer.hpp"
#include "esm/stop_signal.hpp"
#include "esm/video_capture_source.hpp"
#include "esm/vision_pipeline.hpp"

namespace esm {
namespace {

struct VisionConfig {
  std::string lcm_url = default_lcm_url();
  std::string source = "render";  // render | lcm | files | video | camera
  std::string scene = default_scene_path().string();
  std::string input;              // files: a file, folder or glob; video: a path; camera: an index
  double rate = 30.0;             // Hz: camera rate for render, files and video; 0 = as fast as possible
  int camera_id = 0;
  bool publish_images = false;
  double duration = 0.0;
  std::string pose_channel{channel::kCameraPose}, image_channel{channel::kImage}, features_channel{channel::kFeatures};
  std::string status_channel{channel::kVisionStatus};
  double quad_decimate = kRealTimeQuadDecimate;
  RenderOptions render;
  bool quiet = false;
};

std::optional<int> parse(int argc, char** argv, VisionConfig& c) {
  FlagParser flags("esm-vision",
                   "Camera process: frames -> AprilTag corners -> FEATURES, and per frame VISION_STATUS (stage\n"
                   "times, drops). In render mode it draws the scene at --rate, each frame on the first CAMERA_POSE\n"
                   "to arrive in its period (with --rate 0: as fast as it can, on the newest pose), and stamps the\n"
                   "image with the pose's utime.");
  flags.add("lcm-url", "LCM URL (else LCM_DEFAULT_URL); image receivers get recv_buf_size added", c.lcm_url);
  flags.add("source", "render, lcm (IMAGE messages), files, video or camera", c.source);
  flags.add("scene", "scene file: the camera's calibration and the tags' sizes (and what to render)", c.scene);
  flags.add("input", "files: a file, folder or glob; video: a path; camera: a device index", c.input);
  flags.add("rate", "frames per second for render, files and video (0: as fast as possible)", c.rate);
  flags.add("camera-id", "camera id written into the messages", c.camera_id);
  flags.add_switch("publish-images", "also publish each image on IMAGE, so a log can replay vision", c.publish_images);
  flags.add("duration", "seconds to run, 0 = until stopped or the source ends", c.duration);
  flags.add("pose-channel", "input channel of the pose (render)", c.pose_channel);
  flags.add("image-channel", "channel of the images (input for lcm, output for --publish-images)", c.image_channel);
  flags.add("features-channel", "output channel", c.features_channel);
  flags.add("status-channel", "output channel of the per-frame status", c.status_channel);
  flags.add("quad-decimate", "AprilTag quad_decimate: quads found at 1/D size, edges refined at full size"
            " (1: tags from 8 px of side, not 16; about 3.4x slower)", c.quad_decimate);
  esm::add_pixel_flags(flags, c.render, "render: ");
  flags.add("blur-sigma", "render: Gaussian blur, px", c.render.blur_sigma);
  flags.add("noise-sigma", "render: additive Gaussian noise, grey levels", c.render.noise_sigma);
  flags.add_switch("distort", "render: apply the scene camera's lens distortion", c.render.distort);
  flags.add_switch("quiet", "do not report frames without features", c.quiet);
  if (auto code = flags.parse(argc, argv)) return code;
  const std::vector<std::string> sources = {"render", "lcm", "files", "video", "camera"};
  if (std::find(sources.begin(), sources.end(), c.source) == sources.end()) {
    throw std::invalid_argument("unknown --source '" + c.source + "': render, lcm, files, video or camera");
  }
  if (!(c.rate >= 0.0 && c.rate <= 1000.0)) throw std::invalid_argument("--rate must be in [0, 1000]");
  if ((c.source == "files" || c.source == "video" || c.source == "camera") && c.input.empty()) {
    throw std::invalid_argument("--source " + c.source + " needs --input");
  }
  if (!(c.duration >= 0.0)) throw std::invalid_argument("--duration must be non-negative");
  validate(c.render);
  return std::nullopt;
}

// What a live source waits for before each frame, and what it refused or dropped on the way.
class LiveInput {
 public:
  virtual ~LiveInput() = default;
  // Handles LCM until the next frame's input is there, until_ns passes (vision's monotonic clock), or
  // stop() says to give up. periodic: a camera period has just begun.
  virtual void await(lcm::LCM& lcm, bool periodic, std::int64_t until_ns, const std::function<bool()>& stop) = 0;
  virtual void count(VisionCounters& counters) const = 0;
  // ns from the arrival of the last input handed out to the moment it was handed out; -1 if unknown.
  virtual std::int64_t age_ns() const { return -1; }

  static constexpr int kPollMs = 100;  // the longest a wait for input goes without looking at stop()
};

// The CAMERA_POSE messages vision renders (pose_intake.hpp has the rule), handed to it as they arrive.
class LatestPose : public LiveInput {
 public:
  // receive_utime: LCM's stamp as its receive thread took the packet in (vision's wall clock, without
  // ESM_CLOCK_OFFSET_US). The pose's arrival is that instant on the monotonic clock, so that a pose
  // that waited in LCM's queue counts as old. (The wall clock is read over that wait only; a step of
  // it in between would misstate one pose's age and when it was heard.)
  void on_pose(const camera_pose_t& m, std::int64_t receive_utime) {
    const std::int64_t now_ns = monotonic_ns();
    const std::int64_t queued_us = std::max<std::int64_t>(0, realtime_us() - clock_offset_us() - receive_utime);
    const PoseIntake::Verdict verdict = intake_.offer(pose_from_message(m), m.seq, m.utime, now_ns - queued_us * 1000);
    if (verdict == PoseIntake::Verdict::invalid) {
      invalid_log_.report("ignoring an invalid camera pose (seq " + std::to_string(m.seq) + ")", now_ns);
    } else if (verdict == PoseIntake::Verdict::older) {
      older_log_.report("not rendering seq " + std::to_string(m.seq) + ": " + std::string(describe(verdict)), now_ns);
    } else if (verdict == PoseIntake::Verdict::second_sender) {
      second_sender_log_.report(describe(verdict), now_ns);
    }
  }
  void await(lcm::LCM& lcm, bool periodic, std::int64_t until_ns, const std::function<bool()>& stop) override {
    while (lcm.handleTimeout(0) > 0) {
    }
    if (periodic) intake_.period_begins();
    for (std::int64_t left_ns = until_ns - monotonic_ns(); !intake_.waiting() && left_ns > 0 && !stop();
         left_ns = until_ns - monotonic_ns()) {
      lcm.handleTimeout(static_cast<int>(std::clamp<std::int64_t>(left_ns / 1'000'000, 1, kPollMs)));
    }
  }
  std::optional<RenderedSource::StampedPose> take() { return intake_.take(monotonic_ns()); }
  void count(VisionCounters& counters) const override {
    counters.poses_refused = intake_.refused();
    counters.poses_superseded = intake_.superseded();
    counters.poses_second_sender = intake_.second_sender();
  }
  std::int64_t age_ns() const override { return intake_.age_ns(); }

 private:
  PoseIntake intake_;
  RateLimitedLog invalid_log_{"esm-vision"}, older_log_{"esm-vision"}, second_sender_log_{"esm-vision"};
};

// Each IMAGE becomes a pushed frame that keeps its seq, so that replaying a log reproduces its features.
// One message is handled per frame, so that images are processed in order and none is dropped while
// vision keeps up.
class ImageInput : public LiveInput {
 public:
  explicit ImageInput(PushedFrameSource& source) : source_(source) {}
  void on_image(const image_t& m) {
    if (const std::string problem = image_problem(m); !problem.empty()) {
      ++refused_;
      log_.report("refusing image " + std::to_string(m.seq) + ": " + problem, monotonic_ns());
      return;
    }
    RawFrame raw;
    raw.utime = m.utime;
    raw.seq = m.seq;
    raw.width = m.width;
    raw.height = m.height;
    raw.stride = m.stride;
    raw.name = "IMAGE #" + std::to_string(m.seq);
    raw.format = m.pixel_format == image_t::PIXEL_FORMAT_GRAY8  ? PixelFormat::grey8
                 : m.pixel_format == image_t::PIXEL_FORMAT_RGB8 ? PixelFormat::rgb8
                                                                : PixelFormat::bgr8;  // image_problem refused others
    raw.data = std::span<const std::uint8_t>(m.data.data(), m.data.size());
    source_.push(raw);
  }
  void await(lcm::LCM& lcm, bool, std::int64_t, const std::function<bool()>&) override { lcm.handleTimeout(kPollMs); }
  void count(VisionCounters& counters) const override {
    counters.images_refused = refused_;
    counters.images_dropped = static_cast<std::int64_t>(source_.dropped());
  }
  std::int64_t refused() const { return refused_; }

 private:
  PushedFrameSource& source_;
  std::int64_t refused_ = 0;
  RateLimitedLog log_{"esm-vision"};
};

// Publishes each frame's FEATURES, then its VISION_STATUS (and its IMAGE with --publish-images): the
// features go first, since the controller waits for them.
class FeatureOutput {
 public:
  FeatureOutput(lcm::LCM& lcm, const VisionConfig& c)
      : lcm_(lcm), c_(c), status_out_(lcm, c.status_channel, vision_status_t{}.getEncodedSize()) {}

  // inputs: the counters of the source's inputs and of the camera's schedule.
  void process(VisionPipeline& pipeline, const Frame& frame, std::int64_t seq, VisionFrameTimes times,
               const VisionCounters& inputs) {
    const ImageFeatures f = pipeline.process(frame);
    times.detect_ns = pipeline.last_times().detect_ns;
    times.features_ns = pipeline.last_times().features_ns;
    const features_t msg = message_from_points(f.corners, f.utime, seq, c_.camera_id);
    // Stamped as the features are handed to LCM: the receiver may have them before the send returns.
    const std::int64_t handed_utime = realtime_us();
    const std::int64_t send_ns = monotonic_ns();
    lcm_.publish(c_.features_channel, &msg);
    times.send_ns = monotonic_ns() - send_ns;

    const bool empty = f.corners.empty();
    ++counters_.frames;
    if (empty) ++counters_.frames_without_features;
    if (!f.problem.empty()) ++counters_.frames_failed;
    VisionCounters all = inputs;
    all.frames = counters_.frames;
    all.frames_without_features = counters_.frames_without_features;
    all.frames_failed = counters_.frames_failed;
    fill_vision_status({seq, f.utime, c_.camera_id, msg.n}, times, all, handed_utime, status_);
    status_out_.publish(status_);

    if (c_.publish_images && !frame.grey.empty()) {
      const cv::Mat& g = frame.grey;
      const image_t image = image_message(std::span<const std::uint8_t>(g.data, g.step[0] * static_cast<std::size_t>(g.rows)),
                                          g.cols, g.rows, static_cast<int>(g.step[0]), frame.utime, seq, c_.camera_id);
      lcm_.publish(c_.image_channel, &image);
    }
    if (!c_.quiet && (empty != last_empty_ || !f.problem.empty())) {
      std::cerr << "esm-vision: " << frame.name << ": "
                << (f.problem.empty() ? std::to_string(f.corners.size()) + " corners" : f.problem) << "\n";
    }
    last_empty_ = empty;
  }
  std::int64_t frames() const { return counters_.frames; }
  std::int64_t empty() const { return counters_.frames_without_features; }

 private:
  lcm::LCM& lcm_;
  const VisionConfig& c_;
  Publisher<vision_status_t> status_out_;
  vision_status_t status_{};
  VisionCounters counters_;
  bool last_empty_ = false;
};

bool out_of_time(const VisionConfig& c, std::int64_t start_ns) {
  return stop_requested() || (c.duration > 0.0 && static_cast<double>(monotonic_ns() - start_ns) * 1e-9 >= c.duration);
}

// The one loop of every source. At a fixed --rate it waits for each camera period, then for the
// live source's input (LiveInput::await), and takes a frame; with --rate 0, or for images over LCM, it
// takes a frame as soon as its input is there. input: null for a source that is not live;
// packets_refused: the input channel's undecodable packets.
int run_loop(const VisionConfig& c, ImageSource& source, LiveInput* input, const std::function<std::int64_t()>& packets_refused,
             lcm::LCM& lcm, VisionPipeline& pipeline, FeatureOutput& out) {
  const std::int64_t start_ns = monotonic_ns();
  std::optional<PeriodicSchedule> schedule;
  if (c.rate > 0.0 && c.source != "lcm") schedule.emplace(static_cast<std::int64_t>(std::llround(1e9 / c.rate)), start_ns);
  const std::function<bool()> stop = [&] { return out_of_time(c, start_ns); };
  std::int64_t seq = 0, readable = 0, waits = 0;
  while (!stop()) {
    if (schedule) schedule->wait();
    // The input comes by the end of the camera period (or of a poll at --rate 0); a period in which no
    // pose arrives has no frame.
    if (input) {
      const std::int64_t until_ns = schedule ? schedule->deadline_ns() + schedule->period_ns()
                                             : monotonic_ns() + LiveInput::kPollMs * 1'000'000LL;
      input->await(lcm, schedule.has_value(), until_ns, stop);
    }
    const std::int64_t frame_start_ns = monotonic_ns();
    std::optional<Frame> frame = source.next();
    VisionFrameTimes times;
    times.render_ns = monotonic_ns() - frame_start_ns;
    if (!frame) {
      if (!source.live()) break;
      // A camera on a robot that does not report its pose produces no image we could stamp.
      if (c.source == "render" && out.frames() == 0 && monotonic_ns() - start_ns > (waits + 1) * 2'000'000'000LL) {
        ++waits;
        std::cerr << "esm-vision: waiting for " << c.pose_channel << "\n";
      }
      continue;
    }
    if (input) times.pose_age_ns = input->age_ns();
    if (frame->utime == 0) frame->utime = realtime_us();
    readable += frame->grey.empty() ? 0 : 1;
    VisionCounters inputs;
    if (input) input->count(inputs);
    inputs.packets_refused = packets_refused ? packets_refused() : 0;
    inputs.periods_missed = schedule ? schedule->missed() : 0;
    out.process(pipeline, *frame, frame->seq >= 0 ? frame->seq : seq, times, inputs);
    ++seq;
  }
  std::cerr << "esm-vision: " << out.frames() << " frames processed, " << out.empty() << " without features"
            << (schedule ? ", " + std::to_string(schedule->missed()) + " camera periods missed" : std::string()) << "\n";
  if (readable == 0 && !source.live()) {
    std::cerr << "esm-vision: no image could be read from " << c.source << " '" << c.input << "'\n";
    return 1;
  }
  return 0;
}

int camera_index(const std::string& input) {
  int index = -1;
  const auto [end, ec] = std::from_chars(input.data(), input.data() + input.size(), index);
  if (ec != std::errc() || end != input.data() + input.size() || index < 0) {
    throw std::invalid_argument("--input for --source camera must be a device index (0, 1, ...), not '" + input + "'");
  }
  return index;
}

// Where the process is assembled: the source of frames, and the subscriptions that feed a live one.
int run(const VisionConfig& c) {
  const Scene scene = load_scene(c.scene);
  AprilTagOptions options;
  options.family = scene.tags.front().family;
  options.quad_decimate = static_cast<float>(c.quad_decimate);
  VisionPipeline pipeline(scene, options);
  const std::string url = c.source == "lcm" ? with_receive_buffer(c.lcm_url, kImageReceiveBuffer) : c.lcm_url;
  lcm::LCM lcm(url);
  require_good(lcm, url);
  install_stop_handlers();
  FeatureOutput out(lcm, c);
  std::cerr << "esm-vision: source " << c.source << ", features on " << c.features_channel
            << (c.publish_images ? ", images on " + c.image_channel : std::string()) << "\n";

  if (c.source == "render") {
    Renderer renderer(c.render);
    LatestPose pose;
    Receiver<camera_pose_t> poses(lcm, c.pose_channel, "esm-vision",
                                  [&pose](const camera_pose_t& m, std::int64_t receive_utime) { pose.on_pose(m, receive_utime); });
    RenderedSource source([&](const Eigen::Isometry3d& T) { return renderer.render(scene, T); },
                          [&pose] { return pose.take(); });
    const int code = run_loop(c, source, &pose, [&poses] { return poses.refused(); }, lcm, pipeline, out);
    VisionCounters n;
    pose.count(n);
    std::cerr << "esm-vision: " << n.poses_refused << " poses refused, " << poses.refused() << " undecodable, "
              << n.poses_superseded << " superseded by a newer pose, " << n.poses_second_sender
              << " refused as a second sender's\n";
    return code;
  }
  if (c.source == "lcm") {
    PushedFrameSource source(1);
    ImageInput input(source);
    Receiver<image_t> images(lcm, c.image_channel, "esm-vision", [&input](const image_t& m) { input.on_image(m); });
    const int code = run_loop(c, source, &input, [&images] { return images.refused(); }, lcm, pipeline, out);
    std::cerr << "esm-vision: " << input.refused() << " images refused, " << images.refused() << " undecodable, "
              << source.dropped() << " dropped\n";
    return code;
  }
  std::unique_ptr<ImageSource> source;
  if (c.source == "files") source = std::make_unique<ImageFilesSource>(std::vector<std::string>{c.input});
  if (c.source == "video") source = std::make_unique<VideoCaptureSource>(VideoCaptureSource::video_file(c.input));
  if (c.source == "camera") source = std::make_unique<VideoCaptureSource>(VideoCaptureSource::camera(camera_index(c.input)));
  return run_loop(c, *source, nullptr, {}, lcm, pipeline, out);
}

}  // namespace
}  // namespace esm

int main(int argc, char** argv) {
  return esm::run_main("esm-vision", [&] {
    esm::VisionConfig config;
    if (auto code = esm::parse(argc, argv, config)) return *code;
    return esm::run(config);
  });
}
