#include "features_publisher.hpp"

#include <algorithm>

namespace esm {

features_t features_message(const FrameFeatures& features, std::int64_t seq, int camera_id) {
  features_t m{};
  m.utime = features.utime;
  m.seq = seq;
  m.camera_id = camera_id;
  m.n = static_cast<std::int32_t>(features.corners.size());
  m.points.reserve(features.corners.size());
  for (const CornerFeature& c : features.corners) {
    feature_point_t p{};
    p.tag_id = c.key.tag_id;
    p.corner = static_cast<std::int8_t>(c.key.corner);
    p.u = c.pixel.x();
    p.v = c.pixel.y();
    p.x = c.normalised.x();
    p.y = c.normalised.y();
    p.z = c.depth;
    m.points.push_back(p);
  }
  return m;
}

image_t image_message(const cv::Mat& grey, std::int64_t utime, std::int64_t seq, int camera_id) {
  image_t m{};
  m.utime = utime;
  m.seq = seq;
  m.camera_id = camera_id;
  m.width = grey.cols;
  m.height = grey.rows;
  m.stride = grey.cols;
  m.pixel_format = image_t::PIXEL_FORMAT_GRAY8;
  m.size = m.stride * m.height;
  m.data.resize(static_cast<std::size_t>(m.size));
  for (int r = 0; r < grey.rows; ++r) {
    std::copy(grey.ptr<std::uint8_t>(r), grey.ptr<std::uint8_t>(r) + grey.cols,
              m.data.begin() + static_cast<std::ptrdiff_t>(r) * m.stride);
  }
  return m;
}

}  // namespace esm
