// esm-calibration-target: writes a printable calibration target (PNG and/or PDF at its true size) and
// its target file, which esm-calibrate --target and esm-handeye read.

#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "esm/calibration_target.hpp"
#include "esm/flag_parser.hpp"
#include "esm/target_image.hpp"

namespace {

struct Config {
  std::string kind = "aprilgrid";
  int rows = 6;
  int cols = 8;
  double side = 0.03;
  double gap = 0.009;
  int first_id = 0;
  std::string family = "tag36h11";
  double square = 0.025;
  double margin = 0.01;
  double dpi = 300.0;
  std::string target_out;
  std::string png;
  std::string pdf;
};

std::optional<int> parse(int argc, char** argv, Config& c) {
  esm::FlagParser flags(
      "esm-calibration-target",
      "Writes a calibration target to print: an AprilTag grid (--kind aprilgrid: --rows x --cols tags of\n"
      "--side metres, --gap metres apart) or a chessboard (--kind chessboard: --cols x --rows inner corners\n"
      "of --square metres), as a PNG (--png, at --dpi) and/or a PDF at its true size (--pdf), and the target\n"
      "file that esm-calibrate --target reads (--target-out). Print at 100 %, then measure a square.\n"
      "Exit status: 0 written, 1 a file could not be written, 2 usage error.");
  flags.add("kind", "aprilgrid or chessboard", c.kind, "K");
  flags.add("rows", "tag rows, or inner-corner rows of a chessboard", c.rows, "N");
  flags.add("cols", "tag columns, or inner-corner columns of a chessboard", c.cols, "N");
  flags.add("side", "AprilGrid: side of a tag's black square, metres", c.side, "M");
  flags.add("gap", "AprilGrid: space between neighbouring black squares, metres (Kalibr: 0.3 side)", c.gap, "M");
  flags.add("first-id", "AprilGrid: the top-left tag's id; ids grow along each row", c.first_id, "ID");
  flags.add("family", "AprilGrid: tag family", c.family, "F");
  flags.add("square", "chessboard: square side, metres", c.square, "M");
  flags.add("margin", "white paper around the target, metres", c.margin, "M");
  flags.add("dpi", "PNG resolution, dots per inch", c.dpi, "DPI");
  flags.add("target-out", "target file to write (YAML)", c.target_out, "FILE");
  flags.add("png", "image to write", c.png, "FILE");
  flags.add("pdf", "PDF to write (vector, true size)", c.pdf, "FILE");
  if (const auto exit = flags.parse(argc, argv)) return exit;
  if (c.target_out.empty() && c.png.empty() && c.pdf.empty()) {
    std::fprintf(stderr, "esm-calibration-target: give --target-out, --png and/or --pdf\n(see --help)\n");
    return 2;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  Config c;
  if (const auto exit = parse(argc, argv, c)) return *exit;
  esm::CalibrationTarget target;
  esm::TargetDrawing drawing;
  try {
    if (c.kind == "aprilgrid") {
      target = esm::make_aprilgrid(c.rows, c.cols, c.side, c.gap, c.first_id, c.family);
    } else if (c.kind == "chessboard") {
      target = esm::Chessboard{c.cols, c.rows, c.square};
    } else {
      throw std::invalid_argument("--kind is aprilgrid or chessboard, not '" + c.kind + "'");
    }
    if (!(c.dpi > 0.0)) throw std::invalid_argument("--dpi must be > 0");
    drawing = esm::draw_target(target, c.margin);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "esm-calibration-target: %s\n(see --help)\n", e.what());
    return 2;
  }
  try {
    std::printf("%s, page %.1f x %.1f mm\n", esm::describe(target).c_str(), (drawing.x_max - drawing.x_min) * 1e3,
                (drawing.y_max - drawing.y_min) * 1e3);
    if (!c.target_out.empty()) {
      esm::write_target_file(c.target_out, target);
      std::printf("wrote %s\n", c.target_out.c_str());
    }
    if (!c.png.empty()) {
      if (!cv::imwrite(c.png, esm::target_image(drawing, c.dpi / 0.0254))) throw std::runtime_error("cannot write " + c.png);
      std::printf("wrote %s at %.0f dpi\n", c.png.c_str(), c.dpi);
    }
    if (!c.pdf.empty()) {
      esm::write_target_pdf(c.pdf, drawing);
      std::printf("wrote %s\n", c.pdf.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "esm-calibration-target: %s\n", e.what());
    return 1;
  }
  return 0;
}
