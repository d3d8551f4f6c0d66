#pragma once
// The Wilson score interval of a binomial proportion (Wilson 1927): for k successes in n trials and
// the normal quantile z,
//   centre = (p + z^2/(2n)) / (1 + z^2/n),  half-width = z / (1 + z^2/n) * sqrt(p(1-p)/n + z^2/(4n^2)),
// with p = k/n. Unlike p +- z sqrt(p(1-p)/n) it stays inside [0, 1] and is honest at p = 0 or 1,
// where the success rates of the good laws sit.

namespace esm {

struct Proportion {
  double rate = 0.0;  // k / n
  double low = 0.0;
  double high = 1.0;
};

inline constexpr double kZ95 = 1.959963984540054;

// n = 0 gives rate 0 and the whole interval [0, 1].
Proportion wilson_interval(long successes, long trials, double z = kZ95);

}  // namespace esm
