// A --config file of any process: parsed by the flag parser, which returns an exit code or fills the
// flags; it never throws or crashes.
#include <iostream>
#include <span>
#include <string>

#include "esm/flag_parser.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = esm::fuzz::as_file(data, size, ".conf");
  double rate = 100.0;
  int points = 4;
  std::string law = "pmj";
  bool realtime = false;
  double pose[6] = {0, 0, -1, 0, 0, 0};
  esm::FlagParser flags("fuzz", "");
  flags.add("rate", "", rate);
  flags.add("points", "", points);
  flags.add("law", "", law);
  flags.add_switch("realtime", "", realtime);
  flags.add("pose", "", std::span<double>(pose), "TX,TY,TZ,RX,RY,RZ");
  const char* argv[] = {"fuzz", "--config", path.c_str()};
  // One refusal line per input on std::cerr; libFuzzer's own report stays on C's stderr.
  static const bool quiet = (std::cerr.rdbuf(nullptr), true);
  (void)quiet;
  (void)flags.parse(3, argv);
  return 0;
}
