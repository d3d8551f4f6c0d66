// What the controller accepts as a new image, a usable point and a desired-features file: a stuck,
// replaying or hostile publisher and a corrupt file get a named refusal, never motion.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "esm/desired_features.hpp"
#include "esm/feature_frame.hpp"
#include "esm/feature_point.hpp"

namespace esm {
namespace {

using Verdict = NewFrameFilter::Verdict;

TEST(NewFrameFilter, TheSameImageSentAgainIsNotNew) {
  NewFrameFilter filter;
  EXPECT_EQ(filter.check(0, 5, 1000), Verdict::accepted);
  EXPECT_EQ(filter.check(0, 5, 1000), Verdict::repeated);
  EXPECT_EQ(filter.check(0, 5, 1000), Verdict::repeated);
  EXPECT_EQ(filter.refused(), 2);
}

TEST(NewFrameFilter, AnOlderOrReorderedImageIsNotNew) {
  NewFrameFilter filter;
  EXPECT_EQ(filter.check(0, 10, 2000), Verdict::accepted);
  EXPECT_EQ(filter.check(0, 9, 1900), Verdict::older);   // reordered
  EXPECT_EQ(filter.check(0, 11, 2000), Verdict::older);  // a new seq with the same exposure time
  EXPECT_EQ(filter.check(0, 11, 2100), Verdict::accepted);
}

TEST(NewFrameFilter, ASenderThatRestartsFromSeqZeroWithLaterTimesIsFollowed) {
  NewFrameFilter filter;
  EXPECT_EQ(filter.check(0, 500, 9000), Verdict::accepted);
  EXPECT_EQ(filter.check(0, 0, 9500), Verdict::accepted);
}

TEST(NewFrameFilter, AnotherCamerasFramesAreRefused) {
  NewFrameFilter filter(2);
  EXPECT_EQ(filter.check(0, 1, 100), Verdict::other_camera);
  EXPECT_EQ(filter.check(2, 1, 100), Verdict::accepted);
}

FeaturePoint point(double z) { return {{1, 2}, 320.0, 240.0, 0.01, -0.02, z}; }

TEST(CheckPoint, PointsNoCameraCouldSeeAreOutOfRange) {
  EXPECT_EQ(check_point(point(1.0)), PointProblem::none);
  EXPECT_EQ(check_point(point(1e-300)), PointProblem::out_of_range);
  EXPECT_EQ(check_point(point(1e4)), PointProblem::out_of_range);
  FeaturePoint far = point(1.0);
  far.x = 1e200;
  EXPECT_EQ(check_point(far), PointProblem::out_of_range);
  FeaturePoint outside = point(1.0);
  outside.u = 640.0 * 1e7;
  EXPECT_EQ(check_point(outside), PointProblem::out_of_range);
  EXPECT_EQ(check_point(point(0.0)), PointProblem::non_positive_depth);
  EXPECT_EQ(check_point(point(std::numeric_limits<double>::quiet_NaN())), PointProblem::non_finite);
  FeaturePoint corner = point(1.0);
  corner.key.corner = 4;
  EXPECT_EQ(check_point(corner), PointProblem::bad_corner);
}

class DesiredFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    std::ofstream(path_) << text;
    return path_.string();
  }
  std::string refusal(const std::string& text) {
    try {
      load_desired_features(write(text));
      return "";
    } catch (const std::exception& e) {
      return e.what();
    }
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::filesystem::path path_ = std::filesystem::temp_directory_path() / ("desired_" + std::to_string(::getpid()));
};

const char* kGood =
    "0 0 1 2 -0.1 0.1 1\n0 1 3 2 0.1 0.1 1\n0 2 3 4 0.1 -0.1 1\n0 3 1 4 -0.1 -0.1 1\n";

TEST_F(DesiredFile, AWellFormedFileLoadsEveryPoint) {
  EXPECT_EQ(load_desired_features(write(std::string("# comment\n") + kGood)).size(), 4u);
}

TEST_F(DesiredFile, EveryBadLineIsRefusedWithItsLineAndWhy) {
  EXPECT_NE(refusal(std::string(kGood) + "l 0 1 2 0.1 0.1 1\n").find(":5: the tag_id 'l' is not an integer"),
            std::string::npos);
  EXPECT_NE(refusal(std::string(kGood) + "1,5 0 1 2 0.1 0.1 1\n").find(":5: the tag_id '1,5'"), std::string::npos);
  EXPECT_NE(refusal(std::string(kGood) + "1 0 1 2 0.1 0.1 1 extra\n").find(":5: expected"), std::string::npos);
  EXPECT_NE(refusal(std::string(kGood) + "1 0 1 2 nan 0.1 1\n").find(":5: a non-finite"), std::string::npos);
  EXPECT_NE(refusal(std::string(kGood) + "1 0 1 2 0.1 0.1 1e-300\n").find(":5: a depth outside"), std::string::npos);
}

}  // namespace
}  // namespace esm
