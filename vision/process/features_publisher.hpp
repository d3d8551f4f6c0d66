#pragma once
// From the vision pipeline's output to the messages: features_t, and image_t for --publish-images.

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "esm/corner_features.hpp"
#include "esm/features_t.hpp"
#include "esm/image_t.hpp"

namespace esm {

features_t features_message(const FrameFeatures& features, std::int64_t seq, int camera_id);

// An 8-bit grey image, packed rows (stride = width).
image_t image_message(const cv::Mat& grey, std::int64_t utime, std::int64_t seq, int camera_id);

}  // namespace esm
