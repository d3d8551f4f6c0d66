#include "esm/lcm_url.hpp"

#include <cstdlib>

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

}  // namespace esm
