#include "esm/loop_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace esm {

LoopStatistics::LoopStatistics(double nominal_period, int window) : nominal_(nominal_period) {
  deviations_.reserve(static_cast<std::size_t>(std::max(window, 1)));
}

void LoopStatistics::record(double period, double step_time) {
  if (count_ == 0) min_period_ = max_period_ = period;
  ++count_;
  sum_period_ += period;
  min_period_ = std::min(min_period_, period);
  max_period_ = std::max(max_period_, period);
  sum_step_ += step_time;
  max_step_ = std::max(max_step_, step_time);
  // A window longer than planned keeps its first deviations rather than allocating.
  if (deviations_.size() < deviations_.capacity()) deviations_.push_back(std::abs(period - nominal_));
}

LoopSummary LoopStatistics::take() {
  LoopSummary s;
  s.ticks = count_;
  if (count_ > 0) {
    s.period_mean = sum_period_ / count_;
    s.period_min = min_period_;
    s.period_max = max_period_;
    s.step_time_mean = sum_step_ / count_;
    s.step_time_max = max_step_;
  }
  if (!deviations_.empty()) {
    const auto k = static_cast<std::ptrdiff_t>(std::ceil(0.99 * static_cast<double>(deviations_.size())) - 1);
    std::nth_element(deviations_.begin(), deviations_.begin() + k, deviations_.end());
    s.jitter_p99 = deviations_[static_cast<std::size_t>(k)];
  }
  deviations_.clear();
  count_ = 0;
  sum_period_ = sum_step_ = max_step_ = 0.0;
  return s;
}

}  // namespace esm
