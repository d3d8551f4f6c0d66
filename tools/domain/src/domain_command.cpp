#include "esm/domain_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "esm/csv_writer.hpp"
#include "esm/domain_study.hpp"
#include "esm/flag_parser.hpp"

namespace esm {
namespace {

void write_csv(const std::string& path, const DomainOptions& options, const std::vector<DomainRecord>& records) {
  CsvWriter out(path, {"law", "sweep", "sample", "angle", "translation", "converged", "failure", "iterations",
                       "path_ratio", "max_abs_tz"});
  for (const DomainRecord& r : records) {
    out.row(r.law->info.name, sweep_name(options.sweep), r.sample, r.angle, r.translation, r.converged,
            failure_name(r.failure), r.iterations, r.path_ratio, r.max_abs_tz);
  }
}

void write_summary(const std::string& path, const DomainOptions& options, const std::vector<DomainRecord>& records) {
  CsvWriter out(path, {"law", "sweep", "perturbation", "runs", "success_rate", "wilson_low", "wilson_high",
                       "median_iterations", "median_path_ratio"});
  for (const LawSummary& s : summarise(records)) {
    out.row(s.law->info.name, sweep_name(options.sweep), describe(options.perturbation), s.runs, s.success.rate,
            s.success.low, s.success.high, s.median_iterations, s.median_path_ratio);
  }
}

void print_table(std::ostream& out, const DomainOptions& options, const std::vector<DomainRecord>& records) {
  out << "sweep " << sweep_name(options.sweep) << ", perturbation: " << describe(options.perturbation) << ", "
      << options.samples << " samples, seed " << options.seed << "\n";
  out << "law              success   95% Wilson       median iter  median path ratio\n";
  for (const LawSummary& s : summarise(records)) {
    char line[160];
    std::snprintf(line, sizeof line, "%-15s %6.1f %%  [%5.1f, %5.1f] %%  %11.0f  %17.4f\n", std::string(s.law->info.name).c_str(),
                  100.0 * s.success.rate, 100.0 * s.success.low, 100.0 * s.success.high, s.median_iterations,
                  s.median_path_ratio);
    out << line;
  }
}

}  // namespace

int run_domain_command(int argc, const char* const* argv) {
  DomainOptions options;
  std::string csv, summary, sweep = "rz", laws, depth;
  FlagParser flags("esm-experiment domain",
                   "Monte Carlo convergence domain: every law from random starts, with optional noise, depth "
                   "and calibration errors. Prints the success rate with its 95 % Wilson interval, the median "
                   "iterations and the median path ratio of each law.");
  flags.add("sweep", "rz, rotation, translation or combined", sweep);
  flags.add("laws", "comma-separated law names (default: every law)", laws);
  int samples = static_cast<int>(options.samples);
  flags.add("samples", "starts per sweep", samples);
  std::int64_t seed = static_cast<std::int64_t>(options.seed);
  flags.add("seed", "random seed: the same seed gives the same CSV", seed);
  flags.add("noise-px", "pixel noise sigma on the measured features (px)", options.perturbation.noise_px);
  flags.add("depth-scale", "factor on every depth the law uses", options.perturbation.depth_scale);
  flags.add("depth", "'desired' to use each point's desired depth at every pose", depth);
  flags.add("focal-error", "relative error of the law's focal length, e.g. 0.05", options.perturbation.focal_error);
  flags.add("principal-error", "error of the law's principal point (px)", options.perturbation.principal_error_px);
  flags.add("max-angle", "largest initial rotation (rad); 0: pi for rz, 120 deg otherwise", options.max_angle);
  flags.add("max-offset", "largest initial offset, as a fraction of the target distance", options.max_offset_ratio);
  flags.add("tol-px", "converged below this RMS pixel error", options.tolerance_px);
  flags.add("max-iter", "iterations before a run counts as not converged", options.max_iterations);
  flags.add("gain", "lambda (1/s)", options.servo.gain.constant);
  flags.add("dt", "period of a step (s)", options.servo.period);
  flags.add("threads", "worker threads (0: one per core)", options.threads);
  flags.add("csv", "write one row per sample and law to FILE", csv);
  flags.add("summary", "write the table above as CSV to FILE", summary);
  if (const auto exit = flags.parse(argc, argv)) return *exit;

  try {
    const auto parsed_sweep = sweep_from_name(sweep);
    if (!parsed_sweep) throw std::invalid_argument("unknown sweep '" + sweep + "' (rz, rotation, translation, combined)");
    options.sweep = *parsed_sweep;
    if (!laws.empty()) options.laws = laws_named(laws);
    if (!depth.empty() && depth != "desired") throw std::invalid_argument("--depth takes only 'desired'");
    options.perturbation.use_desired_depth = depth == "desired";
    if (seed < 0) throw std::invalid_argument("--seed must be non-negative");
    options.seed = static_cast<std::uint64_t>(seed);
    options.samples = samples;
    validate(options);
  } catch (const std::invalid_argument& e) {
    std::cerr << "esm-experiment domain: " << e.what() << "\n";
    return 2;
  }

  const auto started = std::chrono::steady_clock::now();
  auto progress = [&, last = -1L](long done, long total) mutable {
    const long percent = 100 * done / total;
    if (percent == last) return;
    last = percent;
    std::cerr << "\r[domain] " << sweep_name(options.sweep) << ": " << done << "/" << total << " runs (" << percent << " %)"
              << std::flush;
  };
  const std::vector<DomainRecord> records = run_domain_study(options, progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cerr << "\r[domain] " << records.size() << " runs in " << std::fixed << std::setprecision(1) << seconds
            << " s" << std::defaultfloat << "            \n";

  print_table(std::cout, options, records);
  try {
    if (!csv.empty()) write_csv(csv, options, records);
    if (!summary.empty()) write_summary(summary, options, records);
  } catch (const std::runtime_error& e) {
    std::cerr << "esm-experiment domain: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace esm
