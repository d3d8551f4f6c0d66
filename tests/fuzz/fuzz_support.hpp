#pragma once
// Shared by the libFuzzer targets: bytes as a span, and bytes as a file for the readers that take a
// path (one file per process, rewritten on every input).

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>

namespace esm::fuzz {

inline std::span<const std::uint8_t> bytes(const std::uint8_t* data, std::size_t size) { return {data, size}; }

inline std::string as_file(const std::uint8_t* data, std::size_t size, const char* suffix) {
  static const std::string path = "/tmp/esm_fuzz_" + std::to_string(::getpid()) + suffix;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file != nullptr) {
    std::fwrite(data, 1, size, file);
    std::fclose(file);
  }
  return path;
}

}  // namespace esm::fuzz
