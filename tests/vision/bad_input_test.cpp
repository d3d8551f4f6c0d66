// Bad input gets a clear message, and the pipeline carries on with the next frame.

#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "esm/image_files_source.hpp"
#include "esm/pushed_frame_source.hpp"
#include "esm/vision_pipeline.hpp"
#include "vision_test_support.hpp"

namespace esm {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool any_contains(const std::vector<std::string>& notes, const std::string& part) {
  for (const auto& n : notes) {
    if (contains(n, part)) return true;
  }
  return false;
}

void expect_same_corners(const ImageFeatures& a, const ImageFeatures& b, double tolerance_px) {
  ASSERT_EQ(a.corners.size(), b.corners.size());
  for (std::size_t i = 0; i < a.corners.size(); ++i) {
    EXPECT_EQ(a.corners[i].key, b.corners[i].key);
    EXPECT_LT((a.corners[i].pixel() - b.corners[i].pixel()).norm(), tolerance_px);
  }
}

class BadInput : public ::testing::Test {
 protected:
  Scene scene = test::default_scene();
  VisionPipeline pipeline{scene};
  cv::Mat grey = test::render(scene);
  ImageFeatures reference = pipeline.process(make_frame(grey, 0, "reference"));
};

TEST_F(BadInput, MissingFileIsReportedAndTheNextFileIsStillRead) {
  test::ScratchDir dir("esm_bad_input");
  cv::imwrite(dir / "tag.png", grey);
  ImageFilesSource source({dir / "absent.png", dir / "tag.png"});
  const ImageFeatures missing = pipeline.process(*source.next());
  EXPECT_TRUE(contains(missing.problem, "no such file")) << missing.problem;
  EXPECT_TRUE(missing.corners.empty());
  const ImageFeatures next = pipeline.process(*source.next());
  EXPECT_TRUE(next.problem.empty());
  expect_same_corners(next, reference, 1e-9);
  EXPECT_FALSE(source.next());
}

TEST_F(BadInput, UnreadableFileIsReported) {
  test::ScratchDir dir("esm_bad_input");
  std::ofstream(dir / "broken.png") << "this is not a PNG";
  ImageFilesSource source({dir / "broken.png"});
  const ImageFeatures f = pipeline.process(*source.next());
  EXPECT_TRUE(contains(f.problem, "not a readable image")) << f.problem;
}

TEST_F(BadInput, EmptyImageIsReportedNotThrown) {
  EXPECT_EQ(pipeline.process(make_frame(cv::Mat(), 0, "empty")).problem, "empty image");
  Frame by_hand;
  EXPECT_EQ(pipeline.process(by_hand).problem, "empty image");
  expect_same_corners(pipeline.process(make_frame(grey, 0, "after")), reference, 1e-9);
}

TEST_F(BadInput, ImagesTooSmallOrTooLargeForTheDetectorAreRefusedNotCrashed) {
  for (const auto& [cols, rows] : {std::pair{1, 1}, std::pair{2, 2}, std::pair{300000, 2}, std::pair{2, 3}}) {
    const ImageFeatures f = pipeline.process(make_frame(cv::Mat(rows, cols, CV_8UC1, cv::Scalar(128)), 0, "tiny"));
    EXPECT_TRUE(contains(f.problem, "outside the 3..16384 px")) << cols << "x" << rows << ": " << f.problem;
    EXPECT_TRUE(f.corners.empty());
  }
  expect_same_corners(pipeline.process(make_frame(grey, 0, "after")), reference, 1e-9);
}

TEST_F(BadInput, ColourImageIsConvertedAndDetectedAsItsGrey) {
  cv::Mat colour;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  const ImageFeatures f = pipeline.process(make_frame(colour, 0, "colour"));
  EXPECT_TRUE(any_contains(f.notes, "colour")) << "no note of the conversion";
  expect_same_corners(f, reference, 1e-9);
  Frame by_hand;
  by_hand.grey = colour;
  expect_same_corners(pipeline.process(by_hand), reference, 1e-9);
}

TEST_F(BadInput, SixteenBitImageIsScaledToEightBitsAndDetectedAlike) {
  cv::Mat full_range, twelve_bit;
  grey.convertTo(full_range, CV_16U, 257.0);
  grey.convertTo(twelve_bit, CV_16U, 16.0);
  const ImageFeatures full = pipeline.process(make_frame(full_range, 0, "16-bit"));
  EXPECT_TRUE(any_contains(full.notes, "16-bit")) << "no note of the conversion";
  expect_same_corners(full, reference, 1e-9);
  const ImageFeatures twelve = pipeline.process(make_frame(twelve_bit, 0, "12-bit in 16"));
  EXPECT_TRUE(any_contains(twelve.notes, "12 bits"));
  expect_same_corners(twelve, reference, 0.05);
}

TEST_F(BadInput, UnsupportedPixelTypeIsReported) {
  cv::Mat floating;
  grey.convertTo(floating, CV_32F);
  EXPECT_TRUE(contains(pipeline.process(make_frame(floating, 0, "float")).problem, "32-bit float"));
}

TEST_F(BadInput, TagIdNotInTheSceneIsIgnoredAndCounted) {
  Scene other = scene;
  other.tags[0].id = 5;
  const ImageFeatures f = pipeline.process(make_frame(test::render(other), 0, "id 5"));
  EXPECT_TRUE(f.problem.empty());
  EXPECT_EQ(f.unknown_ids, 1);
  EXPECT_TRUE(f.tags.empty());
  EXPECT_TRUE(f.corners.empty());
  EXPECT_TRUE(any_contains(f.notes, "tag id 5 is not in the scene"));
}

TEST_F(BadInput, SameIdTwiceDropsBothAndCountsThem) {
  Scene twice;
  twice.camera = scene.camera;
  auto tag_at = [](int id, double x) {
    Tag t{"tag36h11", id, 0.08, Eigen::Isometry3d::Identity()};
    t.T_world_tag.translation().x() = x;
    return t;
  };
  twice.tags = {tag_at(0, -0.2), tag_at(0, 0.0), tag_at(1, 0.2)};
  Scene table = twice;
  table.tags.erase(table.tags.begin());
  VisionPipeline two_ids(table);
  const ImageFeatures f = two_ids.process(make_frame(test::render(twice), 0, "twice"));
  EXPECT_EQ(f.duplicate_ids, 2);
  ASSERT_EQ(f.tags.size(), 1u);
  EXPECT_EQ(f.tags[0].id, 1);
  EXPECT_EQ(f.corners.size(), 4u);
  EXPECT_TRUE(any_contains(f.notes, "tag id 0 seen 2 times"));
}

TEST_F(BadInput, NoTagGivesAnEmptyFeatureSetNotAnError) {
  const ImageFeatures f = pipeline.process(make_frame(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)), 0, "blank"));
  EXPECT_TRUE(f.problem.empty());
  EXPECT_TRUE(f.notes.empty());
  EXPECT_TRUE(f.tags.empty());
  EXPECT_TRUE(f.corners.empty());
  EXPECT_EQ(f.unknown_ids + f.duplicate_ids, 0);
}

TEST_F(BadInput, RawBufferThatDisagreesWithItsSizesIsReported) {
  std::vector<std::uint8_t> bytes(100);
  RawFrame raw{0, 20, 10, 20, PixelFormat::grey8, bytes, "short"};
  EXPECT_TRUE(contains(frame_from_buffer(raw).problem, "200 needed"));
  raw.stride = 10;
  EXPECT_TRUE(contains(frame_from_buffer(raw).problem, "stride"));
  raw.width = 0;
  EXPECT_TRUE(contains(frame_from_buffer(raw).problem, "empty"));
}

}  // namespace
}  // namespace esm
