// Bounded reading of input files (text_file.hpp): whatever a path names, the answer is the text or
// a refusal that says why, never an endless read or unbounded memory.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "esm/text_file.hpp"

namespace esm {
namespace {

namespace fs = std::filesystem;

std::string refusal(const fs::path& path) {
  try {
    (void)read_text_file(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

class TextFile : public testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  const fs::path dir_ = fs::temp_directory_path() / ("esm_text_file_test_" + std::to_string(::getpid()));
};

TEST_F(TextFile, ReadsTheWholeTextBeyondOneBuffer) {
  const std::string text(200'000, 'x');
  EXPECT_EQ(read_text_file(file("big.txt", text + "\nend\n")), text + "\nend\n");
  EXPECT_EQ(read_text_file(file("empty.txt", "")), "");
}

TEST_F(TextFile, RefusesWhatIsNotABoundedTextFileAndSaysWhy) {
  EXPECT_NE(refusal(dir_ / "absent").find("no such file"), std::string::npos);
  EXPECT_NE(refusal(dir_).find("directory"), std::string::npos);
  EXPECT_NE(refusal("/dev/zero").find("not a regular file"), std::string::npos);
  EXPECT_NE(refusal(file("nul.yaml", std::string("a: 1\n#\0\0\n", 10))).find("NUL byte at offset 6"), std::string::npos);

  const fs::path huge = dir_ / "huge.txt";
  std::ofstream(huge).close();
  fs::resize_file(huge, kMaxTextFileBytes + 1);  // sparse: no disk is written
  EXPECT_NE(refusal(huge).find("more than the 16 MiB"), std::string::npos) << refusal(huge);
  fs::resize_file(huge, kMaxTextFileBytes);
  EXPECT_NO_THROW(check_text_file(huge)) << "a file of exactly the limit is allowed";
  EXPECT_NE(refusal(huge).find("NUL byte at offset 0"), std::string::npos);
}

}  // namespace
}  // namespace esm
