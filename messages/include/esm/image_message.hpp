#pragma once
// image_t (channel IMAGE): camera images for vision's `--source lcm` and for logs that replay vision.

#include <cstdint>
#include <span>
#include <string>

#include "esm/image_t.hpp"

namespace esm {

// The largest image side accepted from the bus, px: AprilTag 3.3 asserts below 32768, and anything
// smaller than 3 px makes it crash (1x1, 2x2); vision refuses those before detection.
inline constexpr int kMaxImageSide = 16384;

// An 8-bit grey image of packed rows (stride = width), copied from rows `stride` bytes apart.
image_t image_message(std::span<const std::uint8_t> pixels, int width, int height, int stride, std::int64_t utime,
                      std::int64_t seq, int camera_id);

// Why a decoded image_t cannot be used, or empty when it can: a known pixel format, positive sizes up
// to kMaxImageSide, a stride that holds a row, and size == data.size() >= stride * height.
std::string image_problem(const image_t& msg);

// Bytes per pixel of a known pixel format, 0 otherwise.
int bytes_per_pixel(std::int8_t pixel_format);

}  // namespace esm
