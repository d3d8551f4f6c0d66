// Test helper: copies an LCM log, rewriting the law of every CONTROLLER_CONFIG, so that a test can
// check that verify-log notices twists its configuration does not give.
#include <iostream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "esm/controller_config_t.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: esm-log-tamper-config IN.lcmlog OUT.lcmlog LAW\n";
    return 2;
  }
  lcm::LogFile in(argv[1], "r"), out(argv[2], "w");
  if (!in.good() || !out.good()) {
    std::cerr << "esm-log-tamper-config: cannot open the logs\n";
    return 1;
  }
  while (const lcm::LogEvent* e = in.readNextEvent()) {
    lcm::LogEvent copy = *e;
    std::vector<std::uint8_t> bytes;
    esm::controller_config_t config;
    if (config.decode(e->data, 0, e->datalen) >= 0) {
      config.law = argv[3];
      bytes.resize(static_cast<std::size_t>(config.getEncodedSize()));
      config.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
      copy.data = bytes.data();
      copy.datalen = static_cast<std::int32_t>(bytes.size());
    }
    out.writeEvent(&copy);
  }
  return 0;
}
