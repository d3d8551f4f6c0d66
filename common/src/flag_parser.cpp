#include "esm/flag_parser.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace esm {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

template <typename T>
T parse_number(std::string_view text) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) {
    const char* what = std::is_integral_v<T> ? "' is not an integer" : "' is not a number";
    throw std::invalid_argument("'" + std::string(text) + what);
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) throw std::invalid_argument("'" + std::string(text) + "' is not finite");
  }
  return value;
}

bool parse_bool(std::string_view text) {
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  throw std::invalid_argument("'" + std::string(text) + "' is not true or false");
}

template <typename T>
std::string shown(const T& value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

}  // namespace

FlagParser::FlagParser(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

void FlagParser::add(std::string name, std::string help, double& target, std::string value_name) {
  add_custom(std::move(name), std::move(value_name), std::move(help), shown(target),
             [&target](std::string_view v) { target = parse_number<double>(v); });
}

void FlagParser::add(std::string name, std::string help, float& target, std::string value_name) {
  add_custom(std::move(name), std::move(value_name), std::move(help), shown(target),
             [&target](std::string_view v) { target = parse_number<float>(v); });
}

void FlagParser::add(std::string name, std::string help, std::span<double> target, std::string value_name) {
  std::string shown_default;
  for (const double v : target) shown_default.append(shown_default.empty() ? "" : ",").append(shown(v));
  add_custom(std::move(name), std::move(value_name), std::move(help), std::move(shown_default), [target](std::string_view v) {
    const std::vector<double> numbers = parse_numbers(v, target.size());
    std::copy(numbers.begin(), numbers.end(), target.begin());
  });
}

void FlagParser::add_positional(std::string value_name, std::string help, std::vector<std::string>& target) {
  positional_ = Positional{std::move(value_name), std::move(help), &target};
}

void FlagParser::add(std::string name, std::string help, int& target, std::string value_name) {
  add_custom(std::move(name), std::move(value_name), std::move(help), shown(target),
             [&target](std::string_view v) { target = parse_number<int>(v); });
}

void FlagParser::add(std::string name, std::string help, std::int64_t& target, std::string value_name) {
  add_custom(std::move(name), std::move(value_name), std::move(help), shown(target),
             [&target](std::string_view v) { target = parse_number<std::int64_t>(v); });
}

void FlagParser::add(std::string name, std::string help, std::string& target, std::string value_name) {
  add_custom(std::move(name), std::move(value_name), std::move(help), target.empty() ? std::string() : target,
             [&target](std::string_view v) { target = std::string(v); });
}

void FlagParser::add_switch(std::string name, std::string help, bool& target) {
  add_custom(std::move(name), "", std::move(help), target ? "on" : "",
             [&target](std::string_view v) { target = v.empty() || parse_bool(v); });
  flags_.back().is_switch = true;
}

void FlagParser::add_custom(std::string name, std::string value_name, std::string help, std::string shown_default,
                            std::function<void(std::string_view)> set) {
  flags_.push_back({std::move(name), std::move(value_name), std::move(help), std::move(shown_default), false,
                    std::move(set)});
}

FlagParser::Flag* FlagParser::find(std::string_view name) {
  for (Flag& f : flags_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

void FlagParser::apply(Flag& flag, std::string_view value, std::string_view where) {
  try {
    flag.set(value);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string(where) + "--" + flag.name + ": " + e.what());
  }
}

void FlagParser::apply_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read the configuration file '" + path + "'");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::string_view text = line;
    text = trim(text.substr(0, text.find('#')));
    if (text.empty()) continue;
    const auto colon = text.find_first_of(":=");
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (colon == std::string_view::npos) throw std::invalid_argument(where + "expected 'name: value'");
    std::string_view name = trim(text.substr(0, colon));
    if (name.starts_with("--")) name.remove_prefix(2);
    std::string_view value = trim(text.substr(colon + 1));
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
    Flag* flag = find(name);
    if (flag == nullptr || flag->name == "config") {
      throw std::invalid_argument(where + "unknown setting '" + std::string(name) + "'");
    }
    apply(*flag, value, where);
  }
}

std::optional<int> FlagParser::parse(int argc, const char* const* argv) {
  struct Setting {
    Flag* flag;
    std::string value;
  };
  std::vector<Setting> settings;
  std::vector<std::string> positionals;
  std::string config_file;
  try {
    for (int i = 1; i < argc; ++i) {
      std::string_view arg = argv[i];
      if (arg == "-h" || arg == "--help") {
        print_usage(std::cout);
        return 0;
      }
      if (!arg.starts_with("--")) {
        if (!positional_) throw std::invalid_argument("unexpected argument '" + std::string(arg) + "'");
        positionals.emplace_back(arg);
        continue;
      }
      arg.remove_prefix(2);
      std::optional<std::string_view> value;
      if (const auto eq = arg.find('='); eq != std::string_view::npos) {
        value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
      }
      if (arg == "config") {
        if (!value) {
          if (i + 1 >= argc) throw std::invalid_argument("--config needs a file");
          value = argv[++i];
        }
        config_file = std::string(*value);
        continue;
      }
      Flag* flag = find(arg);
      if (flag == nullptr) throw std::invalid_argument("unknown flag --" + std::string(arg));
      if (!value && !flag->is_switch) {
        if (i + 1 >= argc) throw std::invalid_argument("--" + flag->name + " needs a value");
        value = argv[++i];
      }
      settings.push_back({flag, std::string(value.value_or(""))});
    }
    if (!config_file.empty()) apply_file(config_file);
    for (Setting& s : settings) apply(*s.flag, s.value, "");
    if (positional_) *positional_->target = std::move(positionals);
  } catch (const std::exception& e) {
    std::cerr << program_ << ": " << e.what() << "\n(see " << program_ << " --help)\n";
    return 2;
  }
  return std::nullopt;
}

void FlagParser::print_usage(std::ostream& out) const {
  out << "Usage: " << program_ << " [--config FILE] [FLAGS]" << (positional_ ? " " + positional_->value_name + "..." : "")
      << "\n" << summary_ << "\n\n";
  if (positional_) out << std::left << std::setw(30) << "  " + positional_->value_name + "..." << positional_->help << "\n\n";
  out << "Flags:\n";
  for (const Flag& f : flags_) {
    std::string left = "  --" + f.name + (f.value_name.empty() ? "" : " " + f.value_name);
    out << std::left << std::setw(30) << left << (left.size() >= 30 ? "\n" + std::string(30, ' ') : "") << f.help;
    if (!f.shown_default.empty()) out << " (default " << f.shown_default << ")";
    out << "\n";
  }
  out << std::left << std::setw(30) << "  --config FILE"
      << "read 'name: value' lines first; flags override them\n"
      << std::setw(30) << "  -h, --help" << "show this help\n";
}

std::vector<double> parse_numbers(std::string_view text, std::size_t count) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto next = text.find_first_of(", []", pos);
    const std::string_view item = trim(text.substr(pos, next == std::string_view::npos ? next : next - pos));
    if (!item.empty()) out.push_back(parse_number<double>(item));
    if (next == std::string_view::npos) break;
    pos = next + 1;
  }
  if (out.size() != count) {
    throw std::invalid_argument("expected " + std::to_string(count) + " numbers separated by commas, got " +
                                std::to_string(out.size()) + " in '" + std::string(text) + "'");
  }
  return out;
}

}  // namespace esm
