#pragma once
// The printable target: its black shapes at their true size, as an image (PNG) or as vector
// graphics (PDF), on white paper with a margin around the target.
//
// Printed at 100 % (no "fit to page"), a PDF square of the file's `square` metres measures exactly
// that; measure it anyway, since printers scale.

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "esm/calibration_target.hpp"

namespace esm {

// An axis-aligned black rectangle in the target frame, metres.
struct TargetRectangle {
  double x0, y0, x1, y1;
};

struct TargetDrawing {
  std::vector<TargetRectangle> black;
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;  // the page, margin included (target frame, m)
};

// Throws std::invalid_argument for a bad target or a negative margin.
TargetDrawing draw_target(const CalibrationTarget& target, double margin_m = 0.01);

// 8-bit grey, white paper, at this resolution (pixels per metre: 300 dpi is 11811).
cv::Mat target_image(const TargetDrawing& drawing, double pixels_per_metre);

// A one-page PDF of the drawing's size. Throws std::runtime_error when the file cannot be written.
void write_target_pdf(const std::string& path, const TargetDrawing& drawing);

}  // namespace esm
