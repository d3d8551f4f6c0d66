#pragma once
// The order q of convergence of an error sequence, e_{k+1} ~ C e_k^q (Sec. II: q = 1 linear,
// q = 2 quadratic), estimated as q = log(e_{k+1}/e_k) / log(e_k/e_{k-1}).

#include <optional>
#include <span>

namespace esm {

// From the last three consecutive errors that are all above `floor`: below it, rounding dominates
// the error and the ratio says nothing about the law. nullopt without three such errors that decrease.
std::optional<double> estimate_convergence_order(std::span<const double> errors, double floor = 1e-14);

}  // namespace esm
