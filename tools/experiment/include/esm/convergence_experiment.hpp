#pragma once
// The convergence-speed experiment (docs/experiments.md, `esm-experiment convergence`): full steps
// (lambda = 1, dt = 1, no saturation) from rz = pi/4 with a small offset, until |Delta s| < 1e-12,
// at most 200 steps. Defined once, for the command and for the test that pins its table.

#include "esm/ibvs_simulation.hpp"

namespace esm {

// The default target, from (0.02, -0.01, 0.03, 0.02, -0.03, pi/4).
IbvsScenario convergence_scenario();

// For `law` (nullptr leaves the law to be set).
IbvsRunOptions convergence_run_options(const Law<6>* law = nullptr);

}  // namespace esm
