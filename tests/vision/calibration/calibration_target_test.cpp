// Targets: their files, their validation, and the printable drawing, which the detectors must find
// with every corner where the target file says it is.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "esm/calibration_target.hpp"
#include "esm/target_detection.hpp"
#include "esm/target_image.hpp"
#include "../vision_test_support.hpp"
#include "calibration_test_support.hpp"

namespace esm {
namespace {

std::string write(const test::ScratchDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

using test::error_of;

TEST(CalibrationTarget, TargetFilesRoundTripBothKinds) {
  const test::ScratchDir dir("calib_target");
  const AprilGrid grid = make_aprilgrid(3, 4, 0.04, 0.012, 5);
  write_target_file(dir / "grid.yaml", grid);
  const AprilGrid back = std::get<AprilGrid>(load_target_file(dir / "grid.yaml"));
  ASSERT_EQ(back.tags.size(), 12u);
  EXPECT_EQ(back.tags[0].id, 5);
  EXPECT_EQ(back.tags[11].id, 16);
  EXPECT_DOUBLE_EQ(back.tags[11].x, 3 * 0.052);
  EXPECT_DOUBLE_EQ(back.tags[11].y, 2 * 0.052);
  EXPECT_DOUBLE_EQ(back.tags[11].side, 0.04);
  write_target_file(dir / "board.yaml", Chessboard{9, 6, 0.025});
  const Chessboard board = std::get<Chessboard>(load_target_file(dir / "board.yaml"));
  EXPECT_EQ(board.cols, 9);
  EXPECT_EQ(board.rows, 6);
  EXPECT_DOUBLE_EQ(board.square, 0.025);
}

TEST(CalibrationTarget, NegativeSizesInATargetFileAreRefusedNamingTheField) {
  const test::ScratchDir dir("calib_target_bad");
  const std::string grid = write(dir, "grid.yaml",
                                 "%YAML:1.0\ntarget: aprilgrid\ntags:\n  - { id: 0, side: 0.03, x: 0, y: 0 }\n"
                                 "  - { id: 1, side: -0.03, x: 0.05, y: 0 }\n");
  EXPECT_NE(error_of([&] { load_target_file(grid); }).find("tags[1] (id 1): side must be > 0"), std::string::npos)
      << error_of([&] { load_target_file(grid); });
  const std::string board = write(dir, "board.yaml", "%YAML:1.0\ntarget: chessboard\ncols: 9\nrows: 6\nsquare: -0.025\n");
  EXPECT_NE(error_of([&] { load_target_file(board); }).find("square must be > 0"), std::string::npos);
}

TEST(CalibrationTarget, AnIdTheFamilyDoesNotHaveIsRefused) {
  const test::ScratchDir dir("calib_target_id");
  const std::string grid = write(dir, "grid.yaml",
                                 "%YAML:1.0\ntarget: aprilgrid\nfamily: tag36h11\ntags:\n  - { id: 587, side: 0.03, x: 0, y: 0 }\n");
  const std::string message = error_of([&] { load_target_file(grid); });
  EXPECT_NE(message.find("unknown tag id, tag36h11 has ids 0-586"), std::string::npos) << message;
}

TEST(CalibrationTarget, DuplicateAndOverlappingTagsAreRefused) {
  AprilGrid grid;
  grid.tags = {{0, 0.03, 0, 0}, {0, 0.03, 0.1, 0}};
  EXPECT_NE(error_of([&] { validate(grid); }).find("id listed twice"), std::string::npos);
  // 0.03 m black squares have 0.0375 m bitmaps: centres 0.035 m apart overlap.
  grid.tags = {{0, 0.03, 0, 0}, {1, 0.03, 0.035, 0}};
  EXPECT_NE(error_of([&] { validate(grid); }).find("overlap"), std::string::npos);
  grid.tags = {{0, 0.03, 0, 0}, {1, 0.03, 0.0375, 0}};
  EXPECT_NO_THROW(validate(grid));
}

TEST(CalibrationTarget, MissingKindOrFileIsRefusedWithTheFileName) {
  const test::ScratchDir dir("calib_target_kind");
  const std::string none = dir / "absent.yaml";
  EXPECT_NE(error_of([&] { load_target_file(none); }).find("absent.yaml': no such file"), std::string::npos);
  const std::string kindless = write(dir, "kindless.yaml", "%YAML:1.0\ncols: 9\n");
  EXPECT_NE(error_of([&] { load_target_file(kindless); }).find("missing 'target"), std::string::npos);
}

// Drawn at 1000 px/m (a 25 mm square is 25 px), both chessboard detectors find every inner corner
// where the drawing put it: target (x, y) at pixel (x - x_min) 1000 - 0.5, pixel centres at integers.
TEST(CalibrationTarget, DrawnChessboardIsFoundWithEveryCornerInPlace) {
  const Chessboard board{9, 6, 0.025};
  const TargetDrawing drawing = draw_target(board, 0.02);
  const double ppm = 1000.0;
  const cv::Mat image = target_image(drawing, ppm);
  for (ChessboardDetector kind : {ChessboardDetector::classic, ChessboardDetector::sector_based}) {
    TargetDetectionOptions options;
    options.chessboard = kind;
    TargetDetector detector(board, options);
    const TargetView view = detector.detect(image, "drawn");
    ASSERT_TRUE(view.usable()) << view.problem;
    ASSERT_EQ(view.image_points.size(), 54u);
    double worst = 0.0;
    for (std::size_t i = 0; i < 54; ++i) {
      const cv::Point2f expected((view.object_points[i].x - drawing.x_min) * ppm - 0.5,
                                 (view.object_points[i].y - drawing.y_min) * ppm - 0.5);
      worst = std::max(worst, static_cast<double>(cv::norm(view.image_points[i] - expected)));
    }
    EXPECT_LT(worst, 0.1) << (kind == ChessboardDetector::classic ? "classic" : "sector based");
  }
}

// Turned half-way round, the board's first corner is still the one by its black corner square: the
// target frame does not flip with the view (it matters for hand-eye, where the frame must stay put).
TEST(CalibrationTarget, ChessboardTurnedHalfWayRoundKeepsItsTargetFrame) {
  const Chessboard board{9, 6, 0.025};
  const TargetDrawing drawing = draw_target(board, 0.02);
  const double ppm = 1000.0;
  cv::Mat turned;
  cv::rotate(target_image(drawing, ppm), turned, cv::ROTATE_180);
  for (ChessboardDetector kind : {ChessboardDetector::classic, ChessboardDetector::sector_based}) {
    TargetDetectionOptions options;
    options.chessboard = kind;
    TargetDetector detector(board, options);
    const TargetView view = detector.detect(turned, "turned");
    ASSERT_TRUE(view.usable()) << view.problem;
    const cv::Point2f first((board.square * 0 - drawing.x_min) * ppm - 0.5, (0 - drawing.y_min) * ppm - 0.5);
    const cv::Point2f expected(turned.cols - 1 - first.x, turned.rows - 1 - first.y);
    EXPECT_LT(cv::norm(view.image_points[0] - expected), 0.1)
        << (kind == ChessboardDetector::classic ? "classic" : "sector based");
  }
}

TEST(CalibrationTarget, DrawnAprilGridIsDetectedTagByTag) {
  // At 2000 px/m every edge falls on a pixel boundary: 8 px cells, 80 px from tag to tag.
  const AprilGrid grid = make_aprilgrid(3, 4, 0.032, 0.008);
  const TargetDrawing drawing = draw_target(grid);
  const double ppm = 2000.0;
  TargetDetector detector(grid);
  const TargetView view = detector.detect(target_image(drawing, ppm), "drawn");
  ASSERT_TRUE(view.usable()) << view.problem;
  EXPECT_EQ(view.tag_ids.size(), 12u);
  double worst = 0.0;
  for (std::size_t i = 0; i < view.image_points.size(); ++i) {
    const cv::Point2f expected((view.object_points[i].x - drawing.x_min) * ppm - 0.5,
                               (view.object_points[i].y - drawing.y_min) * ppm - 0.5);
    worst = std::max(worst, static_cast<double>(cv::norm(view.image_points[i] - expected)));
  }
  EXPECT_LT(worst, 0.5);
}

TEST(CalibrationTarget, GridTagsNotInTheFileAreIgnoredWithANote) {
  const AprilGrid printed = make_aprilgrid(2, 3, 0.03, 0.009);
  AprilGrid known = printed;
  known.tags.erase(known.tags.begin());  // tag 0 is printed but not in the file
  TargetDetector detector(known);
  const TargetView view = detector.detect(target_image(draw_target(printed), 2000.0), "drawn");
  EXPECT_EQ(view.tag_ids.size(), 5u);
  ASSERT_FALSE(view.notes.empty());
  EXPECT_NE(view.notes[0].find("tag id 0 is not in the grid"), std::string::npos);
}

// AprilTag 3.3 crashes on 2 x 2 images: such an image is a view with a problem, not a crash.
TEST(CalibrationTarget, TinyAndEmptyImagesAreViewsWithAProblem) {
  TargetDetector detector(make_aprilgrid(2, 2, 0.03, 0.009));
  EXPECT_EQ(detector.detect(cv::Mat(2, 2, CV_8UC1, cv::Scalar(0)), "tiny").problem,
            "image of 2x2 pixels: outside 16-16384 on a side");
  EXPECT_EQ(detector.detect(cv::Mat(), "none").problem, "empty or unreadable image");
  EXPECT_FALSE(detector.detect(cv::Mat(40, 40, CV_16SC3, cv::Scalar(0)), "odd type").usable());
}

TEST(CalibrationTarget, PdfPageHasTheTargetsTrueSize) {
  const test::ScratchDir dir("calib_pdf");
  const TargetDrawing drawing = draw_target(Chessboard{9, 6, 0.025}, 0.01);
  write_target_pdf(dir / "board.pdf", drawing);
  std::ifstream in(dir / "board.pdf");
  std::stringstream text;
  text << in.rdbuf();
  std::smatch m;
  const std::string pdf = text.str();
  ASSERT_TRUE(std::regex_search(pdf, m, std::regex(R"(/MediaBox \[0 0 ([0-9.]+) ([0-9.]+)\])")));
  // 10 x 7 squares of 25 mm plus 10 mm margins: 270 mm x 195 mm, in points of 1/72 inch.
  EXPECT_NEAR(std::stod(m[1]), 0.270 / 0.0254 * 72.0, 1e-3);
  EXPECT_NEAR(std::stod(m[2]), 0.195 / 0.0254 * 72.0, 1e-3);
  // 35 black squares, each one "re f".
  const std::regex fill(" re f");
  EXPECT_EQ(std::distance(std::sregex_iterator(pdf.begin(), pdf.end(), fill), std::sregex_iterator()), 35);
  EXPECT_EQ(pdf.substr(0, 8), "%PDF-1.4");
}

}  // namespace
}  // namespace esm
