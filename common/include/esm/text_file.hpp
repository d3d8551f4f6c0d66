#pragma once
// Reading a whole input file that may be hostile: a path to /dev/zero, a FIFO, a directory or a
// 10 GB file must get a clear refusal, not unbounded memory or a read that never ends. Every text
// file the project reads (scenes, calibrations, robot files, desired features, CSV inputs,
// configuration files) comes through here first.

#include <cstdint>
#include <filesystem>
#include <string>

namespace esm {

// Far above any real input (the largest, a hand-eye samples file of 10,000 poses, is ~2 MB).
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{16} << 20;

// Throws std::runtime_error, saying why, unless `path` names an existing regular file of at most
// kMaxTextFileBytes. The messages do not repeat the path: callers put it in their own context.
void check_text_file(const std::filesystem::path& path);

// check_text_file, then the whole content; also refuses a file holding a NUL byte (a binary file,
// or a text file damaged on disk), which no text format here allows.
std::string read_text_file(const std::filesystem::path& path);

}  // namespace esm
