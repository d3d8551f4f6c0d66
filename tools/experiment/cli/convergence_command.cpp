#include <optional>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "esm/least_squares_laws.hpp"
#include "esm/convergence_experiment.hpp"
#include "esm/convergence_order.hpp"
#include "esm/csv_writer.hpp"
#include "io.hpp"

namespace esm::cli {
namespace {

std::string order_text(const std::optional<double>& order) {
  if (!order) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << *order;
  return out.str();
}

}  // namespace

int convergence_command(int argc, const char* const* argv) {
  IbvsScenario scenario = convergence_scenario();
  std::vector<const Law<6>*> chosen;
  for (const Law<6>& law : laws<6>()) chosen.push_back(&law);
  IbvsRunOptions options = convergence_run_options();
  std::string points, csv_path;
  FlagParser flags("esm-experiment convergence",
                   "The steps each law needs to reach |Delta s| < 1e-12 with full steps (lambda = 1, dt = 1, no "
                   "saturation), and the order q of convergence estimated from the last errors above 1e-14 as q = "
                   "log(e[k+1]/e[k]) / log(e[k]/e[k-1]). Prints a Markdown table.");
  add_start_flag(flags, "the start", "0.02,-0.01,0.03,0.02,-0.03,0.785398: rz = pi/4 and a small offset",
                 scenario.start);
  flags.add_custom("laws", "A,B,...", "the laws", "all",
                   [&chosen](std::string_view list) { chosen = laws_named(list); });
  flags.add("max-iter", "the most steps", options.max_iterations);
  flags.add("tol", "converged when |Delta s| < E", options.tolerance, "E");
  add_points_flag(flags, points);
  flags.add("csv", "the error sequences: law,iter,error_norm", csv_path, "FILE");
  if (const auto exit = flags.parse(argc, argv)) return *exit;
  if (options.max_iterations < 0 || !(options.tolerance > 0.0)) throw std::invalid_argument("--max-iter and --tol must be positive");
  scenario.target = target_from(points);

  std::optional<CsvWriter> csv;
  if (!csv_path.empty()) csv.emplace(csv_path, std::initializer_list<std::string_view>{"law", "iter", "error_norm"});
  std::cout << "| law | paper | steps to 1e-12 | final error | order q | first errors |\n"
            << "|---|---|---|---|---|---|\n";
  std::vector<IbvsSample> trajectory;
  std::vector<double> errors;
  for (const Law<6>* law : chosen) {
    options.servo.law = law;
    const IbvsResult result = run_ibvs(scenario, options, &trajectory);
    if (result.failure == RunFailure::invalid_input) throw std::invalid_argument(result.message);
    errors.clear();
    for (const IbvsSample& s : trajectory) {
      errors.push_back(s.error_norm);
      if (csv) csv->row(law->info.name, s.iteration, s.error_norm);
    }
    std::ostringstream first;
    first << std::scientific << std::setprecision(1);
    for (std::size_t k = 0; k < std::min<std::size_t>(errors.size(), 5); ++k) first << (k ? ", " : "") << errors[k];
    std::ostringstream final_error;
    final_error << std::scientific << std::setprecision(1) << result.final_error;
    const std::string steps = result.converged ? std::to_string(result.iterations)
                                               : "no (" + std::string(failure_name(result.failure)) + " after " +
                                                     std::to_string(result.iterations) + ")";
    std::cout << "| " << law->info.name << " | " << law->info.equation << " | " << steps << " | " << final_error.str()
              << " | " << order_text(estimate_convergence_order(errors)) << " | " << first.str() << " |\n";
  }
  return 0;
}

}  // namespace esm::cli
