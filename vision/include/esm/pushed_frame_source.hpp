#pragma once
// Frames handed over as raw bytes, e.g. by the process that receives images over LCM: it calls
// frame_from_buffer itself, or pushes into a PushedFrameSource that the pipeline drains.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <string>

#include "esm/image_source.hpp"

namespace esm {

// Byte layouts of one pixel. grey16 is in the host's byte order.
enum class PixelFormat { grey8, grey16, rgb8, bgr8, rgba8, bgra8 };

struct RawFrame {
  std::int64_t utime = 0;
  int width = 0;
  int height = 0;
  int stride = 0;  // bytes from one row to the next, >= width * bytes per pixel
  PixelFormat format = PixelFormat::grey8;
  std::span<const std::uint8_t> data;  // at least stride * height bytes, not kept after the call
  std::string name;
  std::int64_t seq = -1;  // the sender's frame number, kept on the frame
};

// A frame owning a grey copy of the bytes; a frame with a problem when sizes and bytes disagree.
Frame frame_from_buffer(const RawFrame& raw);

// Keeps the latest `capacity` frames pushed; older ones are dropped (and counted) so that a slow
// consumer always works on recent images. Single-threaded: push and next from the same thread.
class PushedFrameSource : public ImageSource {
 public:
  explicit PushedFrameSource(std::size_t capacity = 1);
  void push(const RawFrame& raw);
  std::optional<Frame> next() override;
  bool live() const override { return true; }
  std::size_t dropped() const { return dropped_; }

 private:
  std::size_t capacity_;
  std::deque<Frame> queue_;
  std::size_t dropped_ = 0;
};

}  // namespace esm
