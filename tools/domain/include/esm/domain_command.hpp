#pragma once
// `esm-experiment domain` and `domain-merge`: the convergence-domain study from the command line,
// whole or in shards.

namespace esm {

// Parses the flags after "domain", runs the study, prints the summary table and writes the CSV.
// Returns the process exit code.
int run_domain_command(int argc, const char* const* argv);

// `esm-experiment domain-merge`: the CSVs of a study's shards joined into the whole study's.
int run_domain_merge_command(int argc, const char* const* argv);

}  // namespace esm
