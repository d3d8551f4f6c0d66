#include "esm/stale_threshold.hpp"

#include <algorithm>

namespace esm {

StaleThreshold::StaleThreshold(double nominal_period, double ceiling)
    : floor_(kMinStaleAfter),
      ceiling_(std::max(kMinStaleAfter, ceiling)),  // std::clamp needs floor <= ceiling
      threshold_(std::clamp(kStalePeriods * nominal_period, floor_, ceiling_)) {}

void StaleThreshold::on_frame(std::int64_t arrival_ns) {
  const bool interval = any_ && arrival_ns > last_arrival_ns_;
  if (interval) {
    intervals_[static_cast<std::size_t>(next_)] = arrival_ns - last_arrival_ns_;
    next_ = (next_ + 1) % kWindow;
    count_ = std::min(count_ + 1, kWindow);
  }
  if (!any_ || arrival_ns > last_arrival_ns_) last_arrival_ns_ = arrival_ns;
  any_ = true;
  if (!interval || count_ < kMinIntervals) return;
  std::array<std::int64_t, kWindow> sorted = intervals_;
  const auto middle = sorted.begin() + count_ / 2;
  std::nth_element(sorted.begin(), middle, sorted.begin() + count_);
  typical_ = static_cast<double>(*middle) * 1e-9;
  threshold_ = std::clamp(kStalePeriods * typical_, floor_, ceiling_);
}

}  // namespace esm
