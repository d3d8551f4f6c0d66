// Detection cost against image size, tags in view and detector threads: raw apriltag_detector_detect
// against VisionPipeline::process on the same rendered frame, in one benchmark so that the two run
// side by side (docs/benchmarks.md, "Vision"). The goal is pipeline <= 1.05 x raw in every cell.
//
// The scenes are built from the default scene: its camera with the focal length scaled with the
// width (the same horizontal field of view) and the principal point at the image centre; its tag
// copied into a 1 x 1, 2 x 2 or 4 x 4 grid (ids 0 .. n - 1, 0.28 m apart), seen from 2.3 m, slightly
// tilted and rolled, so that every tag is in view at every size.

#include <benchmark/benchmark.h>

#include <apriltag/apriltag.h>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "esm/data_files.hpp"
#include "esm/renderer.hpp"
#include "esm/scene.hpp"
#include "esm/vision_pipeline.hpp"

namespace {

int height_for(int width) { return width == 1920 ? 1080 : width * 3 / 4; }

esm::Scene grid_scene(int width, int tags) {
  const esm::Scene base = esm::load_scene(esm::default_scene_path().string());
  esm::Scene scene;
  scene.camera = base.camera;
  esm::PinholeCamera& c = scene.camera.pinhole;
  const double scale = static_cast<double>(width) / c.width;
  c.fx *= scale;
  c.fy *= scale;
  c.width = width;
  c.height = height_for(width);
  c.cx = 0.5 * (c.width - 1);
  c.cy = 0.5 * (c.height - 1);
  const int per_row = static_cast<int>(std::lround(std::sqrt(tags)));
  constexpr double kPitch = 0.28;
  for (int i = 0; i < tags; ++i) {
    esm::Tag tag = base.tags.at(0);
    tag.id = i;
    tag.T_world_tag = Eigen::Isometry3d::Identity();
    tag.T_world_tag.translation() =
        Eigen::Vector3d((i % per_row - 0.5 * (per_row - 1)) * kPitch, (i / per_row - 0.5 * (per_row - 1)) * kPitch, 0);
    scene.tags.push_back(tag);
  }
  return scene;
}

struct Cell {
  esm::Scene scene;
  cv::Mat frame;
};

const Cell& cell(int width, int tags) {
  static std::map<std::pair<int, int>, Cell> cells;
  const auto key = std::make_pair(width, tags);
  if (auto it = cells.find(key); it != cells.end()) return it->second;
  Cell c{grid_scene(width, tags), {}};
  esm::Vector6d camera;
  camera << 0.01, -0.02, -2.3, 0.05, -0.04, 0.1;
  c.frame = esm::Renderer().render(c.scene, esm::pose_from_vector(camera));
  return cells.emplace(key, std::move(c)).first->second;
}

// Arguments: width, tags, detector threads, and 0 for raw detection or 1 for the pipeline.
void BM_Detect(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), tags = static_cast<int>(state.range(1));
  const Cell& c = cell(width, tags);
  esm::AprilTagOptions options;
  options.nthreads = static_cast<int>(state.range(2));
  if (state.range(3) == 0) {
    esm::AprilTagDetector wrapper(options);
    apriltag_detector_t* detector = wrapper.native_handle();
    image_u8_t image{c.frame.cols, c.frame.rows, static_cast<std::int32_t>(c.frame.step[0]), c.frame.data};
    for (auto _ : state) {
      zarray_t* found = apriltag_detector_detect(detector, &image);
      if (zarray_size(found) != tags) state.SkipWithError("not every tag was detected");
      apriltag_detections_destroy(found);
    }
  } else {
    esm::VisionPipeline pipeline(c.scene, options);
    const esm::Frame frame = esm::make_frame(c.frame, 0, "bench");
    for (auto _ : state) {
      esm::ImageFeatures features = pipeline.process(frame);
      if (features.corners.size() != 4u * static_cast<std::size_t>(tags)) state.SkipWithError("not every tag was found");
      benchmark::DoNotOptimize(features.corners.data());
    }
  }
  state.counters["megapixels"] = width * height_for(width) * 1e-6;
}

// What the pipeline adds to the detector, alone and without its noise: corner_features on the
// detections of the same frame (arguments: width, tags).
void BM_CornerFeatures(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), tags = static_cast<int>(state.range(1));
  const Cell& c = cell(width, tags);
  const std::vector<esm::TagDetection> detections = esm::AprilTagDetector().detect(c.frame);
  const esm::TagSizes sizes = esm::tag_sizes(c.scene, "tag36h11");
  for (auto _ : state) {
    esm::ImageFeatures features = esm::corner_features(detections, sizes, c.scene.camera);
    benchmark::DoNotOptimize(features.corners.data());
  }
  state.counters["megapixels"] = width * height_for(width) * 1e-6;  // every row of the CSV has it
}

}  // namespace

BENCHMARK(BM_CornerFeatures)
    ->ArgsProduct({{640, 1280, 1920}, {1, 4, 16}})
    ->ArgNames({"width", "tags"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Detect)
    ->ArgsProduct({{640, 1280, 1920}, {1, 4, 16}, {1, 2}, {0, 1}})
    ->ArgNames({"width", "tags", "threads", "pipeline"})
    ->MeasureProcessCPUTime()  // the detector's worker threads too
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
