// esm-video: a run's video from its log. The camera images (logged IMAGE, else re-rendered from the
// poses) with the detected and desired corners, the error vectors and a strip plot of the pixel error,
// one frame per camera image, at the camera's own rate. OpenCV's VideoWriter (FFmpeg) writes it.
#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "esm/data_files.hpp"
#include "esm/flag_parser.hpp"
#include "esm/image_t.hpp"
#include "esm/renderer.hpp"
#include "esm/scene.hpp"
#include "frame_painter.hpp"
#include "esm/log_reader.hpp"
#include "esm/process_main.hpp"
#include "run_index.hpp"

namespace {

struct Config {
  std::vector<std::string> positional;  // LOG OUT
  std::string scene = esm::default_scene_path().string();
  double max_fps = 30.0;
  std::string still;
  double still_at = 0.0;
};

std::optional<int> parse(int argc, char** argv, Config& c) {
  esm::FlagParser flags("esm-video",
                        "Writes a run's video from its LCM log: the camera image with the detected corners (dots), the "
                        "desired corners (rings) and the error vectors, coloured by tag, over a strip plot of the pixel "
                        "error. One frame per logged image, or per features message re-rendered from its camera pose "
                        "when the log holds no images, at the camera's rate.");
  flags.add_positional("LOG OUT", "the LCM log, then the video file (.mp4)", c.positional);
  flags.add("scene", "scene file, to re-render images from CAMERA_POSE", c.scene, "FILE");
  flags.add("max-fps", "with neither images nor features: poses per second of video at most", c.max_fps, "HZ");
  flags.add("still", "also write one frame as an image (PNG)", c.still, "FILE");
  flags.add("still-at", "s after the first frame: which frame --still writes", c.still_at, "S");
  if (const auto exit = flags.parse(argc, argv)) return exit;
  if (c.positional.size() != 2 || c.max_fps <= 0 || c.still_at < 0) {
    std::fprintf(stderr, "esm-video: %s\n(see esm-video --help)\n",
                 c.positional.size() != 2 ? "expected LOG and OUT" : "--max-fps must be > 0 and --still-at >= 0");
    return 2;
  }
  return std::nullopt;
}

// The logged image as a BGR or grey cv::Mat; run_index has checked its header (image_problem).
cv::Mat image_of(const esm::image_t& m) {
  const int type = m.pixel_format == esm::image_t::PIXEL_FORMAT_GRAY8 ? CV_8UC1 : CV_8UC3;
  cv::Mat view(m.height, m.width, type, const_cast<std::uint8_t*>(m.data.data()), static_cast<std::size_t>(m.stride));
  cv::Mat image = view.clone();
  if (m.pixel_format == esm::image_t::PIXEL_FORMAT_RGB8) cv::cvtColor(image, image, cv::COLOR_RGB2BGR);
  return image;
}

class VideoOut {
 public:
  VideoOut(std::string path, double fps) : path_(std::move(path)), fps_(fps) {}
  void write(const cv::Mat& frame) {
    if (!writer_.isOpened()) open(frame.size());
    writer_.write(frame);
  }

 private:
  void open(cv::Size size) {
    // H.264 plays in browsers; MPEG-4 part 2 is the fallback every FFmpeg build has.
    for (const char* codec : {"avc1", "mp4v"}) {
      if (writer_.open(path_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]), fps_, size))
        return;
    }
    throw std::runtime_error("OpenCV's VideoWriter cannot write '" + path_ + "' (FFmpeg backend, avc1 or mp4v)");
  }
  std::string path_;
  double fps_;
  cv::VideoWriter writer_;
};

int run(const Config& c) {
  const std::string& log = c.positional[0];
  const std::string& out = c.positional[1];
  const esm::video::RunIndex index = esm::video::index_log(log);
  const std::vector<esm::video::FrameSource> frames = esm::video::frame_sources(index, c.max_fps);
  if (index.read.end != esm::LogEnd::complete)
    std::fprintf(stderr, "esm-video: the log is %s at byte %lld (%s); the video holds the events before it\n",
                 std::string(esm::describe(index.read.end)).c_str(), static_cast<long long>(index.read.end_offset),
                 index.read.problem.c_str());
  if (frames.empty()) throw std::runtime_error("'" + log + "' has no IMAGE, FEATURES or CAMERA_POSE to make frames of");
  const double fps = frames.size() > 1 ? esm::video::frame_rate(frames) : 1.0;
  if (fps <= 0) throw std::runtime_error("the frames' utimes do not increase: no frame rate");
  const bool rendered = frames.front().image_seq < 0;
  std::fprintf(stderr, "esm-video: %zu frames (%s) at %.3f fps into %s\n", frames.size(),
               rendered ? "re-rendered from the poses" : "logged images", fps, out.c_str());
  for (const auto& [reason, count] : index.skipped) std::fprintf(stderr, "esm-video: skipped %ld: %s\n", count, reason.c_str());

  std::optional<esm::Scene> scene;
  std::optional<esm::Renderer> renderer;
  if (rendered) {
    scene = esm::load_scene(c.scene);
    renderer.emplace();
  }
  std::map<std::int64_t, const esm::video::FeatureFrame*> features_by_seq;
  for (const auto& f : index.features) features_by_seq.emplace(f.seq, &f);
  std::map<std::int64_t, const esm::video::FeatureFrame*> features_by_utime;
  for (const auto& f : index.features) features_by_utime.emplace(f.utime, &f);

  std::optional<esm::video::FramePainter> painter;
  VideoOut video(out, fps);
  std::size_t written = 0;
  bool still_written = c.still.empty();
  const auto emit = [&](const cv::Mat& camera, const esm::video::FrameSource& f, const esm::video::FeatureFrame* features) {
    if (!painter) painter.emplace(index, camera.cols);
    static const std::vector<esm::video::Corner> none;
    const cv::Mat frame = painter->paint(camera, features ? features->corners : none, f.log_us);
    video.write(frame);
    if (!still_written && static_cast<double>(f.utime - frames.front().utime) * 1e-6 >= c.still_at) {
      if (!cv::imwrite(c.still, frame)) throw std::runtime_error("cannot write '" + c.still + "'");
      still_written = true;
    }
    if (++written % 100 == 0) std::fprintf(stderr, "esm-video: %zu / %zu frames\n", written, frames.size());
  };

  if (rendered) {
    for (const auto& f : frames) {
      const auto it = features_by_utime.find(f.utime);
      emit(renderer->render(*scene, *f.pose), f, it == features_by_utime.end() ? nullptr : it->second);
    }
  } else {
    // The images the index kept, in order: the same events, matched by receive time and seq.
    std::size_t next = 0;
    esm::for_each_event(log, [&](const esm::LogEvent& e) {
      esm::image_t m;
      if (next == frames.size() || e.timestamp != frames[next].log_us || !esm::decode_as(e, m) ||
          m.seq != frames[next].image_seq)
        return;
      const auto it = features_by_seq.find(m.seq);
      emit(image_of(m), frames[next++], it == features_by_seq.end() ? nullptr : it->second);
    });
  }
  std::printf("wrote %s (%zu frames, %.3f fps)\n", out.c_str(), written, fps);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Config config;
  if (const auto exit = parse(argc, argv, config)) return *exit;
  return esm::run_main("esm-video", [&] { return run(config); });
}
