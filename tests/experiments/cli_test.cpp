// The esm-experiment binary as a user runs it: its JSON summary and its errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <sys/wait.h>

namespace {

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

Outcome run(const std::string& arguments) {
  const std::string command = std::string(ESM_EXPERIMENT_BINARY) + " " + arguments + " 2>&1";
  Outcome outcome;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return outcome;
  char buffer[4096];
  while (const std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) outcome.output.append(buffer, n);
  const int status = pclose(pipe);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The value of a top-level field of a flat JSON object, as its text.
std::string field(const std::string& json, const std::string& name) {
  const std::regex pattern("\"" + name + "\": (\"[^\"]*\"|[^,}]+)");
  std::smatch match;
  return std::regex_search(json, match, pattern) ? match[1].str() : "<missing>";
}

std::filesystem::path temporary(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("esm_cli_test_" + std::to_string(getpid()) + "_" + name);
}

TEST(ExperimentCli, IbvsWritesTheSummaryOfTheRun) {
  const auto json = temporary("summary.json");
  const Outcome outcome = run("ibvs --law mjp --start 0.05,-0.02,0.1,0.05,0.05,0.6 --json " + json.string());
  ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
  const std::string summary = read(json);
  std::filesystem::remove(json);
  EXPECT_EQ(field(summary, "law"), "\"mjp\"");
  EXPECT_EQ(field(summary, "converged"), "true");
  EXPECT_EQ(field(summary, "failure"), "\"\"");
  const int iterations = std::stoi(field(summary, "iterations"));
  EXPECT_GT(iterations, 0);
  EXPECT_LT(std::stod(field(summary, "final_error")), 1e-6);
  EXPECT_GE(std::stod(field(summary, "max_abs_tz")), 0.1);
  EXPECT_GT(std::stod(field(summary, "path_length")), 0.0);
  EXPECT_NE(outcome.output.find("after " + std::to_string(iterations) + " steps"), std::string::npos) << outcome.output;
}

TEST(ExperimentCli, MissingPointsFileIsAClearError) {
  const Outcome outcome = run("ibvs --points /no/such/points.csv");
  EXPECT_NE(outcome.exit_code, 0);
  EXPECT_NE(outcome.output.find("cannot open points file '/no/such/points.csv'"), std::string::npos) << outcome.output;
}

TEST(ExperimentCli, BadPointsRowNamesTheLine) {
  const auto points = temporary("points.csv");
  std::ofstream(points) << "X,Y,Z\n0,0,1\n0.1,0.1\n";
  const Outcome outcome = run("ibvs --points " + points.string());
  std::filesystem::remove(points);
  EXPECT_NE(outcome.exit_code, 0);
  EXPECT_NE(outcome.output.find(points.string() + ":3"), std::string::npos) << outcome.output;
}

TEST(ExperimentCli, UnknownFlagsAndLawsAreUsageErrors) {
  // Each message names what was wrong.
  const std::pair<std::string, std::string> cases[] = {{"ibvs --no-such-flag", "unknown flag --no-such-flag"},
                                                       {"ibvs --law no-such-law", "unknown law 'no-such-law'"},
                                                       {"toy --gain fast", "--gain: 'fast'"},
                                                       {"sweep", "--out DIR is required"}};
  for (const auto& [arguments, message] : cases) {
    const Outcome outcome = run(arguments);
    EXPECT_EQ(outcome.exit_code, 2) << arguments;
    EXPECT_NE(outcome.output.find(message), std::string::npos) << arguments << ": " << outcome.output;
  }
}

}  // namespace
