#include "flags.hpp"

#include <cmath>
#include <initializer_list>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace esm::cli {
namespace {

// Joined with append: GCC 12 warns wrongly (-Wrestrict) about "literal" + std::string chains.
std::string join(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (const std::string_view part : parts) out.append(part);
  return out;
}

const FlagSpec* find(const Command& command, std::string_view name) {
  if (name == "help") {
    static constexpr FlagSpec kHelp{"help", "", "show this help"};
    return &kHelp;
  }
  for (const FlagSpec& flag : command.flags) {
    if (flag.name == name) return &flag;
  }
  return nullptr;
}

double parse_number(std::string_view flag, std::string_view text) {
  const std::string s(text);
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(value)) {
    throw UsageError(join({"--", flag, ": '", s, "' is not a finite number"}));
  }
  return value;
}

std::vector<std::string> split(std::string_view text) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in{std::string(text)};
  while (std::getline(in, part, ',')) parts.push_back(part);
  return parts;
}

}  // namespace

void print_help(std::ostream& out, const Command& command) {
  out << "Usage: esm-experiment " << command.name << " [FLAGS]\n\n" << command.summary << "\n\nFlags:\n";
  for (const FlagSpec& flag : command.flags) {
    const std::string head = join({"--", flag.name, flag.value_name.empty() ? "" : " ", flag.value_name});
    out << "  " << std::left << std::setw(26) << head << " " << flag.help << "\n";
  }
  out << "  " << std::left << std::setw(26) << "--help" << " show this help\n";
}

Flags::Flags(const Command& command, std::span<const char* const> args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string_view arg = args[i];
    if (!arg.starts_with("--")) throw UsageError(join({"unexpected argument '", arg, "'"}));
    arg.remove_prefix(2);
    std::optional<std::string> value;
    if (const auto eq = arg.find('='); eq != std::string_view::npos) {
      value = std::string(arg.substr(eq + 1));
      arg = arg.substr(0, eq);
    }
    const FlagSpec* flag = find(command, arg);
    if (flag == nullptr) {
      throw UsageError(join({"unknown flag --", arg, " (see esm-experiment ", command.name, " --help)"}));
    }
    if (flag->value_name.empty()) {
      if (value) throw UsageError(join({"--", arg, " takes no value"}));
      values_[std::string(arg)] = "";
      continue;
    }
    if (!value) {
      if (i + 1 >= args.size()) throw UsageError(join({"--", arg, " needs a value (", flag->value_name, ")"}));
      value = args[++i];
    }
    values_[std::string(arg)] = *value;
  }
}

bool Flags::has(std::string_view name) const { return values_.find(name) != values_.end(); }

std::optional<std::string> Flags::text(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Flags::text(std::string_view name, std::string_view fallback) const {
  return text(name).value_or(std::string(fallback));
}

double Flags::number(std::string_view name, double fallback) const {
  const auto value = text(name);
  return value ? parse_number(name, *value) : fallback;
}

int Flags::integer(std::string_view name, int fallback) const {
  const double value = number(name, fallback);
  if (value != std::floor(value) || std::abs(value) > 2e9) {
    throw UsageError(join({"--", name, ": expected an integer"}));
  }
  return static_cast<int>(value);
}

std::vector<double> Flags::numbers(std::string_view name, std::size_t count, std::vector<double> fallback) const {
  const auto value = text(name);
  if (!value) return fallback;
  std::vector<double> out;
  for (const std::string& part : split(*value)) out.push_back(parse_number(name, part));
  if (count != 0 && out.size() != count) {
    throw UsageError(join({"--", name, ": expected ", std::to_string(count), " comma-separated numbers"}));
  }
  return out;
}

std::vector<std::string> Flags::list(std::string_view name, std::vector<std::string> fallback) const {
  const auto value = text(name);
  return value ? split(*value) : fallback;
}

std::string law_names() {
  std::string names;
  for (const Law<6>& law : laws<6>()) names = join({names, names.empty() ? "" : ", ", law.info.name});
  return names;
}

const Law<6>& camera_law(std::string_view name) {
  if (const Law<6>* law = find_law<6>(name)) return *law;
  throw UsageError(join({"unknown law '", name, "'; the laws are ", law_names()}));
}

const Law<2>& toy_law(std::string_view name) {
  if (const Law<2>* law = find_law<2>(name)) return *law;
  throw UsageError(join({"unknown law '", name, "'; the laws are ", law_names()}));
}

}  // namespace esm::cli
