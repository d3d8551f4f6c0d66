#pragma once
// `esm-experiment domain`: the convergence-domain study from the command line.

namespace esm {

// Parses the flags after "domain", runs the study, prints the summary table and writes the CSV.
// Returns the process exit code.
int run_domain_command(int argc, const char* const* argv);

}  // namespace esm
