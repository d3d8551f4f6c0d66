// Every image source hands out the same frames: grey, named, in order, with problems instead of
// exceptions.

#include <gtest/gtest.h>

#include <optional>
#include <utility>

#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "esm/image_files_source.hpp"
#include "esm/pushed_frame_source.hpp"
#include "esm/rendered_source.hpp"
#include "esm/video_capture_source.hpp"
#include "esm/vision_pipeline.hpp"
#include "vision_test_support.hpp"

namespace esm {
namespace {

TEST(ImageSources, FolderGivesItsImagesInNameOrder) {
  test::ScratchDir dir("esm_sources");
  const cv::Mat image(4, 6, CV_8UC1, cv::Scalar(9));
  cv::imwrite(dir / "b.png", image);
  cv::imwrite(dir / "a.pgm", image);
  std::ofstream(dir / "notes.txt") << "not an image";
  ImageFilesSource source({dir.path.string()});
  EXPECT_EQ(source.size(), 2u);
  const Frame a = *source.next();
  EXPECT_EQ(a.name, dir / "a.pgm");
  EXPECT_EQ(a.grey.type(), CV_8UC1);
  EXPECT_EQ(source.next()->name, dir / "b.png");
  EXPECT_FALSE(source.next());
}

TEST(ImageSources, GlobGivesTheMatchesAndReportsAPatternThatMatchesNothing) {
  test::ScratchDir dir("esm_sources");
  const cv::Mat image(4, 6, CV_8UC1, cv::Scalar(9));
  cv::imwrite(dir / "shot_1.png", image);
  cv::imwrite(dir / "shot_2.png", image);
  ImageFilesSource source({dir / "shot_*.png", dir / "none_*.png"});
  EXPECT_TRUE(source.next()->problem.empty());
  EXPECT_TRUE(source.next()->problem.empty());
  const Frame none = *source.next();
  EXPECT_NE(none.problem.find("no file matches"), std::string::npos) << none.problem;
  EXPECT_FALSE(source.next());
}

TEST(ImageSources, VideoFileFramesAreReadAndDetected) {
  test::ScratchDir dir("esm_sources");
  const Scene scene = test::default_scene();
  const std::string path = dir / "clip.avi";
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(640, 480), false);
  if (!writer.isOpened()) GTEST_SKIP() << "this OpenCV cannot write MJPG video";
  for (double d : {0.8, 1.0, 1.2}) writer.write(test::render(scene, test::facing_camera(d)));
  writer.release();
  VideoCaptureSource source = VideoCaptureSource::video_file(path);
  VisionPipeline pipeline(scene);
  int frames = 0;
  while (auto frame = source.next()) {
    const ImageFeatures f = pipeline.process(*frame);
    EXPECT_TRUE(f.problem.empty()) << f.problem;
    EXPECT_EQ(f.tags.size(), 1u) << frame->name;
    ++frames;
  }
  EXPECT_EQ(frames, 3);
}

TEST(ImageSources, MissingVideoOrCameraIsReportedOnceThenTheStreamEnds) {
  VideoCaptureSource video = VideoCaptureSource::video_file("/nonexistent/clip.avi");
  const auto first = video.next();
  ASSERT_TRUE(first);
  EXPECT_NE(first->problem.find("no such file"), std::string::npos) << first->problem;
  EXPECT_FALSE(video.next());
  VideoCaptureSource camera = VideoCaptureSource::camera(97);
  const auto c = camera.next();
  ASSERT_TRUE(c);
  EXPECT_NE(c->problem.find("camera 97"), std::string::npos) << c->problem;
  EXPECT_FALSE(camera.next());
}

TEST(ImageSources, RenderedSourceRendersEachPoseInOrderAndReportsRenderFailures) {
  const Scene scene = test::default_scene();
  std::vector<double> rendered_at;
  auto render = [&](const Eigen::Isometry3d& T) {
    if (T.translation().z() > 0) throw std::runtime_error("camera behind the wall");
    rendered_at.push_back(-T.translation().z());
    return test::render(scene, T);
  };
  RenderedSource source(render, {test::facing_camera(0.7), test::facing_camera(1.3), test::facing_camera(-1)},
                        20000);
  VisionPipeline pipeline(scene);
  const Frame first = *source.next();
  const Frame second = *source.next();
  EXPECT_EQ(first.utime, 0);
  EXPECT_EQ(second.utime, 20000);
  EXPECT_EQ((std::vector<double>{0.7, 1.3}), rendered_at);
  // Depth from the tag's pose is within 0.34 % on the accuracy views; 1 % here.
  EXPECT_NEAR(pipeline.process(first).corners[0].z, 0.7, 0.007);
  EXPECT_NEAR(pipeline.process(second).corners[0].z, 1.3, 0.013);
  const Frame failed = *source.next();
  EXPECT_NE(failed.problem.find("camera behind the wall"), std::string::npos);
  EXPECT_FALSE(source.next());
}

TEST(ImageSources, ALiveRenderedSourceWaitsForANewPoseAndStampsTheFrameWithIt) {
  const Scene scene = test::default_scene();
  std::optional<RenderedSource::StampedPose> pending;
  RenderedSource source([&](const Eigen::Isometry3d& T) { return test::render(scene, T); },
                        [&pending] { return std::exchange(pending, std::nullopt); });
  EXPECT_TRUE(source.live());
  EXPECT_FALSE(source.next());
  pending = RenderedSource::StampedPose{test::facing_camera(0.7), 123456};
  const std::optional<Frame> frame = source.next();
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->utime, 123456);
  EXPECT_FALSE(frame->grey.empty());
  EXPECT_FALSE(source.next());  // the same pose is not rendered twice
}

