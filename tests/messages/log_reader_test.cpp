// The log reader against logs written by LCM's own writer, and against the damage a disk, a cut
// copy or a hostile file can do to them.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "esm/log_reader.hpp"
#include "esm/twist_t.hpp"

namespace esm {
namespace {

class LogReader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("esm_log_reader_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "three.lcmlog").string();
    lcm::LogFile log(path_, "w");
    ASSERT_TRUE(log.good());
    for (int i = 0; i < 3; ++i) {
      twist_t t{};
      t.seq = i;
      t.law = "pmj";
      std::vector<std::uint8_t> bytes(static_cast<std::size_t>(t.getEncodedSize()));
      t.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
      std::string channel = "TWIST";
      lcm::LogEvent e{};
      e.eventnum = i;
      e.timestamp = 1000 + i;
      e.channel = channel;
      e.datalen = static_cast<std::int32_t>(bytes.size());
      e.data = bytes.data();
      ASSERT_EQ(log.writeEvent(&e), 0);
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::vector<char> bytes() const {
    std::ifstream in(path_, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  std::string write(const std::string& name, const std::vector<char>& content) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary).write(content.data(), static_cast<std::streamsize>(content.size()));
    return p;
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(LogReader, ReadsEveryEventOfALogWrittenByLcm) {
  std::vector<std::int64_t> seqs;
  const LogSummary s = for_each_event(path_, [&seqs](const LogEvent& e) {
    twist_t t;
    ASSERT_TRUE(decode_as(e, t));
    EXPECT_EQ(e.channel, "TWIST");
    EXPECT_EQ(e.timestamp, 1000 + t.seq);
    seqs.push_back(t.seq);
  });
  EXPECT_EQ(s.end, LogEnd::complete);
  EXPECT_EQ(s.events, 3);
  EXPECT_EQ(seqs, (std::vector<std::int64_t>{0, 1, 2}));
}

TEST_F(LogReader, ALogCutInsideAnEventSaysSoAndKeepsTheEventsBeforeIt) {
  std::vector<char> b = bytes();
  b.resize(b.size() - 5);
  long seen = 0;
  const LogSummary s = for_each_event(write("cut.lcmlog", b), [&seen](const LogEvent&) { ++seen; });
  EXPECT_EQ(s.end, LogEnd::truncated);
  EXPECT_EQ(seen, 2);
}

TEST_F(LogReader, AnEventClaimingTwoGigabytesIsRefusedWithoutReadingIt) {
  std::vector<char> b = bytes();
  // The data length of the first event: sync 4, event number 8, timestamp 8, channel length 4.
  b[24] = 0x7f;
  b[25] = b[26] = b[27] = static_cast<char>(0xff);
  long seen = 0;
  const LogSummary s = for_each_event(write("huge.lcmlog", b), [&seen](const LogEvent&) { ++seen; });
  EXPECT_EQ(s.end, LogEnd::truncated);
  EXPECT_EQ(seen, 0);
  EXPECT_EQ(s.end_offset, 0);
  // Refused from its header, before 2 GB are allocated for it, not after a short read.
  EXPECT_EQ(s.problem, "an event claims more bytes than the file has left");
}

TEST_F(LogReader, FlippedBitsInAHeaderAreReportedAsDamage) {
  std::vector<char> b = bytes();
  const std::size_t second = b.size() / 3;  // the events are of equal size
  b[second] ^= 0x10;                        // the second event's sync word
  long seen = 0;
  const LogSummary s = for_each_event(write("flipped.lcmlog", b), [&seen](const LogEvent&) { ++seen; });
  EXPECT_EQ(s.end, LogEnd::damaged);
  EXPECT_EQ(seen, 1);
  EXPECT_EQ(s.end_offset, static_cast<std::int64_t>(second));
}

TEST_F(LogReader, ATextFileIsDamagedAtByteZeroAndADirectoryIsAnError) {
  const std::string text(200, 'a');
  const LogSummary s = for_each_event(write("notes.txt", {text.begin(), text.end()}), [](const LogEvent&) {});
  EXPECT_EQ(s.end, LogEnd::damaged);
  EXPECT_EQ(s.events, 0);
  EXPECT_THROW(for_each_event(dir_.string(), [](const LogEvent&) {}), std::runtime_error);
  EXPECT_THROW(for_each_event((dir_ / "missing").string(), [](const LogEvent&) {}), std::runtime_error);
}

}  // namespace
}  // namespace esm
