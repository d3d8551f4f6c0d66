// A scene or calibration YAML file: it loads into a valid scene or is refused with an exception.
#include <exception>

#include "esm/scene.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = esm::fuzz::as_file(data, size, ".yaml");
  try {
    const esm::Scene scene = esm::load_scene(path);
    esm::validate(scene);
  } catch (const std::exception&) {
  }
  try {
    (void)esm::load_camera_calibration(path);
  } catch (const std::exception&) {
  }
  return 0;
}
