// An LCM log file: the reader walks it, and every event is offered to every decoder.
#include "esm/camera_pose_t.hpp"
#include "esm/controller_config_t.hpp"
#include "esm/controller_status_t.hpp"
#include "esm/features_t.hpp"
#include "esm/image_t.hpp"
#include "esm/log_reader.hpp"
#include "esm/twist_t.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = esm::fuzz::as_file(data, size, ".lcmlog");
  (void)esm::for_each_event(path, [](const esm::LogEvent& e) {
    esm::features_t f;
    esm::twist_t t;
    esm::camera_pose_t p;
    esm::image_t i;
    esm::controller_config_t c;
    esm::controller_status_t s;
    (void)(esm::decode_as(e, f) || esm::decode_as(e, t) || esm::decode_as(e, p) || esm::decode_as(e, i) ||
           esm::decode_as(e, c) || esm::decode_as(e, s));
  });
  return 0;
}
