#include "esm/gain.hpp"

#include <algorithm>
#include <cmath>

namespace esm {

double gain_value(const Gain& gain, const Vector6d& direction) {
  if (!gain.adaptive) return gain.constant;
  const double range = gain.at_zero - gain.at_infinity;
  if (range == 0.0) return gain.at_zero;
  const double x = direction.cwiseAbs().maxCoeff();
  return range * std::exp(-gain.slope_at_zero * x / range) + gain.at_infinity;
}

double saturation_factor(const Saturation& limits, const Twist& twist) {
  const double linear = twist.head<3>().norm(), angular = twist.tail<3>().norm();
  double factor = 1.0;
  if (linear > limits.max_linear) factor = std::min(factor, limits.max_linear / linear);
  if (angular > limits.max_angular) factor = std::min(factor, limits.max_angular / angular);
  return factor;
}

}  // namespace esm
