// esm-experiment: the paper's experiments, headless and deterministic.
#include <iomanip>
#include <iostream>
#include <string>
#include <string_view>

#include "commands.hpp"
#include "esm/process_main.hpp"
#include "esm/domain_command.hpp"

namespace {

void usage(std::ostream& out) {
  out << "Usage: esm-experiment COMMAND [FLAGS]   (esm-experiment COMMAND --help for its flags)\n\n"
         "  toy          the 2-D example of Sec. V (Fig. 1)\n"
         "  ibvs         one visual-servoing run from a start pose\n"
         "  sweep        the advance/retreat study of Sec. VI (Figs. 2-5)\n"
         "  convergence  steps to 1e-12 and order of convergence of each law at lambda = 1\n"
         "  domain       Monte Carlo convergence domain of each law, with noise and calibration errors\n"
         "  domain-merge join the CSVs of a domain study's shards (domain --shard K/N) into the whole study's\n"
         "  laws         the laws, with their equations in the paper\n";
}

int laws_command() {
  std::cout << "| name | method | paper |\n|---|---|---|\n";
  for (const esm::Law<6>& law : esm::laws<6>()) {
    std::cout << "| `" << law.info.name << "` | " << law.info.method << " | " << law.info.equation << " |\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string_view command = argv[1];
  // Each subcommand sees its own name as argv[0], as FlagParser::parse expects.
  const std::string program = "esm-experiment " + std::string(command);
  return esm::run_main(program, [&]() -> int {
    if (command == "-h" || command == "--help" || command == "help") {
      usage(std::cout);
      return 0;
    }
    if (command == "toy") return esm::cli::toy_command(argc - 1, argv + 1);
    if (command == "ibvs") return esm::cli::ibvs_command(argc - 1, argv + 1);
    if (command == "sweep") return esm::cli::sweep_command(argc - 1, argv + 1);
    if (command == "convergence") return esm::cli::convergence_command(argc - 1, argv + 1);
    if (command == "laws") return laws_command();
    if (command == "domain") return esm::run_domain_command(argc - 1, argv + 1);
    if (command == "domain-merge") return esm::run_domain_merge_command(argc - 1, argv + 1);
    std::cerr << "esm-experiment: error: unknown command '" << command << "'\n";
    usage(std::cerr);
      return 2;
  });
}
