#pragma once
// What a log says about one run, read in one pass and small enough to hold: every message except the
// images' pixels. esm-video draws its frames from it (the images are streamed in a second pass).
//
// Times: `log_us` is the logger's receive timestamp of an event (one clock for every channel, so it
// lines channels up); `utime` is the sender's own stamp (used only against the same sender's stamps,
// e.g. to measure the camera's frame rate).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "esm/log_reader.hpp"

namespace esm::video {

struct Corner {
  int tag_id = 0;
  int corner = 0;
  double u = 0.0;  // px
  double v = 0.0;  // px
};

struct FeatureFrame {
  std::int64_t log_us = 0;
  std::int64_t utime = 0;
  std::int64_t seq = 0;
  std::vector<Corner> corners;
};

struct PoseSample {
  std::int64_t log_us = 0;
  std::int64_t utime = 0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};

struct StatusSample {
  std::int64_t log_us = 0;
  double error_px_max = 0.0;
  double error_px_rms = 0.0;
  int state = 0;
};

// A frame of the video: a logged image (by its seq) or a pose to render.
struct FrameSource {
  std::int64_t log_us = 0;
  std::int64_t utime = 0;  // the camera's stamp, for the frame rate
  std::int64_t image_seq = -1;             // >= 0: the IMAGE with this seq
  std::optional<Eigen::Isometry3d> pose;   // else: render the scene from here
};

// Why a logged image cannot be a frame, or nullptr when it can: a pixel format other than GRAY8,
// RGB8 and BGR8, a non-positive size, a stride shorter than a row, or rows that overrun the data.
struct ImageHeader {
  int width = 0, height = 0, stride = 0, pixel_format = 0;
  long data_size = 0;
};
const char* image_problem(const ImageHeader& image);

struct RunIndex {
  std::vector<FeatureFrame> features;      // in log order
  std::vector<PoseSample> poses;
  std::vector<StatusSample> statuses;
  std::vector<Corner> desired;             // from the first CONTROLLER_CONFIG
  std::string law;
  std::vector<FrameSource> images;         // each usable IMAGE's seq and times, in log order (all of
                                           // the first one's size: a video has one size)
  std::map<std::string, long> skipped;     // reason -> count: messages that could not be used
  LogSummary read;                         // how the log ended: complete, cut short or damaged
};

// Reads the log once, up to its first damage (run.read says where). Throws std::runtime_error if it
// cannot be opened.
RunIndex index_log(const std::string& path);

// One frame per logged image; with none, one per FEATURES rendered at the pose it was taken from
// (vision stamps a rendered image with its pose's utime); with no features either, the poses, at most
// max_fps of them per second of the sender's time.
std::vector<FrameSource> frame_sources(const RunIndex& run, double max_fps);

// Frames per second of the camera: (n - 1) / (last utime - first utime); 0 below two frames.
double frame_rate(const std::vector<FrameSource>& frames);

}  // namespace esm::video
