// esm-fault-proxy: hears the chosen channels on one LCM URL and republishes them on another, with
// seeded faults (tools/faults/include/esm/fault_injector.hpp). Put it between two processes that
// each take one --lcm-url: e.g. vision on URL A, the controller and sim on URL B, one proxy
// forwarding FEATURES A -> B with faults and a second forwarding CAMERA_POSE B -> A faithfully.
// Prints what it did at exit (--duration, SIGINT or SIGTERM).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "esm/channels.hpp"
#include "esm/fault_injector.hpp"
#include "esm/flag_parser.hpp"
#include "esm/lcm_url.hpp"
#include "esm/process_clock.hpp"
#include "esm/process_main.hpp"
#include "esm/stop_signal.hpp"

namespace esm {
namespace {

struct ProxyConfig {
  std::string from = default_lcm_url();
  std::string to;
  std::string channels = ".*";
  FaultConfig faults;
  std::int64_t seed = 1;
  int queue_messages = 4096;
  double queue_mb = 64.0;
  double duration = 0.0;
};

std::optional<int> parse(int argc, char** argv, ProxyConfig& c) {
  FlagParser flags("esm-fault-proxy",
                   "Forwards the channels matching --channels from --from to --to, dropping, duplicating,\n"
                   "reordering, delaying or flooding them from one seeded random stream. Prints the counts at\n"
                   "exit. Example: --channels " + std::string(channel::kFeatures) + " --drop 0.2 (and a second proxy, "
                   "without faults, for " + std::string(channel::kCameraPose) + " the other way).");
  flags.add("from", "LCM URL to listen on (else LCM_DEFAULT_URL)", c.from);
  flags.add("to", "LCM URL to publish on (required, not --from)", c.to);
  flags.add("channels", "LCM channel regex to forward (LCM matches the whole name)", c.channels);
  flags.add("drop", "probability that a message is not forwarded", c.faults.drop);
  flags.add("duplicate", "probability that a forwarded message is sent twice", c.faults.duplicate);
  flags.add("reorder", "probability that a message is held back and sent after the next on its channel",
            c.faults.reorder);
  flags.add("delay-ms", "fixed delay of every message, ms", c.faults.delay_ms);
  flags.add("jitter-ms", "plus a uniform random delay in [0, jitter), ms", c.faults.jitter_ms);
  flags.add("copies", "send every forwarded message this many times (a flood at N x the rate)", c.faults.copies);
  flags.add("hold-limit-ms", "a held message goes out alone after this if no next one came, ms",
            c.faults.hold_limit_ms);
  flags.add("seed", "seed of the fault decisions", c.seed);
  flags.add("queue-messages", "most messages waiting (delayed or held); more are dropped as overflowed",
            c.queue_messages);
  flags.add("queue-mb", "most bytes waiting, MiB; more are dropped as overflowed", c.queue_mb);
  flags.add("duration", "seconds to run, 0 = until SIGINT/SIGTERM", c.duration);
  if (auto code = flags.parse(argc, argv)) return code;
  if (c.to.empty()) throw std::invalid_argument("--to is required");
  if (c.to == c.from) throw std::invalid_argument("--to must differ from --from: the proxy would hear its own output");
  if (c.channels.empty()) throw std::invalid_argument("--channels must not be empty");
  if (c.seed < 0) throw std::invalid_argument("--seed must be non-negative");
  if (c.queue_messages < 1) throw std::invalid_argument("--queue-messages must be at least 1");
  if (!(c.queue_mb > 0.0 && c.queue_mb <= 4096.0)) throw std::invalid_argument("--queue-mb must be in (0, 4096]");
  if (!(c.duration >= 0.0)) throw std::invalid_argument("--duration must be non-negative");
  c.faults.seed = static_cast<std::uint64_t>(c.seed);
  c.faults.queue_messages = static_cast<std::size_t>(c.queue_messages);
  c.faults.queue_bytes = static_cast<std::size_t>(c.queue_mb * 1024.0 * 1024.0);
  validate(c.faults);
  return std::nullopt;
}

void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel, FaultInjector* faults) {
  faults->offer(channel, std::span<const std::uint8_t>(static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size),
                monotonic_ns());
}

void print_counts(const FaultInjector& f) {
  const FaultCounts& n = f.counts();
  std::fprintf(stderr,
               "esm-fault-proxy: received %lld, sent %lld, dropped %lld, duplicated %lld, reordered %lld "
               "(%lld released alone), overflowed %lld, still queued %zu (not sent)\n",
               static_cast<long long>(n.received), static_cast<long long>(n.sent), static_cast<long long>(n.dropped),
               static_cast<long long>(n.duplicated), static_cast<long long>(n.reordered),
               static_cast<long long>(n.held_alone), static_cast<long long>(n.overflowed), f.queued());
}

int run(const ProxyConfig& c) {
  lcm::LCM in(c.from);
  require_good(in, c.from);
  lcm::LCM out(c.to);
  require_good(out, c.to);
  FaultInjector faults(c.faults);
  in.subscribeFunction(c.channels, &on_message, &faults);
  install_stop_handlers();
  std::cerr << "esm-fault-proxy: " << c.channels << " from " << c.from << " to " << c.to << ": drop " << c.faults.drop
            << ", duplicate " << c.faults.duplicate << ", reorder " << c.faults.reorder << ", delay "
            << c.faults.delay_ms << " ms + [0, " << c.faults.jitter_ms << ") ms, copies " << c.faults.copies
            << ", seed " << c.seed << "\n";
  const std::int64_t start_ns = monotonic_ns();
  while (!stop_requested()) {
    const std::int64_t now_ns = monotonic_ns();
    if (c.duration > 0.0 && static_cast<double>(now_ns - start_ns) * 1e-9 >= c.duration) break;
    while (std::optional<OutgoingMessage> m = faults.pop_due(now_ns)) {
      out.publish(m->channel, m->data.data(), static_cast<unsigned int>(m->data.size()));
    }
    // Wake for the next message due, or at least every 50 ms to notice a stop.
    const std::optional<std::int64_t> due = faults.next_due();
    const std::int64_t wait_ns = due ? std::clamp<std::int64_t>(*due - monotonic_ns(), 0, 50'000'000) : 50'000'000;
    if (wait_ns > 0) {
      in.handleTimeout(static_cast<int>(std::max<std::int64_t>(1, wait_ns / 1'000'000)));
    }
    while (in.handleTimeout(0) > 0) {
    }
  }
  print_counts(faults);
  return 0;
}

}  // namespace
}  // namespace esm

int main(int argc, char** argv) {
  return esm::run_main("esm-fault-proxy", [&] {
    esm::ProxyConfig config;
    if (auto code = esm::parse(argc, argv, config)) return *code;
    return esm::run(config);
  });
}
