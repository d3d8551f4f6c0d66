#include "esm/convergence_order.hpp"

#include <cmath>

namespace esm {

std::optional<double> estimate_convergence_order(std::span<const double> errors, double floor) {
  for (std::size_t k = errors.size(); k >= 3; --k) {
    const double e0 = errors[k - 3], e1 = errors[k - 2], e2 = errors[k - 1];
    if (!(e0 > floor && e1 > floor && e2 > floor)) continue;
    if (!(e1 < e0 && e2 < e1)) return std::nullopt;
    return std::log(e2 / e1) / std::log(e1 / e0);
  }
  return std::nullopt;
}

}  // namespace esm