TEST(ImageSources, PushedSourceKeepsTheLatestFramesAndCountsTheDropped) {
  PushedFrameSource source(2);
  std::vector<std::uint8_t> bytes(6 * 4);
  for (std::int64_t t = 1; t <= 3; ++t) source.push({t, 6, 4, 6, PixelFormat::grey8, bytes, "frame"});
  EXPECT_EQ(source.dropped(), 1u);
  EXPECT_TRUE(source.live());
  EXPECT_EQ(source.next()->utime, 2);
  EXPECT_EQ(source.next()->utime, 3);
  EXPECT_FALSE(source.next());
}

TEST(ImageSources, BufferFramesHonourStrideAndChannelOrder) {
  const int width = 5, height = 3, stride = 16;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(stride * height), 0xEE);
  std::vector<std::uint8_t> bgr = rgb;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::uint8_t r = static_cast<std::uint8_t>(40 * u), g = static_cast<std::uint8_t>(60 * v), b = 200;
      std::uint8_t* p = &rgb[static_cast<std::size_t>(v * stride + 3 * u)];
      p[0] = r, p[1] = g, p[2] = b;
      std::uint8_t* q = &bgr[static_cast<std::size_t>(v * stride + 3 * u)];
      q[0] = b, q[1] = g, q[2] = r;
    }
  }
  const Frame from_rgb = frame_from_buffer({1, width, height, stride, PixelFormat::rgb8, rgb, "rgb"});
  const Frame from_bgr = frame_from_buffer({1, width, height, stride, PixelFormat::bgr8, bgr, "bgr"});
  ASSERT_TRUE(from_rgb.problem.empty()) << from_rgb.problem;
  ASSERT_EQ(from_rgb.grey.size(), cv::Size(width, height));
  EXPECT_EQ(cv::norm(from_rgb.grey, from_bgr.grey, cv::NORM_INF), 0.0);
  cv::Mat expected;
  cv::cvtColor(cv::Mat(height, width, CV_8UC3, bgr.data(), stride), expected, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(from_bgr.grey, expected, cv::NORM_INF), 0.0);
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(stride * height), 7);
  const Frame copied = frame_from_buffer({1, width, height, stride, PixelFormat::grey8, grey, "grey"});
  grey.assign(grey.size(), 0);
  EXPECT_EQ(copied.grey.at<std::uint8_t>(2, 4), 7) << "the frame must own its pixels";
}

}  // namespace
}  // namespace esm
