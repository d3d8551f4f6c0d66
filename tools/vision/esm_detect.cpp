// esm-detect: the vision pipeline on image files, a video or a camera; prints every tag it finds.

#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "esm/data_files.hpp"
#include "esm/flag_parser.hpp"
#include "esm/image_files_source.hpp"
#include "esm/video_capture_source.hpp"
#include "esm/vision_pipeline.hpp"

namespace {

struct Config {
  std::vector<std::string> images;
  std::string scene;
  std::string camera;
  double side = 0.2;
  std::string overlay;
  std::string video;
  int live = -1;
  esm::AprilTagOptions detector;
};

std::optional<int> parse(int argc, char** argv, Config& c) {
  esm::FlagParser flags(
      "esm-detect",
      "Detects AprilTags in images, a video or a live camera, and prints for each tag: id, corners (px),\n"
      "their depth, the tag pose and the reprojection error.\n"
      "Pixels: pixel centres at integer coordinates (OpenCV's convention). Pose: T_camera_tag as translation\n"
      "(m) and rotation vector (rad), tag frame x right, y down, z into the tag.\n"
      "Exit status: 0 if every frame was read, 1 if one could not be, 2 on a usage error.");
  flags.add_positional("IMAGE", "a file, a folder or a quoted glob (\"shots/*.png\")", c.images);
  flags.add("scene", "scene file: camera and tag sides; ids not in it are ignored (default: the default scene, "
            "unless --camera is given)", c.scene, "FILE");
  flags.add("camera", "OpenCV calibration YAML instead of a scene: every id is accepted, with --side", c.camera, "FILE");
  flags.add("side", "side of the black square, metres, with --camera", c.side, "M");
  flags.add("overlay", "draw the detections on the image; with several images, OUT-0000.png, ...", c.overlay, "OUT");
  flags.add("video", "read a video file", c.video, "FILE");
  flags.add("live", "read a live camera (cv::VideoCapture index; -1: none)", c.live, "INDEX");
  flags.add("family", "tag family", c.detector.family, "F");
  flags.add("decimate", "quad_decimate", c.detector.quad_decimate, "D");
  flags.add("sigma", "quad_sigma", c.detector.quad_sigma, "S");
  flags.add("min-margin", "minimum decision margin", c.detector.min_decision_margin, "M");
  flags.add("max-hamming", "bits corrected, 0-3", c.detector.max_hamming, "H");
  flags.add("threads", "detector threads", c.detector.nthreads, "N");
  if (const auto exit = flags.parse(argc, argv)) return exit;
  try {
    const int inputs = (c.images.empty() ? 0 : 1) + (c.video.empty() ? 0 : 1) + (c.live >= 0 ? 1 : 0);
    if (inputs == 0) throw std::invalid_argument("give images, --video FILE or --live INDEX");
    if (inputs > 1) throw std::invalid_argument("give images, --video or --live, not several");
    if (!c.scene.empty() && !c.camera.empty()) throw std::invalid_argument("give --scene or --camera, not both");
    if (!(c.side > 0.0)) throw std::invalid_argument("--side must be > 0");
    esm::validate(c.detector);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "esm-detect: %s\n(see esm-detect --help)\n", e.what());
    return 2;
  }
  return std::nullopt;
}

std::string overlay_path(const std::string& overlay, int index, bool several) {
  if (!several) return overlay;
  const std::filesystem::path p(overlay);
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "-%04d", index);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

