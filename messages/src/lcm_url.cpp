#include "esm/lcm_url.hpp"

#include <cstdlib>
#include <stdexcept>

namespace esm {

std::string default_lcm_url() {
  const char* env = std::getenv("LCM_DEFAULT_URL");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(kDefaultLcmUrl);
}

std::string with_receive_buffer(std::string_view url, long bytes) {
  std::string out(url);
  if (out.find("recv_buf_size=") != std::string::npos || !out.starts_with("udpm://")) return out;
  out += out.find('?') == std::string::npos ? '?' : '&';
  out += "recv_buf_size=" + std::to_string(bytes);
  return out;
}

void require_good(const lcm::LCM& lcm, std::string_view url) {
  if (!lcm.good()) {
    throw std::runtime_error("cannot open LCM at '" + std::string(url) +
                             "' (on a host with only a loopback interface: ip route add 224.0.0.0/4 dev lo)");
  }
}

}  // namespace esm
