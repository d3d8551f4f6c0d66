#include "frame_painter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

namespace esm::video {
namespace {

// Log scale of the error plot, px.
constexpr double kErrorFloorPx = 0.01;
constexpr double kErrorCeilingPx = 1000.0;

const char* state_name(int state) {
  static constexpr std::array<const char*, 5> names{"waiting", "servoing", "converged", "stale", "fault"};
  return state >= 0 && state < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(state)] : "?";
}

cv::Point pixel(double u, double v) {
  // Pixel centres are at integer coordinates (camera.hpp); cv draws with 4 fractional bits.
  return {static_cast<int>(std::lround(u * 16)), static_cast<int>(std::lround(v * 16))};
}

}  // namespace

cv::Scalar tag_colour(int tag_id) {
  // Saturated colours that stand out on a grey image, in BGR.
  static const std::array<cv::Scalar, 6> palette{cv::Scalar(0, 0, 255),   cv::Scalar(0, 200, 0),
                                                 cv::Scalar(255, 80, 0),   cv::Scalar(0, 200, 255),
                                                 cv::Scalar(255, 0, 255),  cv::Scalar(255, 255, 0)};
  const std::size_t n = palette.size();
  return palette[static_cast<std::size_t>(((tag_id % static_cast<int>(n)) + static_cast<int>(n)) % static_cast<int>(n))];
}

FramePainter::FramePainter(const RunIndex& run, int image_width) : run_(run), width_(image_width) {
  if (!run.statuses.empty()) {
    t0_us_ = run.statuses.front().log_us;
    t1_us_ = std::max(run.statuses.back().log_us, t0_us_ + 1);
  }
}

cv::Mat FramePainter::paint(const cv::Mat& camera, const std::vector<Corner>& corners, std::int64_t log_us) {
  cv::Mat frame;
  if (camera.channels() == 1) cv::cvtColor(camera, frame, cv::COLOR_GRAY2BGR);
  else frame = camera.clone();
  constexpr int shift = 4;
  std::map<std::pair<int, int>, cv::Point2d> desired;
  for (const Corner& d : run_.desired) desired[{d.tag_id, d.corner}] = {d.u, d.v};
  for (const Corner& c : corners) tails_[{c.tag_id, c.corner}].push_back({c.u, c.v});

  for (const auto& [key, path] : tails_) {
    std::vector<cv::Point> points;
    for (const auto& p : path) points.push_back(pixel(p.x, p.y));
    cv::polylines(frame, points, false, tag_colour(key.first) * 0.6, 1, cv::LINE_AA, shift);
  }
  for (const auto& [key, p] : desired) cv::circle(frame, pixel(p.x, p.y), 7 << shift, tag_colour(key.first), 2, cv::LINE_AA, shift);
  for (const Corner& c : corners) {
    const auto d = desired.find({c.tag_id, c.corner});
    if (d != desired.end())
      cv::arrowedLine(frame, pixel(c.u, c.v), pixel(d->second.x, d->second.y), tag_colour(c.tag_id), 2, cv::LINE_AA, shift, 0.1);
  }
  // Dots last, so the pixel at a detected corner has its tag's colour.
  for (const Corner& c : corners) cv::circle(frame, pixel(c.u, c.v), 4 << shift, tag_colour(c.tag_id), cv::FILLED, cv::LINE_AA, shift);

  const StatusSample* status = nullptr;
  for (const StatusSample& s : run_.statuses)
    if (s.log_us <= log_us) status = &s;
  char caption[160];
  std::snprintf(caption, sizeof caption, "t = %.2f s   %s   %s   error max %.2f px", static_cast<double>(log_us - t0_us_) * 1e-6,
                run_.law.c_str(), status ? state_name(status->state) : "no status", status ? status->error_px_max : 0.0);
  cv::putText(frame, caption, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
  cv::putText(frame, caption, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);

  cv::Mat out(frame.rows + kPlotHeight, width_, CV_8UC3, cv::Scalar(255, 255, 255));
  frame(cv::Rect(0, 0, std::min(width_, frame.cols), frame.rows)).copyTo(out(cv::Rect(0, 0, std::min(width_, frame.cols), frame.rows)));
  plot_strip(log_us).copyTo(out(cv::Rect(0, frame.rows, width_, kPlotHeight)));
  return out;
}

cv::Mat FramePainter::plot_strip(std::int64_t log_us) const {
  cv::Mat strip(kPlotHeight, width_, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 48, right = width_ - 10, top = 10, bottom = kPlotHeight - 22;
  const auto x_of = [&](std::int64_t t) {
    return left + static_cast<int>(std::lround(static_cast<double>(t - t0_us_) / static_cast<double>(t1_us_ - t0_us_) * (right - left)));
  };
  const auto y_of = [&](double px) {
    const double f = (std::log10(std::clamp(px, kErrorFloorPx, kErrorCeilingPx)) - std::log10(kErrorFloorPx)) /
                     (std::log10(kErrorCeilingPx) - std::log10(kErrorFloorPx));
    return bottom - static_cast<int>(std::lround(f * (bottom - top)));
  };
  for (double px : {0.01, 0.1, 1.0, 10.0, 100.0, 1000.0}) {
    cv::line(strip, {left, y_of(px)}, {right, y_of(px)}, cv::Scalar(225, 225, 225), 1);
    char label[16];
    std::snprintf(label, sizeof label, "%g", px);
    cv::putText(strip, label, {4, y_of(px) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  }
  std::vector<cv::Point> max_line, rms_line;
  for (const StatusSample& s : run_.statuses) {
    if (s.state == 0) continue;  // waiting: no error yet
    max_line.push_back({x_of(s.log_us), y_of(s.error_px_max)});
    rms_line.push_back({x_of(s.log_us), y_of(s.error_px_rms)});
  }
  cv::polylines(strip, max_line, false, cv::Scalar(40, 40, 200), 1, cv::LINE_AA);
  cv::polylines(strip, rms_line, false, cv::Scalar(200, 120, 40), 1, cv::LINE_AA);
  const int cursor = std::clamp(x_of(log_us), left, right);
  cv::line(strip, {cursor, top}, {cursor, bottom}, cv::Scalar(0, 0, 0), 1);
  cv::putText(strip, "pixel error (px, log): max", {left + 4, kPlotHeight - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(40, 40, 200), 1, cv::LINE_AA);
  cv::putText(strip, "RMS", {left + 210, kPlotHeight - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(200, 120, 40), 1,
              cv::LINE_AA);
  char span[48];
  std::snprintf(span, sizeof span, "%.1f s", static_cast<double>(t1_us_ - t0_us_) * 1e-6);
  cv::putText(strip, span, {right - 40, kPlotHeight - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  return strip;
}

}  // namespace esm::video
