// esm-verify-log: recomputes every twist of a log from the features it names and the controller's
// logged configuration (CONTROLLER_CONFIG), with the controller's own code, and counts the twists
// that differ in any bit. A controller whose output depends only on its inputs gives 0.
//
// A pass means every twist in the log was checked: a log that is cut short or damaged, a controller
// run whose twist seqs repeat or go backwards (appended twice, reordered), or a twist that names
// features the log lacks fails. Gaps in a channel's seq are messages the logger lost; they are
// reported, since what is not in the log cannot be checked.
#include <bit>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "esm/controller_config_t.hpp"
#include "esm/controller_core.hpp"
#include "esm/controller_messages.hpp"
#include "esm/features_message.hpp"
#include "esm/channels.hpp"
#include "esm/flag_parser.hpp"
#include "esm/log_reader.hpp"
#include "esm/twist_t.hpp"

namespace esm {
namespace {

using ImageKey = std::pair<std::int64_t, std::int64_t>;  // (seq, utime) of a features message

struct Log {
  std::map<std::int64_t, controller_config_t> configs;  // the first of each controller run
  std::map<ImageKey, features_t> features;
  std::map<std::int64_t, std::vector<twist_t>> twists;  // per controller run, in log order
  long duplicate_features = 0;
  LogSummary read;
};

Log read_log(const std::string& path, const std::string& features_channel) {
  Log log;
  log.read = for_each_event(path, [&](const LogEvent& e) {
    if (controller_config_t c; decode_as(e, c)) {
      log.configs.emplace(c.controller_id, std::move(c));
    } else if (twist_t t; decode_as(e, t)) {
      log.twists[t.controller_id].push_back(std::move(t));
    } else if (features_t f; e.channel == features_channel && decode_as(e, f)) {
      const ImageKey key{f.seq, f.utime};
      if (!log.features.emplace(key, std::move(f)).second) ++log.duplicate_features;
    }
  });
  return log;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

struct Tally {
  long twists = 0, recomputed = 0, mismatches = 0, unverifiable = 0, out_of_order = 0, lost = 0;
};

// Twist seqs of one controller run must rise; a gap is twists the logger lost.
void check_order(const std::vector<twist_t>& twists, Tally& tally) {
  for (std::size_t i = 1; i < twists.size(); ++i) {
    const std::int64_t step = twists[i].seq - twists[i - 1].seq;
    if (step <= 0) {
      if (tally.out_of_order++ < 10) {
        std::cerr << "esm-verify-log: twist seq " << twists[i].seq << " follows seq " << twists[i - 1].seq
                  << " (duplicated or out of order)\n";
      }
    } else {
      tally.lost += step - 1;
    }
  }
}

void report_mismatch(const twist_t& t, const Twist& expected, TwistStatus expected_status, long& shown) {
  if (shown++ >= 10) return;
  std::fprintf(stderr,
               "esm-verify-log: mismatch at twist seq %ld (features %ld): logged status %d v=(%.17g %.17g %.17g) "
               "w=(%.17g %.17g %.17g); recomputed status %d v=(%.17g %.17g %.17g) w=(%.17g %.17g %.17g)\n",
               static_cast<long>(t.seq), static_cast<long>(t.features_seq), int(t.status), t.v[0], t.v[1], t.v[2],
               t.omega[0], t.omega[1], t.omega[2], int(expected_status), expected(0), expected(1), expected(2),
               expected(3), expected(4), expected(5));
}

// Steps the frames in the order the twists name them, as the controller did (controller_core.hpp).
Tally verify_run(const controller_config_t& config_msg, const std::vector<twist_t>& twists, const Log& log) {
  Tally tally;
  check_order(twists, tally);
  ControllerCore core(config_from_message(config_msg));
  auto frame = std::make_unique<FeatureFrame>();
  bool stepped_any = false;
  ImageKey last{-1, 0};
  long shown = 0;
  for (const twist_t& t : twists) {
    ++tally.twists;
    Twist expected = Twist::Zero();
    TwistStatus expected_status = TwistStatus::no_features;
    if (t.features_seq >= 0) {
      const ImageKey key{t.features_seq, t.features_utime};
      if (!stepped_any || key != last) {
        const auto it = log.features.find(key);
        if (it == log.features.end()) {
          if (tally.unverifiable++ < 10) {
            std::cerr << "esm-verify-log: twist seq " << t.seq << " names features " << t.features_seq
                      << " which are not in the log\n";
          }
          continue;
        }
        frame_from_message(it->second, 0, core.config().max_points, *frame);
        core.step(*frame);
        stepped_any = true;
        last = key;
        ++tally.recomputed;
      }
      const StepResult& step = core.last_step();
      if (t.status == static_cast<std::int8_t>(TwistStatus::stale)) {
        expected_status = TwistStatus::stale;
      } else {
        expected_status = step.status;
        if (commands_motion(step.status)) expected = step.twist;
      }
    }
    // While the robot driver reports STOP, or two senders publish for its camera, the controller
    // commands zero whatever its features say.
    const bool driver_stopped = t.status == twist_t::STATUS_DRIVER_STOPPED || t.status == twist_t::STATUS_TWO_SENDERS;
    if (driver_stopped) expected = Twist::Zero();
    bool same = driver_stopped || t.status == static_cast<std::int8_t>(expected_status);
    for (int i = 0; i < 3; ++i) same = same && same_bits(t.v[i], expected(i)) && same_bits(t.omega[i], expected(3 + i));
    if (!same) {
      ++tally.mismatches;
      report_mismatch(t, expected, expected_status, shown);
    }
  }
  return tally;
}

}  // namespace
}  // namespace esm

int main(int argc, char** argv) {
  std::string log_path, features_channel{esm::channel::kFeatures};
  esm::FlagParser flags("esm-verify-log",
                        "Recomputes every logged twist from the features it names and the logged controller\n"
                        "configuration; prints the number of twists that differ in any bit. Exit 0 when none do.");
  flags.add("log", "the LCM log to check (required)", log_path);
  flags.add("features-channel", "channel of the controller's input", features_channel);
  if (auto code = flags.parse(argc, argv)) return *code;
  if (log_path.empty()) {
    std::cerr << "esm-verify-log: --log is required (see --help)\n";
    return 2;
  }
  try {
    const esm::Log log = esm::read_log(log_path, features_channel);
    const bool complete = log.read.end == esm::LogEnd::complete;
    if (!complete) {
      std::cerr << "esm-verify-log: the log is " << esm::describe(log.read.end) << " at byte " << log.read.end_offset << " ("
                << log.read.problem << "); only the " << log.read.events << " events before it were read\n";
    }
    if (log.twists.empty()) {
      std::cerr << "esm-verify-log: no twists in " << log_path << "\n";
      return 1;
    }
    esm::Tally total;
    for (const auto& [id, twists] : log.twists) {
      const auto config = log.configs.find(id);
      if (config == log.configs.end()) {
        std::cerr << "esm-verify-log: controller run " << id << " has " << twists.size()
                  << " twists but no CONTROLLER_CONFIG in the log\n";
        total.twists += static_cast<long>(twists.size());
        total.unverifiable += static_cast<long>(twists.size());
        continue;
      }
      const esm::Tally t = esm::verify_run(config->second, twists, log);
      std::cerr << "esm-verify-log: controller run " << id << " (" << config->second.law << "): " << t.twists
                << " twists, " << t.recomputed << " steps recomputed, " << t.mismatches << " mismatches, "
                << t.unverifiable << " unverifiable, " << t.out_of_order << " out of order, " << t.lost
                << " lost by the logger\n";
      total.twists += t.twists;
      total.recomputed += t.recomputed;
      total.mismatches += t.mismatches;
      total.unverifiable += t.unverifiable;
      total.out_of_order += t.out_of_order;
      total.lost += t.lost;
    }
    if (log.duplicate_features > 0) {
      std::cerr << "esm-verify-log: " << log.duplicate_features << " features messages repeated a (seq, utime)\n";
    }
    std::cout << "twists " << total.twists << " recomputed " << total.recomputed << " mismatches " << total.mismatches
              << " unverifiable " << total.unverifiable << " out_of_order " << total.out_of_order << " lost "
              << total.lost << " complete " << (complete ? 1 : 0) << "\n";
    const bool pass = complete && total.mismatches == 0 && total.unverifiable == 0 && total.out_of_order == 0;
    return pass ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "esm-verify-log: " << e.what() << "\n";
    return 1;
  }
}
