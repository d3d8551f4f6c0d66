#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "esm/toy_problem.hpp"
#include "io.hpp"

namespace esm::cli {
namespace {

constexpr FlagSpec kFlags[] = {
    {"law", "NAME", "the law to run (default pmj)"},
    {"all", "", "run every law"},
    {"gain", "LAMBDA", "the step x <- x - lambda d (default 0.1)"},
    {"max-iter", "N", "the most steps (default 1000)"},
    {"tol", "E", "converged when |s(x) - s(x1)| < E (default 1e-10)"},
    {"csv", "FILE", "the paths: law,start,iter,x,y,cost; start 0..3 is (-1.5,-1.5), (-1.5,1.5), (1.5,-1.5), (1.5,1.5)"},
    {"grid", "FILE", "the cost over [-2, 2]^2 for the isolines: x,y,cost"},
};
constexpr Command kCommand{"toy",
                           "The 2-D example of Sec. V: s(x) quadratic in x, x1 = (0.1, 0.2), four starts (+-1.5, +-1.5).",
                           kFlags};

void write_grid(const std::string& path) {
  std::ofstream out = open_output(path);
  out << "x,y,cost\n";
  constexpr int kSteps = 161;
  for (int i = 0; i < kSteps; ++i) {
    for (int j = 0; j < kSteps; ++j) {
      const Eigen::Vector2d x(-2.0 + 4.0 * j / (kSteps - 1), -2.0 + 4.0 * i / (kSteps - 1));
      out << x.x() << ',' << x.y() << ',' << toy_cost(x) << '\n';
    }
  }
}

}  // namespace

int toy_command(std::span<const char* const> args) {
  const Flags flags(kCommand, args);
  if (flags.help()) {
    print_help(std::cout, kCommand);
    return 0;
  }
  if (flags.has("all") && flags.has("law")) throw UsageError("give --law or --all, not both");
  ToyRunOptions options;
  options.gain = flags.number("gain", options.gain);
  options.max_iterations = flags.integer("max-iter", options.max_iterations);
  options.tolerance = flags.number("tol", options.tolerance);
  if (!(options.gain > 0.0)) throw UsageError("--gain must be positive");
  if (options.max_iterations < 0) throw UsageError("--max-iter must be non-negative");
  if (!(options.tolerance > 0.0)) throw UsageError("--tol must be positive");

  std::vector<const Law<2>*> chosen;
  if (flags.has("all")) {
    for (const Law<2>& law : laws<2>()) chosen.push_back(&law);
  } else {
    chosen.push_back(&toy_law(flags.text("law", "pmj")));
  }
  std::ofstream csv;
  if (const auto path = flags.text("csv")) {
    csv = open_output(*path);
    csv << "law,start,iter,x,y,cost\n";
  }
  if (const auto path = flags.text("grid")) write_grid(*path);

  std::cout << std::left << std::setw(16) << "law" << std::setw(14) << "start" << std::setw(11) << "converged"
            << std::setw(8) << "steps" << std::setw(12) << "path" << "failure\n";
  const auto starts = toy_starts();
  for (const Law<2>* law : chosen) {
    options.law = law;
    for (std::size_t s = 0; s < starts.size(); ++s) {
      std::vector<Eigen::Vector2d> path;
      const ToyResult result = run_toy(starts[s], options, &path);
      if (csv.is_open()) {
        for (std::size_t k = 0; k < path.size(); ++k) {
          csv << law->info.name << ',' << s << ',' << k << ',' << path[k].x() << ',' << path[k].y() << ','
              << toy_cost(path[k]) << '\n';
        }
      }
      std::ostringstream start;
      start << '(' << starts[s].x() << ',' << starts[s].y() << ')';
      std::cout << std::setw(16) << law->info.name << std::setw(14) << start.str() << std::setw(11)
                << (result.converged ? "yes" : "no") << std::setw(8) << result.iterations << std::setw(12)
                << std::setprecision(4) << result.path_length << failure_name(result.failure) << '\n';
    }
  }
  return 0;
}

}  // namespace esm::cli
