#include "esm/rate_limited_log.hpp"

#include <cstdio>

namespace esm {

RateLimitedLog::RateLimitedLog(std::string_view process, std::int64_t interval_ns)
    : process_(process), interval_ns_(interval_ns) {}

void RateLimitedLog::report(std::string_view what, std::int64_t now_ns) {
  if (last_ns_ >= 0 && now_ns - last_ns_ < interval_ns_) {
    ++held_back_;
    ++held_back_total_;
    return;
  }
  if (held_back_ > 0) {
    std::fprintf(stderr, "%.*s: %.*s (and %lld more like it held back)\n", static_cast<int>(process_.size()),
                 process_.data(), static_cast<int>(what.size()), what.data(), static_cast<long long>(held_back_));
  } else {
    std::fprintf(stderr, "%.*s: %.*s\n", static_cast<int>(process_.size()), process_.data(),
                 static_cast<int>(what.size()), what.data());
  }
  last_ns_ = now_ns;
  held_back_ = 0;
}

}  // namespace esm
