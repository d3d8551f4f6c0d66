// The vision stage's costs at 640x480 on the default scene: the render, and the pipeline against raw
// apriltag_detector_detect on the same frames (the budget: at most 1.05x, i.e. features, undistortion
// and pose cheap next to detection; detection_scaling.cpp takes it to more pixels and tags).
// BM_Render's name says its pixel filter and samples; the others' argument is quad_decimate.

#include <benchmark/benchmark.h>

#include <apriltag/apriltag.h>

#include <memory>
#include <vector>

#include "esm/data_files.hpp"
#include "esm/renderer.hpp"
#include "esm/scene.hpp"
#include "esm/vision_pipeline.hpp"

namespace {

const esm::Scene& scene() {
  static const esm::Scene s = esm::load_scene(esm::default_scene_path().string());
  return s;
}

// Camera poses a servoing run meets: 0.6-1.5 m, tilted and rolled.
std::vector<Eigen::Isometry3d> poses() {
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < 8; ++i) {
    esm::Vector6d v;
    v << 0.02 * (i % 3 - 1), 0.015 * (i % 2), -(0.6 + 0.12 * i), 0.04 * (i % 4) - 0.06, 0.05 * (i % 3) - 0.05, 0.4 * i;
    out.push_back(esm::pose_from_vector(v));
  }
  return out;
}

const std::vector<cv::Mat>& frames() {
  static const std::vector<cv::Mat> images = [] {
    esm::Renderer renderer;
    std::vector<cv::Mat> out;
    for (const auto& T : poses()) out.push_back(renderer.render(scene(), T));
    return out;
  }();
  return images;
}

esm::AprilTagOptions options(const benchmark::State& state) {
  esm::AprilTagOptions o;
  o.quad_decimate = static_cast<float>(state.range(0));
  return o;
}

void BM_Render(benchmark::State& state, esm::RenderOptions o) {
  esm::Renderer renderer(o);
  const auto T = poses();
  renderer.render(scene(), T[0]);  // textures and shaders are made on the first frame
  std::size_t i = 0;
  for (auto _ : state) {
    cv::Mat image = renderer.render(scene(), T[i++ % T.size()]);
    benchmark::DoNotOptimize(image.data);
  }
}

void BM_RawDetect(benchmark::State& state) {
  esm::AprilTagDetector wrapper(options(state));
  apriltag_detector_t* detector = wrapper.native_handle();
  std::size_t i = 0;
  for (auto _ : state) {
    const cv::Mat& f = frames()[i++ % frames().size()];
    image_u8_t image{f.cols, f.rows, static_cast<std::int32_t>(f.step[0]), f.data};
    zarray_t* found = apriltag_detector_detect(detector, &image);
    benchmark::DoNotOptimize(found);
    apriltag_detections_destroy(found);
  }
}

void BM_Pipeline(benchmark::State& state) {
  esm::VisionPipeline pipeline(scene(), options(state));
  std::vector<esm::Frame> input;
  for (const cv::Mat& f : frames()) input.push_back(esm::make_frame(f, 0, "bench"));
  std::size_t i = 0;
  for (auto _ : state) {
    esm::ImageFeatures features = pipeline.process(input[i++ % input.size()]);
    if (features.corners.size() != 4) state.SkipWithError("the tag was not found");
    benchmark::DoNotOptimize(features.corners.data());
  }
}

// What the pipeline adds to detection: undistortion, pose, depth, bookkeeping.
void BM_FeaturesOnly(benchmark::State& state) {
  esm::AprilTagDetector detector(options(state));
  std::vector<std::vector<esm::TagDetection>> detections;
  for (const cv::Mat& f : frames()) detections.push_back(detector.detect(f));
  const esm::TagSizes sizes = esm::tag_sizes(scene(), "tag36h11");
  std::size_t i = 0;
  for (auto _ : state) {
    esm::ImageFeatures features = esm::corner_features(detections[i++ % detections.size()], sizes, scene().camera);
    benchmark::DoNotOptimize(features.corners.data());
  }
}

esm::RenderOptions render_options(esm::PixelFilter filter, int k) {
  esm::RenderOptions o;
  o.filter = filter;
  o.supersampling = k;
  return o;
}

}  // namespace

// llvmpipe rasterises on worker threads: the CPU column is the whole process's.
#define ESM_RENDER_BENCHMARK(name, options) \
  BENCHMARK_CAPTURE(BM_Render, name, options)->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMillisecond)

// The default; the plain render (one point sample per pixel); the reference (16 point samples).
using esm::PixelFilter;
ESM_RENDER_BENCHMARK(area_1x1, render_options(PixelFilter::area, 1));
ESM_RENDER_BENCHMARK(point_1x1, render_options(PixelFilter::point, 1));
ESM_RENDER_BENCHMARK(point_4x4, render_options(PixelFilter::point, 4));

BENCHMARK(BM_RawDetect)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pipeline)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FeaturesOnly)->Arg(1)->Unit(benchmark::kMicrosecond);
