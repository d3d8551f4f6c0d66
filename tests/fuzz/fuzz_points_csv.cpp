// A points file (esm-experiment --points): loaded or refused with an exception.
#include <exception>

#include "fuzz_support.hpp"
#include "io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)esm::cli::read_points_csv(esm::fuzz::as_file(data, size, ".csv"));
  } catch (const std::exception&) {
  }
  return 0;
}
