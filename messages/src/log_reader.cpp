#include "esm/log_reader.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace esm {
namespace {

constexpr std::uint32_t kSync = 0xEDA1DA01u;
constexpr std::int64_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;

std::uint64_t big_endian(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

std::string_view describe(LogEnd end) {
  switch (end) {
    case LogEnd::complete: return "complete";
    case LogEnd::truncated: return "cut short";
    case LogEnd::damaged: return "damaged";
  }
  return "unknown";
}

LogSummary for_each_event(const std::string& path, const std::function<void(const LogEvent&)>& visit) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::runtime_error("'" + path + "' is not a readable LCM log (not a regular file)");
  }
  const auto file_size = static_cast<std::int64_t>(std::filesystem::file_size(path, error));
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (error || !file) throw std::runtime_error("cannot read the LCM log '" + path + "'");

  LogSummary summary;
  LogEvent event;
  std::int64_t offset = 0;
  const auto stop = [&summary, &offset](LogEnd end, std::string problem) {
    summary.end = end;
    summary.end_offset = offset;
    summary.problem = std::move(problem);
    return summary;
  };
  while (offset < file_size) {
    std::uint8_t header[kHeaderBytes];
    if (file_size - offset < kHeaderBytes) return stop(LogEnd::truncated, "the file ends inside an event header");
    if (std::fread(header, 1, kHeaderBytes, file.get()) != kHeaderBytes) return stop(LogEnd::truncated, "read error");
    if (big_endian(header, 4) != kSync) return stop(LogEnd::damaged, "no sync word where an event should start");
    event.number = static_cast<std::int64_t>(big_endian(header + 4, 8));
    event.timestamp = static_cast<std::int64_t>(big_endian(header + 12, 8));
    const auto channel_length = static_cast<std::int32_t>(big_endian(header + 20, 4));
    const auto data_length = static_cast<std::int32_t>(big_endian(header + 24, 4));
    if (channel_length <= 0 || channel_length > kMaxChannelLength || data_length < 0) {
      return stop(LogEnd::damaged, "impossible channel or data length in an event header");
    }
    const std::int64_t left = file_size - offset - kHeaderBytes;
    if (static_cast<std::int64_t>(channel_length) + data_length > left) {
      return stop(LogEnd::truncated, "an event claims more bytes than the file has left");
    }
    event.channel.resize(static_cast<std::size_t>(channel_length));
    event.data.resize(static_cast<std::size_t>(data_length));
    if (std::fread(event.channel.data(), 1, event.channel.size(), file.get()) != event.channel.size() ||
        std::fread(event.data.data(), 1, event.data.size(), file.get()) != event.data.size()) {
      return stop(LogEnd::truncated, "read error inside an event");
    }
    offset += kHeaderBytes + channel_length + data_length;
    visit(event);
    ++summary.events;
  }
  summary.end_offset = offset;
  return summary;
}

}  // namespace esm
