// CONTROLLER_STATUS as the monitor receives it: safe decode and the state's words.
#include "esm/controller_messages.hpp"
#include "esm/safe_decode.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  esm::controller_status_t msg;
  if (esm::safe_decode(esm::fuzz::bytes(data, size), msg) != esm::DecodeStatus::ok) return 0;
  (void)esm::describe_state(msg.state);
  return 0;
}
