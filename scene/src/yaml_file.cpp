#include "esm/yaml_file.hpp"

#include <stdexcept>

#include <opencv2/core.hpp>
#include <yaml.h>

#include "esm/text_file.hpp"

namespace esm {
namespace {

class YamlParser {
 public:
  explicit YamlParser(const std::string& text) {
    if (!yaml_parser_initialize(&parser_)) throw std::runtime_error("libyaml could not start a parser");
    yaml_parser_set_input_string(&parser_, reinterpret_cast<const unsigned char*>(text.data()), text.size());
  }
  ~YamlParser() { yaml_parser_delete(&parser_); }
  YamlParser(const YamlParser&) = delete;
  YamlParser& operator=(const YamlParser&) = delete;

  // The next event; throws on a syntax error.
  struct Event {
    yaml_event_type_t type;
    bool block_mapping;
    std::size_t column;
  };
  Event next() {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser_, &event)) {
      const yaml_mark_t& mark = parser_.problem_mark;
      throw std::runtime_error("not valid YAML at line " + std::to_string(mark.line + 1) + ", column " +
                               std::to_string(mark.column + 1) + ": " +
                               (parser_.problem != nullptr ? parser_.problem : "syntax error"));
    }
    const Event out{event.type,
                    event.type == YAML_MAPPING_START_EVENT && event.data.mapping_start.style == YAML_BLOCK_MAPPING_STYLE,
                    event.start_mark.column};
    yaml_event_delete(&event);
    return out;
  }

 private:
  yaml_parser_t parser_{};
};

// libyaml does not know OpenCV's "%YAML:1.0" (nor "%YAML 1.0"): the line is blanked for it, so that
// its line and column numbers stay those of the file.
std::string for_libyaml(std::string text) {
  if (text.starts_with("%YAML")) {
    for (std::size_t i = 0; i < text.size() && text[i] != '\n'; ++i) text[i] = ' ';
  }
  return text;
}

void check_structure(const std::string& text) {
  const std::string checked = for_libyaml(text);
  YamlParser parser(checked);
  int documents = 0;
  int depth = 0;
  bool root = false;
  for (YamlParser::Event event = parser.next(); event.type != YAML_STREAM_END_EVENT; event = parser.next()) {
    // OpenCV's stream loop hangs when its root collection ends before the text does. A block
    // mapping whose keys start in the first column ends only where the document does.
    if (root && !(event.block_mapping && event.column == 0)) {
      throw std::runtime_error("must be a map of 'key: value' lines, the keys in the first column");
    }
    root = event.type == YAML_DOCUMENT_START_EVENT;
    switch (event.type) {
      case YAML_DOCUMENT_START_EVENT:
        if (++documents > 1) throw std::runtime_error("holds more than one YAML document");
        break;
      case YAML_MAPPING_START_EVENT:
      case YAML_SEQUENCE_START_EVENT:
        if (++depth > kMaxYamlDepth) {
          throw std::runtime_error("nests deeper than " + std::to_string(kMaxYamlDepth) + " levels");
        }
        break;
      case YAML_MAPPING_END_EVENT:
      case YAML_SEQUENCE_END_EVENT:
        --depth;
        break;
      case YAML_ALIAS_EVENT:
        throw std::runtime_error("uses a YAML alias (*name), which OpenCV does not read");
      default:
        break;
    }
  }
  if (documents == 0) throw std::runtime_error("is empty");
}

}  // namespace

cv::FileStorage parse_yaml_text(const std::string& text) {
  check_structure(text);
  // From memory, OpenCV tells YAML by its header alone (a file is also told by its name).
  const std::string with_header = text.starts_with("%YAML") ? text : "%YAML:1.0\n" + text;
  try {
    cv::FileStorage fs(with_header, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw std::runtime_error("OpenCV could not open it as YAML");
    return fs;
  } catch (const cv::Exception& e) {
    throw std::runtime_error("not a YAML file OpenCV reads: " + e.msg);
  }
}

cv::FileStorage open_yaml_file(const std::filesystem::path& path) { return parse_yaml_text(read_text_file(path)); }

}  // namespace esm
