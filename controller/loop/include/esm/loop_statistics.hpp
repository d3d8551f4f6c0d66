#pragma once
// Timing of a fixed-rate loop over a window of ticks (the interval between two status messages):
// period mean, min, max, the 99th percentile of |period - nominal| (jitter), and compute time.
// Storage is reserved up front; recording and summarising allocate nothing.

#include <cstdint>
#include <vector>

namespace esm {

struct LoopSummary {
  int ticks = 0;
  double period_mean = 0.0, period_min = 0.0, period_max = 0.0;  // s
  double jitter_p99 = 0.0;                                       // s
  double step_time_mean = 0.0, step_time_max = 0.0;              // s
};

class LoopStatistics {
 public:
  LoopStatistics(double nominal_period, int window);

  void record(double period, double step_time);
  // Summarises the window so far and starts a new one.
  LoopSummary take();

 private:
  double nominal_;
  std::vector<double> deviations_;
  double sum_period_ = 0.0, min_period_ = 0.0, max_period_ = 0.0;
  double sum_step_ = 0.0, max_step_ = 0.0;
  int count_ = 0;
};

}  // namespace esm
