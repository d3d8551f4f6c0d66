// Test helper: a rogue FEATURES publisher on the same URL as a running vision. It copies the latest
// frame vision sent and republishes it at RATE Hz for SECONDS, each copy a distinct frame: its own
// seq counter and the current utime, so no copy is a repeat (fault_flood_test's "forged" case).
// Prints how many frames it forged.
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "esm/channels.hpp"
#include "esm/features_t.hpp"
#include "esm/process_clock.hpp"

namespace {

// Far above any seq vision reaches in a test, so the forger can tell its own looped-back frames apart.
constexpr std::int64_t kFirstForgedSeq = std::int64_t{1} << 40;

struct LatestFrame {
  std::mutex mutex;
  std::optional<esm::features_t> frame;

  void handle(const lcm::ReceiveBuffer*, const std::string&, const esm::features_t* msg) {
    if (msg->seq >= kFirstForgedSeq) return;
    const std::lock_guard lock(mutex);
    frame = *msg;
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: esm-test-forge-features LCM_URL RATE_HZ SECONDS\n";
    return 2;
  }
  const double rate = std::atof(argv[2]), seconds = std::atof(argv[3]);
  if (!(rate > 0.0 && rate <= 10000.0) || !(seconds > 0.0 && seconds <= 600.0)) {
    std::cerr << "esm-test-forge-features: RATE_HZ in (0, 10000], SECONDS in (0, 600]\n";
    return 2;
  }
  lcm::LCM lcm(argv[1]);
  if (!lcm.good()) {
    std::cerr << "esm-test-forge-features: cannot open " << argv[1] << "\n";
    return 1;
  }
  LatestFrame latest;
  lcm.subscribe(std::string(esm::channel::kFeatures), &LatestFrame::handle, &latest);
  std::atomic<bool> done{false};
  std::thread receiver([&] {
    while (!done) lcm.handleTimeout(50);
  });
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  const std::int64_t end_ns = esm::monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
  esm::PeriodicSchedule schedule(period_ns, esm::monotonic_ns());
  std::int64_t forged = 0;
  while (esm::monotonic_ns() < end_ns) {
    schedule.wait();
    std::optional<esm::features_t> frame;
    {
      const std::lock_guard lock(latest.mutex);
      frame = latest.frame;
    }
    if (!frame) continue;
    frame->seq = kFirstForgedSeq + forged++;
    frame->utime = esm::realtime_us();
    lcm.publish(std::string(esm::channel::kFeatures), &*frame);
  }
  done = true;
  receiver.join();
  std::cout << "forged " << forged << " frames\n";
  return 0;
}
