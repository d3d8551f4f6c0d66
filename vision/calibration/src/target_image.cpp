#include "esm/target_image.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "esm/tag_family.hpp"

namespace esm {

namespace {

void draw_chessboard(const Chessboard& board, TargetDrawing& d) {
  const double s = board.square;
  // Squares (i, j), i = 0..cols, j = 0..rows; the inner corner (0, 0) is the origin, so square (0, 0)
  // spans [-s, 0] x [-s, 0]. Black where i + j is even: the board's corners are black.
  for (int j = 0; j <= board.rows; ++j) {
    for (int i = 0; i <= board.cols; ++i) {
      if ((i + j) % 2 == 0) d.black.push_back({(i - 1) * s, (j - 1) * s, i * s, j * s});
    }
  }
  d.x_min = -s;
  d.y_min = -s;
  d.x_max = board.cols * s;
  d.y_max = board.rows * s;
}

void draw_aprilgrid(const AprilGrid& grid, TargetDrawing& d) {
  const TagFamilyPtr family = make_tag_family(grid.family);
  d.x_min = d.y_min = INFINITY;
  d.x_max = d.y_max = -INFINITY;
  for (const GridTag& t : grid.tags) {
    const std::unique_ptr<image_u8_t, void (*)(image_u8_t*)> bitmap(apriltag_to_image(family.get(), t.id),
                                                                    image_u8_destroy);
    const double cell = t.side / family->width_at_border;
    const double half = 0.5 * cell * bitmap->width;
    const double left = t.x - half, top = t.y - half;
    for (int r = 0; r < bitmap->height; ++r) {
      for (int c = 0; c < bitmap->width; ++c) {
        if (bitmap->buf[r * bitmap->stride + c] < 128) {
          d.black.push_back({left + c * cell, top + r * cell, left + (c + 1) * cell, top + (r + 1) * cell});
        }
      }
    }
    d.x_min = std::min(d.x_min, left);
    d.y_min = std::min(d.y_min, top);
    d.x_max = std::max(d.x_max, t.x + half);
    d.y_max = std::max(d.y_max, t.y + half);
  }
}

}  // namespace

TargetDrawing draw_target(const CalibrationTarget& target, double margin_m) {
  validate(target);
  if (!(margin_m >= 0.0)) throw std::invalid_argument("target drawing: the margin must be >= 0 (metres)");
  TargetDrawing d;
  if (const auto* board = std::get_if<Chessboard>(&target)) {
    draw_chessboard(*board, d);
  } else {
    draw_aprilgrid(std::get<AprilGrid>(target), d);
  }
  d.x_min -= margin_m;
  d.y_min -= margin_m;
  d.x_max += margin_m;
  d.y_max += margin_m;
  return d;
}

cv::Mat target_image(const TargetDrawing& d, double pixels_per_metre) {
  if (!(pixels_per_metre > 0.0)) throw std::invalid_argument("target image: pixels per metre must be > 0");
  const double width = std::ceil((d.x_max - d.x_min) * pixels_per_metre);
  const double height = std::ceil((d.y_max - d.y_min) * pixels_per_metre);
  if (width * height > 4e8) throw std::invalid_argument("target image: over 400 megapixels; lower the resolution");
  cv::Mat image(static_cast<int>(height), static_cast<int>(width), CV_8UC1, cv::Scalar(255));
  auto px = [&](double v, double origin) { return static_cast<int>(std::lround((v - origin) * pixels_per_metre)); };
  for (const TargetRectangle& r : d.black) {
    const cv::Point a(px(r.x0, d.x_min), px(r.y0, d.y_min));
    const cv::Point b(px(r.x1, d.x_min), px(r.y1, d.y_min));
    cv::rectangle(image, cv::Rect(a, b), cv::Scalar(0), cv::FILLED);
  }
  return image;
}

void write_target_pdf(const std::string& path, const TargetDrawing& d) {
  constexpr double points_per_metre = 72.0 / 0.0254;
  const double width = (d.x_max - d.x_min) * points_per_metre;
  const double height = (d.y_max - d.y_min) * points_per_metre;
  std::ostringstream content;
  content.precision(6);
  content << std::fixed << "0 g\n";
  for (const TargetRectangle& r : d.black) {
    // PDF's y grows upwards from the page's bottom edge; the target's y grows downwards.
    const double x = (r.x0 - d.x_min) * points_per_metre;
    const double y = (d.y_max - r.y1) * points_per_metre;
    content << x << ' ' << y << ' ' << (r.x1 - r.x0) * points_per_metre << ' ' << (r.y1 - r.y0) * points_per_metre
            << " re f\n";
  }
  const std::string stream = content.str();
  std::ostringstream box;
  box << std::fixed << "[0 0 " << width << ' ' << height << ']';
  const std::vector<std::string> objects = {
      "<< /Type /Catalog /Pages 2 0 R >>",
      "<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
      "<< /Type /Page /Parent 2 0 R /MediaBox " + box.str() + " /Contents 4 0 R /Resources << >> >>",
      "<< /Length " + std::to_string(stream.size()) + " >>\nstream\n" + stream + "endstream",
  };
  std::ostringstream pdf;
  pdf << "%PDF-1.4\n";
  std::vector<std::size_t> offsets;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    offsets.push_back(static_cast<std::size_t>(pdf.tellp()));
    pdf << i + 1 << " 0 obj\n" << objects[i] << "\nendobj\n";
  }
  const std::size_t xref = static_cast<std::size_t>(pdf.tellp());
  pdf << "xref\n0 " << objects.size() + 1 << "\n0000000000 65535 f \n";
  for (std::size_t offset : offsets) {
    char line[24];
    std::snprintf(line, sizeof line, "%010zu 00000 n \n", offset);
    pdf << line;
  }
  pdf << "trailer\n<< /Size " << objects.size() + 1 << " /Root 1 0 R >>\nstartxref\n" << xref << "\n%%EOF\n";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << pdf.str();
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace esm
