#include "esm/csv_writer.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace esm {

CsvWriter::CsvWriter(const std::filesystem::path& path, std::string_view header_line) : path_(path) {
  std::error_code ignored;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ignored);
  out_.open(path);
  if (!out_) throw std::runtime_error("cannot write '" + path.string() + "'");
  out_ << header_line << '\n';
}

CsvWriter::CsvWriter(const std::filesystem::path& path, std::initializer_list<std::string_view> header)
    : CsvWriter(path, [&header] {
        std::string line;
        for (const std::string_view column : header) line.append(line.empty() ? "" : ",").append(column);
        return line;
      }()) {}

void CsvWriter::write(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  out_ << buffer;
}

void CsvWriter::write(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    out_ << text;
    return;
  }
  out_ << '"';
  for (const char c : text) out_ << (c == '"' ? "\"\"" : std::string_view(&c, 1));
  out_ << '"';
}

}  // namespace esm
