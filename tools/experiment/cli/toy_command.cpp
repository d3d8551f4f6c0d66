#include <optional>
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "esm/least_squares_laws.hpp"
#include "esm/toy_problem.hpp"
#include "esm/csv_writer.hpp"
#include "io.hpp"

namespace esm::cli {
namespace {

void write_grid(const std::string& path) {
  CsvWriter out(path, {"x", "y", "cost"});
  constexpr int kSteps = 161;
  for (int i = 0; i < kSteps; ++i) {
    for (int j = 0; j < kSteps; ++j) {
      const Eigen::Vector2d x(-2.0 + 4.0 * j / (kSteps - 1), -2.0 + 4.0 * i / (kSteps - 1));
      out.row(x.x(), x.y(), toy_cost(x));
    }
  }
}

}  // namespace

int toy_command(int argc, const char* const* argv) {
  ToyRunOptions options;
  const Law<2>* given = nullptr;  // by --law; otherwise ToyRunOptions's default
  bool all = false;
  std::string csv_path, grid_path;
  FlagParser flags("esm-experiment toy",
                   "The 2-D example of Sec. V: s(x) quadratic in x, x1 = (0.1, 0.2), four starts (+-1.5, +-1.5).");
  flags.add_custom("law", "NAME", "the law to run", std::string(options.law->info.name),
                   [&given](std::string_view name) { given = &law_named<2>(name); });
  flags.add_switch("all", "run every law", all);
  flags.add("gain", "the step x <- x - lambda d", options.gain, "LAMBDA");
  flags.add("max-iter", "the most steps", options.max_iterations);
  flags.add("tol", "converged when |s(x) - s(x1)| < E", options.tolerance, "E");
  flags.add("csv",
            "the paths: law,start,iter,x,y,cost; start 0..3 is (-1.5,-1.5), (-1.5,1.5), (1.5,-1.5), (1.5,1.5)",
            csv_path, "FILE");
  flags.add("grid", "the cost over [-2, 2]^2 for the isolines: x,y,cost", grid_path, "FILE");
  if (const auto exit = flags.parse(argc, argv)) return *exit;
  if (all && given != nullptr) throw std::invalid_argument("give --law or --all, not both");
  if (!(options.gain > 0.0)) throw std::invalid_argument("--gain must be positive");
  if (options.max_iterations < 0) throw std::invalid_argument("--max-iter must be non-negative");
  if (!(options.tolerance > 0.0)) throw std::invalid_argument("--tol must be positive");

  std::vector<const Law<2>*> chosen;
  if (all) {
    for (const Law<2>& law : laws<2>()) chosen.push_back(&law);
  } else {
    chosen.push_back(given != nullptr ? given : options.law);
  }
  std::optional<CsvWriter> csv;
  if (!csv_path.empty()) csv.emplace(csv_path, std::initializer_list<std::string_view>{"law", "start", "iter", "x", "y", "cost"});
  if (!grid_path.empty()) write_grid(grid_path);

  std::cout << std::left << std::setw(16) << "law" << std::setw(14) << "start" << std::setw(11) << "converged"
            << std::setw(8) << "steps" << std::setw(12) << "path" << "failure\n";
  const auto starts = toy_starts();
  for (const Law<2>* law : chosen) {
    options.law = law;
    for (std::size_t s = 0; s < starts.size(); ++s) {
      std::vector<Eigen::Vector2d> path;
      const ToyResult result = run_toy(starts[s], options, &path);
      if (csv) {
        for (std::size_t k = 0; k < path.size(); ++k) csv->row(law->info.name, s, k, path[k].x(), path[k].y(), toy_cost(path[k]));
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
