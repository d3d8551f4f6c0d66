#pragma once
// The one CSV writer of the project: a header row, then rows whose numbers carry 17 significant
// digits (a double read back is the double written), integers as integers, strings quoted only when
// they hold a comma, a quote or a line break (RFC 4180), and non-finite numbers as nan/inf.

#include <concepts>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <ostream>
#include <string>
#include <string_view>

namespace esm {

class CsvWriter {
 public:
  // Writes into path, making its parent folders; throws std::runtime_error when it cannot.
  CsvWriter(const std::filesystem::path& path, std::initializer_list<std::string_view> header);
  CsvWriter(const std::filesystem::path& path, std::string_view header_line);

  template <typename... Fields>
  void row(const Fields&... fields) {
    bool first = true;
    ((write_separator(first), write(fields)), ...);
    out_ << '\n';
    ++rows_;
  }
  long rows() const { return rows_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_separator(bool& first) {
    if (!first) out_ << ',';
    first = false;
  }
  void write(double x);
  void write(float x) { write(static_cast<double>(x)); }
  void write(std::string_view text);
  void write(const std::string& text) { write(std::string_view(text)); }
  void write(const char* text) { write(std::string_view(text)); }
  void write(bool b) { out_ << (b ? 1 : 0); }
  template <std::integral Integer>
    requires(!std::same_as<Integer, bool>)
  void write(Integer i) {
    out_ << static_cast<long long>(i);
  }

  std::filesystem::path path_;
  std::ofstream out_;
  long rows_ = 0;
};

}  // namespace esm
