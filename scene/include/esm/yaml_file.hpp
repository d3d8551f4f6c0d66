#pragma once
// Opening a YAML file that may be hostile with cv::FileStorage.
//
// OpenCV 4.6's YAML parser is not safe on malformed text: on "%YAML:1.0\n a: 1\nb  -c\n" (a root
// collection that ends before the text does, then a line starting with '-') its stream loop never
// advances and never returns (fuzz_scene found it), and it recurses once per nesting level. So the
// text is first read through read_text_file (bounded, no NUL) and parsed by libyaml, a small and
// fuzzed YAML 1.1 parser; only one well-formed document whose root is a block mapping with its keys
// in the first column (so that OpenCV's root ends where the text does), without aliases and at most
// kMaxYamlDepth deep, reaches OpenCV, which then parses the same bytes from memory.

#include <filesystem>
#include <string>

#include <opencv2/core/persistence.hpp>

namespace esm {

// Far deeper than any file here (a scene is 3 levels deep).
inline constexpr int kMaxYamlDepth = 32;

// An open cv::FileStorage over `text`, or std::runtime_error saying what is wrong and where
// (line:column). OpenCV's header line "%YAML:1.0", which is not YAML, is accepted.
cv::FileStorage parse_yaml_text(const std::string& text);

// parse_yaml_text(read_text_file(path)). The messages do not repeat the path.
cv::FileStorage open_yaml_file(const std::filesystem::path& path);

}  // namespace esm
