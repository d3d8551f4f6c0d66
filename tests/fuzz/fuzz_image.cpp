// IMAGE as `esm-vision --source lcm` receives it: safe decode, the size checks, then the bytes as a
// frame and the whole vision pipeline (AprilTag included).
#include <span>

#include "esm/image_message.hpp"
#include "esm/pushed_frame_source.hpp"
#include "esm/safe_decode.hpp"
#include "esm/vision_pipeline.hpp"
#include "fuzz_support.hpp"

namespace {

esm::VisionPipeline& pipeline() {
  static esm::VisionPipeline p = [] {
    esm::CameraCalibration camera;
    camera.pinhole = {600, 600, 319.5, 239.5, 640, 480};
    esm::TagSizes sizes;
    sizes.any_id_side = 0.1;
    return esm::VisionPipeline(camera, sizes);
  }();
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  esm::image_t msg;
  if (esm::safe_decode(esm::fuzz::bytes(data, size), msg) != esm::DecodeStatus::ok) return 0;
  if (!esm::image_problem(msg).empty()) return 0;
  esm::RawFrame raw;
  raw.width = msg.width;
  raw.height = msg.height;
  raw.stride = msg.stride;
  raw.format = msg.pixel_format == esm::image_t::PIXEL_FORMAT_GRAY8 ? esm::PixelFormat::grey8
               : msg.pixel_format == esm::image_t::PIXEL_FORMAT_RGB8 ? esm::PixelFormat::rgb8
                                                                     : esm::PixelFormat::bgr8;
  raw.data = std::span<const std::uint8_t>(msg.data.data(), msg.data.size());
  (void)pipeline().process(esm::frame_from_buffer(raw));
  return 0;
}