void draw_overlay(const cv::Mat& grey, const esm::ImageFeatures& f, const std::string& path) {
  cv::Mat image;
  cv::cvtColor(grey, image, cv::COLOR_GRAY2BGR);
  // Sub-pixel drawing: coordinates scaled by 2^shift, with OpenCV's pixel centres at integers as ours.
  constexpr int shift = 4;
  constexpr double scale = 1 << shift;
  auto at = [](const Eigen::Vector2d& p) { return cv::Point(cvRound(p.x() * scale), cvRound(p.y() * scale)); };
  for (const esm::TagObservation& tag : f.tags) {
    std::vector<cv::Point> quad;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (int k = 0; k < 4; ++k) {
      const esm::FeaturePoint* c = f.find({tag.id, k});
      quad.push_back(at(c->pixel()));
      centre += c->pixel() / 4.0;
    }
    cv::polylines(image, quad, true, cv::Scalar(0, 200, 0), 1, cv::LINE_AA, shift);
    for (int k = 0; k < 4; ++k) {
      const esm::FeaturePoint* c = f.find({tag.id, k});
      cv::circle(image, at(c->pixel()), 3 << shift, cv::Scalar(0, 0, 255), 1, cv::LINE_AA, shift);
      cv::putText(image, std::to_string(k), cv::Point(cvRound(c->pixel().x()) + 4, cvRound(c->pixel().y()) - 4),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    }
    cv::putText(image, "id " + std::to_string(tag.id), cv::Point(cvRound(centre.x()) - 16, cvRound(centre.y()) + 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 80, 0), 2, cv::LINE_AA);
  }
  if (!cv::imwrite(path, image)) throw std::runtime_error("cannot write overlay '" + path + "'");
}

void print(const esm::ImageFeatures& f) {
  std::printf("%s: %zu tag%s\n", f.name.c_str(), f.tags.size(), f.tags.size() == 1 ? "" : "s");
  for (const esm::TagObservation& tag : f.tags) {
    const esm::Vector6d pose = esm::pose_to_vector(tag.T_camera_tag);
    std::printf("  tag %d  side %.4g m  reprojection %.3f px  margin %.1f  hamming %d\n", tag.id, tag.side,
                tag.reprojection_error_px, tag.decision_margin, tag.hamming);
    std::printf("    T_camera_tag  t = (%.4f, %.4f, %.4f) m  r = (%.4f, %.4f, %.4f) rad\n", pose(0), pose(1), pose(2),
                pose(3), pose(4), pose(5));
    for (int k = 0; k < 4; ++k) {
      const esm::FeaturePoint* c = f.find({tag.id, k});
      std::printf("    corner %d  (%8.3f, %8.3f) px  depth %.4f m\n", k, c->pixel().x(), c->pixel().y(), c->z);
    }
  }
  for (const std::string& note : f.notes) std::printf("  note: %s\n", note.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Config config;
  if (const auto exit = parse(argc, argv, config)) return *exit;
  try {
    std::unique_ptr<esm::VisionPipeline> pipeline;
    if (!config.camera.empty()) {
      esm::TagSizes sizes;
      sizes.any_id_side = config.side;
      pipeline = std::make_unique<esm::VisionPipeline>(esm::load_camera_calibration(config.camera), sizes,
                                                       config.detector);
    } else {
      pipeline = std::make_unique<esm::VisionPipeline>(
          esm::load_scene(config.scene.empty() ? esm::default_scene_path().string() : config.scene), config.detector);
    }
    std::unique_ptr<esm::ImageSource> source;
    bool several = true;
    if (!config.video.empty()) {
      source = std::make_unique<esm::VideoCaptureSource>(esm::VideoCaptureSource::video_file(config.video));
    } else if (config.live >= 0) {
      source = std::make_unique<esm::VideoCaptureSource>(esm::VideoCaptureSource::camera(config.live));
    } else {
      auto files = std::make_unique<esm::ImageFilesSource>(config.images);
      several = files->size() > 1;
      source = std::move(files);
    }
    int failed = 0;
    int index = 0;
    while (auto frame = source->next()) {
      const esm::ImageFeatures f = pipeline->process(*frame);
      if (!f.problem.empty()) {
        std::fprintf(stderr, "esm-detect: %s: %s\n", f.name.c_str(), f.problem.c_str());
        ++failed;
      } else {
        print(f);
        if (!config.overlay.empty()) draw_overlay(frame->grey, f, overlay_path(config.overlay, index, several));
      }
      std::fflush(stdout);
      ++index;
    }
    return failed > 0 ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "esm-detect: %s\n", e.what());
    return 1;
  }
}
