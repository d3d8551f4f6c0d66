// CONTROLLER_CONFIG as verify-log and `--config-from-log` read it: safe decode, then the
// configuration it describes, which either validates or is refused with std::invalid_argument.
#include <stdexcept>

#include "esm/controller_messages.hpp"
#include "esm/safe_decode.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  esm::controller_config_t msg;
  if (esm::safe_decode(esm::fuzz::bytes(data, size), msg) != esm::DecodeStatus::ok) return 0;
  try {
    const esm::ControllerConfig config = esm::config_from_message(msg);
    esm::ControllerCore core(config);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
