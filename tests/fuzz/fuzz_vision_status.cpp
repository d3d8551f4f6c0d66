// VISION_STATUS as the monitor receives it: safe decode and the plausibility check.
#include "esm/safe_decode.hpp"
#include "esm/vision_status_message.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  esm::vision_status_t msg;
  if (esm::safe_decode(esm::fuzz::bytes(data, size), msg) != esm::DecodeStatus::ok) return 0;
  (void)esm::vision_status_problem(msg);
  return 0;
}
