#pragma once
// The LCM URL every process uses: its --lcm-url flag, else LCM_DEFAULT_URL, else multicast on this
// host only (ttl=0: no packet leaves the machine).

#include <string>
#include <string_view>

#include <lcm/lcm-cpp.hpp>

namespace esm {

inline constexpr std::string_view kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

// LCM_DEFAULT_URL when set and not empty, otherwise kDefaultLcmUrl.
std::string default_lcm_url();

// The URL with recv_buf_size=bytes added, unless it already names one. LCM 1.3.1 keeps the kernel's
// default socket buffer (about 200 KB), which silently drops every camera image (docs/dependencies.md).
std::string with_receive_buffer(std::string_view url, long bytes);

inline constexpr long kImageReceiveBuffer = 4 * 1024 * 1024;

// Throws std::runtime_error naming the URL when LCM could not open it (no multicast route, say).
void require_good(const lcm::LCM& lcm, std::string_view url);

}  // namespace esm
