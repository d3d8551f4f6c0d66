// Opening YAML inputs (yaml_file.hpp): OpenCV's parser only ever sees one well-formed document, so
// the texts that hang or exhaust it are refused first, with the line and the reason.
#include <string>

#include <gtest/gtest.h>

#include "esm/yaml_file.hpp"

namespace esm {
namespace {

std::string refusal(const std::string& text) {
  try {
    (void)parse_yaml_text(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(YamlFile, ReadsOpenCvsOwnFilesWithTheirHeaderAndTags) {
  cv::FileStorage out(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  out << "camera_matrix" << cv::Mat(cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1));
  out << "image_width" << 640 << "name" << "a camera";
  const std::string written = out.releaseAndGetString();
  ASSERT_TRUE(written.starts_with("%YAML:1.0")) << written;

  const cv::FileStorage in = parse_yaml_text(written);
  cv::Mat K;
  in["camera_matrix"] >> K;
  EXPECT_EQ(K.at<double>(0, 2), 319.5);
  EXPECT_EQ(static_cast<int>(in["image_width"]), 640);
  EXPECT_EQ(static_cast<std::string>(in["name"]), "a camera");
  EXPECT_EQ(static_cast<int>(parse_yaml_text("# no header\nx: 3\n")["x"]), 3);
}

// fuzz_scene's hangs, reduced: OpenCV 4.6 loops forever on each inside cv::FileStorage's constructor.
// The first is not YAML (and its root is indented); the second is, a one-scalar document, which
// OpenCV reads as a map that ends on the first line.
TEST(YamlFile, TheTextsThatHangOpenCvAreRefused) {
  const std::string not_yaml = refusal("%YAML:1.0\n cy: 2\ns  -f\n");
  EXPECT_NE(not_yaml.find("keys in the first column"), std::string::npos) << not_yaml;
  EXPECT_NE(refusal("a: 1\n b: 2\n").find("not valid YAML at line 2"), std::string::npos);
  const std::string a_scalar = refusal("%YAML:1.0\n cy:$\ns  -f\n@");
  EXPECT_NE(a_scalar.find("must be a map"), std::string::npos) << a_scalar;
  EXPECT_NE(refusal("  a: 1\n  b: 2\n").find("keys in the first column"), std::string::npos);
  EXPECT_NE(refusal("{a: 1}\n").find("must be a map"), std::string::npos);
  EXPECT_NE(refusal("- 1\n- 2\n").find("must be a map"), std::string::npos);
}

TEST(YamlFile, RefusesWhatOpenCvCannotReadSafely) {
  EXPECT_NE(refusal("").find("is empty"), std::string::npos);
  EXPECT_NE(refusal("# only a comment\n").find("is empty"), std::string::npos);
  EXPECT_NE(refusal("a: 1\n---\nb: 2\n").find("more than one YAML document"), std::string::npos);
  EXPECT_NE(refusal("a: &x [1, 2]\nb: *x\n").find("alias"), std::string::npos);
  EXPECT_NE(refusal("a: [1, 2\n").find("not valid YAML"), std::string::npos);
  std::string deep = "x: ";
  for (int i = 1; i <= kMaxYamlDepth; ++i) deep += "[";
  EXPECT_NE(refusal(deep).find("nests deeper than"), std::string::npos) << refusal(deep);
  std::string just_deep_enough = "x: ";
  for (int i = 1; i < kMaxYamlDepth; ++i) just_deep_enough += "[";
  just_deep_enough += "1";
  for (int i = 1; i < kMaxYamlDepth; ++i) just_deep_enough += "]";
  EXPECT_EQ(refusal(just_deep_enough + "\n"), "");
}

}  // namespace
}  // namespace esm
