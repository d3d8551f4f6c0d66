// TWIST as a driver receives it: safe decode; whatever decodes has a law string LCM could build.
#include "esm/safe_decode.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  esm::twist_t msg;
  (void)esm::safe_decode(esm::fuzz::bytes(data, size), msg);
  return 0;
}
