// The calibration tools as a user runs them: their refusals, exit statuses, and that a refused run
// writes nothing.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../../vision/vision_test_support.hpp"

namespace esm {
namespace {

struct Outcome {
  int status = -1;
  std::string output;  // stdout and stderr
};

Outcome run(const std::string& binary, const std::string& arguments) {
  const std::string command = std::string(ESM_BIN_DIR) + "/" + binary + " " + arguments + " 2>&1";
  Outcome outcome;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) outcome.output += buffer;
  const int status = pclose(pipe);
  outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

TEST(CalibrationTools, EveryToolHasHelp) {
  EXPECT_EQ(run("esm-calibrate", "--help").status, 0);
  EXPECT_EQ(run("esm-calibration-target", "--help").status, 0);
  EXPECT_EQ(run("esm-handeye", "--help").status, 0);
  EXPECT_EQ(run("esm-handeye", "solve --help").status, 0);
  EXPECT_EQ(run("esm-handeye", "collect --help").status, 0);
}

TEST(CalibrationTools, ImagesWithoutTheTargetWriteNothingAndExitOne) {
  const test::ScratchDir dir("calib_tool_blank");
  for (int i = 0; i < 3; ++i) {
    cv::imwrite(dir / ("blank" + std::to_string(i) + ".png"), cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  }
  const Outcome o = run("esm-calibrate", dir.path.string() + " --chessboard 9x6 --square 0.025 --out " + (dir / "camera.yaml"));
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("no target found in any of the 3 images"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("nothing written"), std::string::npos) << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "camera.yaml"));
}

TEST(CalibrationTools, ABadTargetFileOrChessboardIsAUsageError) {
  const test::ScratchDir dir("calib_tool_target");
  std::ofstream(dir / "grid.yaml") << "%YAML:1.0\ntarget: aprilgrid\ntags:\n  - { id: 9999, side: 0.03, x: 0, y: 0 }\n";
  Outcome o = run("esm-calibrate", "x.png --target " + (dir / "grid.yaml") + " --out " + (dir / "camera.yaml"));
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_NE(o.output.find("unknown tag id, tag36h11 has ids 0-586"), std::string::npos) << o.output;
  o = run("esm-calibrate", "x.png --chessboard 9by6 --square 0.025 --out " + (dir / "camera.yaml"));
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_NE(o.output.find("COLSxROWS"), std::string::npos) << o.output;
  o = run("esm-calibration-target", "--kind aprilgrid --side -0.03 --png " + (dir / "grid.png"));
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "grid.png"));
}

TEST(CalibrationTools, TargetWriterWritesThePrintAtItsTrueSizeAndTheTargetFile) {
  const test::ScratchDir dir("calib_tool_writer");
  const Outcome o = run("esm-calibration-target", "--kind chessboard --cols 9 --rows 6 --square 0.02 --dpi 100 --target-out " +
                                                      (dir / "board.yaml") + " --png " + (dir / "board.png") +
                                                      " --pdf " + (dir / "board.pdf"));
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "board.pdf"));
  // 10 x 7 squares of 20 mm plus 10 mm margins at 100 dpi: 220 mm x 160 mm = 867 x 630 px.
  const cv::Mat png = cv::imread(dir / "board.png", cv::IMREAD_GRAYSCALE);
  EXPECT_EQ(png.cols, 867);
  EXPECT_EQ(png.rows, 630);
  cv::FileStorage fs(dir / "board.yaml", cv::FileStorage::READ);
  EXPECT_EQ(static_cast<int>(fs["cols"]), 9);
}

TEST(CalibrationTools, HandEyeSolveRefusesTooFewSamplesAndStrictWritesNothingOnAWarning) {
  const test::ScratchDir dir("calib_tool_handeye");
  const std::string header =
      "base_flange_tx,base_flange_ty,base_flange_tz,base_flange_rx,base_flange_ry,base_flange_rz,"
      "camera_target_tx,camera_target_ty,camera_target_tz,camera_target_rx,camera_target_ry,camera_target_rz\n";
  std::ofstream(dir / "two.csv") << header << "0,0,0,0,0,0,0,0,1,0,0,0\n0.1,0,0,0,0,0.1,0,0,1,0,0,0\n";
  Outcome o = run("esm-handeye", "solve --samples " + (dir / "two.csv") + " --out " + (dir / "robot.yaml"));
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("at least 3 pose pairs are needed"), std::string::npos) << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "robot.yaml"));
  // Four samples turning about z only, consistent with eMc = identity: solvable, but warned.
  std::ofstream samples(dir / "planar.csv");
  samples << header;
  for (int i = 0; i < 4; ++i) {
    const double a = 0.3 * i;
    // T_base_flange = (i * 0.05, 0, 0) turned by a about z; the target at base origin + (0, 0, 1) is
    // seen at T_camera_target = T_base_flange^-1 * T_base_target.
    const cv::Matx33d R(std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1);
    const cv::Vec3d t(0.05 * i, 0, 0);
    const cv::Vec3d seen = R.t() * (cv::Vec3d(0, 0, 1) - t);
    samples << 0.05 * i << ",0,0,0,0," << a << "," << seen[0] << "," << seen[1] << "," << seen[2] << ",0,0," << -a << "\n";
  }
  samples.close();
  o = run("esm-handeye", "solve --strict --samples " + (dir / "planar.csv") + " --out " + (dir / "robot.yaml"));
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("rotates too little"), std::string::npos) << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "robot.yaml"));
}

}  // namespace
}  // namespace esm
