#include "esm/flag_parser.hpp"

#include <charconv>
#include <set>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "esm/process_clock.hpp"
#include "esm/text_file.hpp"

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

namespace {

// "name: value" or "name = value" lines, '#' comments, optional quotes around the value, as the
// configuration files of the processes have always been written; CLI11 then applies the items with
// the same rules as flags. A key given twice is refused rather than silently taking the last value.
class NameValueConfig : public CLI::ConfigBase {
 public:
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    std::vector<CLI::ConfigItem> items;
    std::set<std::string> seen;
    std::string line;
    for (int number = 1; std::getline(input, line); ++number) {
      std::string_view text = line;
      text = trim(text.substr(0, text.find('#')));
      if (text.empty()) continue;
      const auto separator = text.find_first_of(":=");
      const std::string where = "line " + std::to_string(number) + ": ";
      if (separator == std::string_view::npos) throw CLI::ConfigError(where + "expected 'name: value'");
      std::string_view name = trim(text.substr(0, separator));
      if (name.starts_with("--")) name.remove_prefix(2);
      std::string_view value = trim(text.substr(separator + 1));
      if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
      if (!seen.insert(std::string(name)).second) {
        throw CLI::ConfigError(where + "'" + std::string(name) + "' is set twice in the file");
      }
      CLI::ConfigItem item;
      item.name = std::string(name);
      item.inputs = {std::string(value)};
      items.push_back(std::move(item));
    }
    return items;
  }
};

}  // namespace

FlagParser::~FlagParser() = default;
FlagParser::FlagParser(FlagParser&&) noexcept = default;
FlagParser& FlagParser::operator=(FlagParser&&) noexcept = default;

// A fresh CLI11 application over the declared flags, so that parse() can be called again.
std::unique_ptr<CLI::App> FlagParser::command_line(std::vector<std::string>& positionals) const {
  auto app = std::make_unique<CLI::App>(summary_, program_);
  app->set_help_flag();  // usage comes from print_usage, in the project's own layout
  app->config_formatter(std::make_shared<NameValueConfig>());
  app->allow_config_extras(CLI::config_extras_mode::error);
  app->set_config("--config", "", "configuration file")
      ->check(CLI::Validator(
          [](const std::string& path) {
            try {
              check_text_file(path);
            } catch (const std::runtime_error& e) {
              return "'" + path + "': " + e.what();
            }
            return std::string();
          },
          "FILE"))
      ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  for (const Flag& f : flags_) {
    CLI::Option* option = f.is_switch ? app->add_flag("--" + f.name, f.help) : app->add_option("--" + f.name, f.help);
    option->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  }
  if (positional_) app->add_option(positional_->value_name, positionals, positional_->help);
  return app;
}

std::optional<int> FlagParser::parse(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      print_usage(std::cout);
      return 0;
    }
  }
  std::vector<std::string> positionals;
  const std::unique_ptr<CLI::App> app = command_line(positionals);
  try {
    app->parse(argc, argv);
    for (Flag& f : flags_) {
      const CLI::Option* option = app->get_option("--" + f.name);
      if (option->count() == 0) continue;
      const std::string value = f.is_switch ? (option->as<bool>() ? "true" : "false") : option->results().back();
      try {
        f.set(value);
      } catch (const std::exception& e) {
        throw std::invalid_argument("--" + f.name + ": " + e.what());
      }
    }
    if (positional_) *positional_->target = std::move(positionals);
    // Every binary parses its flags first: a bad clock offset stops it here, not at its first stamp.
    clock_offset_us();
  } catch (const CLI::ExtrasError&) {
    const std::string first = app->remaining().empty() ? std::string() : app->remaining().front();
    std::cerr << program_ << ": "
              << (first.starts_with("-") ? "unknown flag " + first : "unexpected argument '" + first + "'")
              << "\n(see " << program_ << " --help)\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    std::cerr << program_ << ": " << e.what() << "\n(see " << program_ << " --help)\n";
    return 2;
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
