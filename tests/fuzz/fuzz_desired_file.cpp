// A teach file (esm-controller --desired-file): loaded or refused with an exception.
#include <exception>

#include "esm/desired_features.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)esm::load_desired_features(esm::fuzz::as_file(data, size, ".desired"));
  } catch (const std::exception&) {
  }
  return 0;
}
