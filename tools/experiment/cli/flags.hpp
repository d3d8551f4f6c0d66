#pragma once
// The flags of one esm-experiment subcommand: "--name value", "--name=value" and switches "--name".
// Every flag is declared with its help; anything else is an error, reported by UsageError.

#include <iosfwd>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "esm/least_squares_laws.hpp"

namespace esm::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FlagSpec {
  std::string_view name;        // without the dashes
  std::string_view value_name;  // empty for a switch
  std::string_view help;        // ends with the default, if any
};

struct Command {
  std::string_view name;
  std::string_view summary;
  std::span<const FlagSpec> flags;
};

void print_help(std::ostream& out, const Command& command);

class Flags {
 public:
  // Throws UsageError for an undeclared flag, a missing value or a stray argument.
  Flags(const Command& command, std::span<const char* const> args);

  bool help() const { return has("help"); }
  bool has(std::string_view name) const;
  std::string text(std::string_view name, std::string_view fallback) const;
  std::optional<std::string> text(std::string_view name) const;
  double number(std::string_view name, double fallback) const;
  int integer(std::string_view name, int fallback) const;
  // "a,b,c" as exactly `count` numbers (any count when count is 0).
  std::vector<double> numbers(std::string_view name, std::size_t count, std::vector<double> fallback) const;
  std::vector<std::string> list(std::string_view name, std::vector<std::string> fallback) const;

 private:
  std::map<std::string, std::string, std::less<>> values_;
};

// The law of that name, or a UsageError listing the names.
const Law<6>& camera_law(std::string_view name);
const Law<2>& toy_law(std::string_view name);
std::string law_names();

}  // namespace esm::cli
