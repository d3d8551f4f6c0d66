// esm-log2csv: each channel of an LCM log to DIR/<CHANNEL>.csv, one row per message (per point for
// features), doubles with 17 significant digits so that nothing is lost. Types are recognised by
// their hash; channels of other types are counted and skipped. File names come from channel names,
// which anyone on the bus can choose: a name that is not a plain file name is refused, not followed.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "esm/camera_pose_t.hpp"
#include "esm/controller_config_t.hpp"
#include "esm/controller_status_t.hpp"
#include "esm/driver_command_t.hpp"
#include "esm/driver_status_t.hpp"
#include "esm/joint_state_t.hpp"
#include "esm/features_t.hpp"
#include "esm/flag_parser.hpp"
#include "esm/image_message.hpp"
#include "esm/log_reader.hpp"
#include "esm/twist_t.hpp"
#include "esm/vision_status_t.hpp"

namespace esm {
namespace {

// A CSV row builder: numbers at full precision, strings quoted.
class Row {
 public:
  Row& operator<<(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return field(buf);
  }
  Row& operator<<(std::int64_t x) { return field(std::to_string(x)); }
  Row& operator<<(int x) { return field(std::to_string(x)); }
  Row& operator<<(const std::string& s) {
    std::string quoted = "\"";
    for (char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return field(quoted + "\"");
  }
  std::string str() const { return text_ + "\n"; }

 private:
  Row& field(const std::string& s) {
    if (!text_.empty()) text_ += ',';
    text_ += s;
    return *this;
  }
  std::string text_;
};

// Letters, digits, '_', '-' and '.', not starting with '.': never a path, never hidden.
bool safe_file_stem(const std::string& channel) {
  if (channel.empty() || channel.front() == '.') return false;
  for (const char c : channel) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  }
  return true;
}

class Exporter {
 public:
  Exporter(std::filesystem::path dir, std::string images_dir) : dir_(std::move(dir)), images_(std::move(images_dir)) {}

  void add(const LogEvent& e) {
    if (!safe_file_stem(e.channel)) {
      ++unsafe_[e.channel];
      return;
    }
    if (features_t m; decode_as(e, m)) return features(e, m);
    if (twist_t m; decode_as(e, m)) return twist(e, m);
    if (camera_pose_t m; decode_as(e, m)) return pose(e, m);
    if (controller_status_t m; decode_as(e, m)) return status(e, m);
    if (controller_config_t m; decode_as(e, m)) return config(e, m);
    if (image_t m; decode_as(e, m)) return image(e, m);
    if (joint_state_t m; decode_as(e, m)) return joint_state(e, m);
    if (driver_status_t m; decode_as(e, m)) return driver_status(e, m);
    if (driver_command_t m; decode_as(e, m)) return driver_command(e, m);
    if (vision_status_t m; decode_as(e, m)) return vision_status(e, m);
    ++skipped_[e.channel];
  }

  void report() const {
    for (const auto& [channel, file] : files_) {
      std::cerr << "esm-log2csv: " << channel << ": " << rows_.at(channel) << " rows -> " << (dir_ / (channel + ".csv")).string()
                << "\n";
    }
    for (const auto& [channel, n] : skipped_) {
      std::cerr << "esm-log2csv: " << channel << ": " << n << " messages of an unknown type, skipped\n";
    }
    for (const auto& [channel, n] : unsafe_) {
      std::cerr << "esm-log2csv: refused " << n << " messages on a channel whose name is not a plain file name ("
                << channel.size() << " bytes, e.g. a path): not exported\n";
    }
    for (const auto& [why, n] : bad_images_) {
      std::cerr << "esm-log2csv: " << n << " images not written as PGM: " << why << "\n";
    }
  }

 private:
  std::ofstream& out(const std::string& channel, const char* header) {
    auto it = files_.find(channel);
    if (it == files_.end()) {
      auto file = std::make_unique<std::ofstream>(dir_ / (channel + ".csv"));
      if (!*file) throw std::runtime_error("cannot write " + (dir_ / (channel + ".csv")).string());
      *file << header << "\n";
      it = files_.emplace(channel, std::move(file)).first;
      rows_[channel] = 0;
    }
    return *it->second;
  }
  void write(const std::string& channel, const char* header, const Row& row) {
    out(channel, header) << row.str();
    ++rows_[channel];
  }

  void features(const LogEvent& e, const features_t& m) {
    static const char* header = "log_utime,utime,seq,camera_id,n,i,tag_id,corner,u,v,x,y,z";
    if (m.points.empty()) {
      Row r;
      r << e.timestamp << m.utime << m.seq << int(m.camera_id) << int(m.n) << -1 << -1 << -1;
      for (int k = 0; k < 5; ++k) r << std::nan("");
      write(e.channel, header, r);
    }
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      const feature_point_t& p = m.points[i];
      Row r;
      r << e.timestamp << m.utime << m.seq << int(m.camera_id) << int(m.n) << static_cast<int>(i) << int(p.tag_id)
        << int(p.corner) << p.u << p.v << p.x << p.y << p.z;
      write(e.channel, header, r);
    }
  }
  void twist(const LogEvent& e, const twist_t& m) {
    Row r;
    r << e.timestamp << m.utime << m.seq << m.controller_id << m.features_seq << m.features_utime << m.v[0] << m.v[1]
      << m.v[2] << m.omega[0] << m.omega[1] << m.omega[2] << m.law << int(m.status) << m.features_age_us
      << int(m.tick_us);
    write(e.channel,
          "log_utime,utime,seq,controller_id,features_seq,features_utime,vx,vy,vz,wx,wy,wz,law,status,"
          "features_age_us,tick_us",
          r);
  }
  void pose(const LogEvent& e, const camera_pose_t& m) {
    Row r;
    r << e.timestamp << m.utime << m.seq << m.position[0] << m.position[1] << m.position[2] << m.orientation[0]
      << m.orientation[1] << m.orientation[2] << m.orientation[3] << m.v[0] << m.v[1] << m.v[2] << m.omega[0]
      << m.omega[1] << m.omega[2] << int(m.watchdog);
    write(e.channel, "log_utime,utime,seq,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,watchdog", r);
  }
  void status(const LogEvent& e, const controller_status_t& m) {
    Row r;
    r << e.timestamp << m.utime << m.controller_id << int(m.state) << m.law << int(m.twist_status) << m.message
      << m.features_seq << m.features_age << m.error_norm << m.error_px_max << m.error_px_rms << int(m.points_seen)
      << int(m.points_used) << m.ticks << m.period_nominal << m.period_mean << m.period_min << m.period_max
      << m.jitter_p99 << m.deadline_misses << m.step_time_mean << m.step_time_max << m.frames_refused
      << m.packets_refused << m.stale_after << m.frame_interval;
    write(e.channel,
          "log_utime,utime,controller_id,state,law,twist_status,message,features_seq,features_age,error_norm,"
          "error_px_max,error_px_rms,points_seen,points_used,ticks,period_nominal,period_mean,period_min,period_max,"
          "jitter_p99,deadline_misses,step_time_mean,step_time_max,frames_refused,packets_refused,stale_after,"
          "frame_interval",
          r);
  }
  void config(const LogEvent& e, const controller_config_t& m) {
    Row r;
    r << e.timestamp << m.utime << m.controller_id << m.law << m.gain << int(m.adaptive_gain) << m.gain_at_zero
      << m.gain_at_infinity << m.gain_slope << int(m.saturate) << m.max_linear << m.max_angular << m.pinv_threshold
      << m.damping << int(m.damping_matrix) << int(m.quasi_newton_start) << m.step_period << int(m.min_points)
      << int(m.max_points) << m.stale_after << m.converged_px << int(m.converged_frames) << m.fx << m.fy << int(m.n);
    write(e.channel,
          "log_utime,utime,controller_id,law,gain,adaptive_gain,gain_at_zero,gain_at_infinity,gain_slope,saturate,"
          "max_linear,max_angular,pinv_threshold,damping,damping_matrix,quasi_newton_start,step_period,min_points,"
          "max_points,stale_after,converged_px,converged_frames,fx,fy,n",
          r);
    for (const feature_point_t& p : m.desired) {
      Row d;
      d << e.timestamp << m.controller_id << int(p.tag_id) << int(p.corner) << p.u << p.v << p.x << p.y << p.z;
      write(e.channel + ".desired", "log_utime,controller_id,tag_id,corner,u,v,x,y,z", d);
    }
  }
  void image(const LogEvent& e, const image_t& m) {
    Row r;
    r << e.timestamp << m.utime << m.seq << int(m.camera_id) << int(m.width) << int(m.height) << int(m.stride)
      << int(m.pixel_format) << int(m.size);
    write(e.channel, "log_utime,utime,seq,camera_id,width,height,stride,pixel_format,size", r);
    if (images_.empty()) return;
    if (std::string problem = image_problem(m); !problem.empty() || m.pixel_format != image_t::PIXEL_FORMAT_GRAY8) {
      ++bad_images_[problem.empty() ? "not GRAY8" : problem];
      return;
    }
    const auto path = std::filesystem::path(images_) / (e.channel + "_" + std::to_string(m.seq) + ".pgm");
    std::ofstream pgm(path, std::ios::binary);
    pgm << "P5\n" << m.width << " " << m.height << "\n255\n";
    for (int row = 0; row < m.height; ++row) {
      pgm.write(reinterpret_cast<const char*>(m.data.data()) + static_cast<std::ptrdiff_t>(row) * m.stride, m.width);
    }
  }

  void joint_state(const LogEvent& e, const joint_state_t& m) {
    Row r;
    r << e.timestamp << m.utime << m.seq << int(m.n);
    for (double q : m.position) r << q;
    for (double qd : m.velocity) r << qd;
    for (double x : m.flange_position) r << x;
    for (double x : m.flange_orientation) r << x;
    r << int(m.condition) << int(m.limiting_joint) << m.condition_number << m.speed_scale;
    std::string header = "log_utime,utime,seq,n";
    for (const char* field : {"q", "qd"}) {
      for (int i = 0; i < m.n; ++i) header.append(",").append(field).append(std::to_string(i));
    }
    header += ",fx,fy,fz,fqw,fqx,fqy,fqz,condition,limiting_joint,condition_number,speed_scale";
    write(e.channel, header.c_str(), r);
  }
  void driver_status(const LogEvent& e, const driver_status_t& m) {
    Row r;
    r << e.timestamp << m.utime << m.seq << m.driver << int(m.state) << int(m.armed) << int(m.stopped)
      << int(m.watchdog) << m.armed_for << m.commander_id << m.v[0] << m.v[1] << m.v[2] << m.omega[0] << m.omega[1]
      << m.omega[2] << m.watchdog_timeout << m.linear_speed_limit << m.angular_speed_limit
      << m.linear_acceleration_limit << m.angular_acceleration_limit << m.linear_jerk_limit << m.angular_jerk_limit
      << m.twists_accepted << m.refused_not_armed << m.refused_stopped << m.refused_other_controller
      << m.refused_stale_seq << m.refused_non_finite << m.refused_absurd << m.refused_malformed << m.saturated
      << m.watchdog_trips << m.takeovers << m.commands << int(m.condition) << int(m.limiting_joint) << m.message;
    write(e.channel,
          "log_utime,utime,seq,driver,state,armed,stopped,watchdog,armed_for,commander_id,vx,vy,vz,wx,wy,wz,"
          "watchdog_timeout,linear_speed_limit,angular_speed_limit,linear_acceleration_limit,"
          "angular_acceleration_limit,linear_jerk_limit,angular_jerk_limit,twists_accepted,refused_not_armed,"
          "refused_stopped,refused_other_controller,refused_stale_seq,refused_non_finite,refused_absurd,"
          "refused_malformed,saturated,watchdog_trips,takeovers,commands,condition,limiting_joint,message",
          r);
  }
  void driver_command(const LogEvent& e, const driver_command_t& m) {
    Row r;
    r << e.timestamp << m.utime << m.seq << int(m.command) << m.controller_id << m.sender;
    write(e.channel, "log_utime,utime,seq,command,controller_id,sender", r);
  }
  void vision_status(const LogEvent& e, const vision_status_t& m) {
    Row r;
    r << e.timestamp << m.utime << m.seq << m.frame_utime << int(m.camera_id) << int(m.points) << m.pose_age_us
      << m.render_us << m.detect_us << m.features_us << m.send_us << m.frames << m.frames_without_features
      << m.frames_failed << m.periods_missed << m.poses_superseded << m.images_dropped << m.poses_refused
      << m.images_refused << m.packets_refused << m.poses_second_sender;
    write(e.channel,
          "log_utime,utime,seq,frame_utime,camera_id,points,pose_age_us,render_us,detect_us,features_us,send_us,"
          "frames,frames_without_features,frames_failed,periods_missed,poses_superseded,images_dropped,"
          "poses_refused,images_refused,packets_refused,poses_second_sender",
          r);
  }

  std::filesystem::path dir_;
  std::string images_;
  std::map<std::string, std::unique_ptr<std::ofstream>> files_;
  std::map<std::string, long> rows_, skipped_, unsafe_, bad_images_;
};

}  // namespace
}  // namespace esm

int main(int argc, char** argv) {
  std::string log, dir, images;
  esm::FlagParser flags("esm-log2csv", "Exports every channel of an LCM log to DIR/<CHANNEL>.csv.");
  flags.add("log", "the LCM log to read (required)", log);
  flags.add("out", "folder to write the CSV files into (required; made if missing)", dir);
  flags.add("images", "also write GRAY8 images as PGM files into this folder", images);
  if (auto code = flags.parse(argc, argv)) return *code;
  if (log.empty() || dir.empty()) {
    std::cerr << "esm-log2csv: --log and --out are required (see --help)\n";
    return 2;
  }
  try {
    std::filesystem::create_directories(dir);
    if (!images.empty()) std::filesystem::create_directories(images);
    esm::Exporter exporter(dir, images);
    const esm::LogSummary read = esm::for_each_event(log, [&](const esm::LogEvent& e) { exporter.add(e); });
    exporter.report();
    std::cerr << "esm-log2csv: " << read.events << " events from " << log << "\n";
    if (read.end != esm::LogEnd::complete) {
      std::cerr << "esm-log2csv: the log is " << esm::describe(read.end) << " at byte " << read.end_offset << ": "
                << read.problem << "; the events before it were exported\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "esm-log2csv: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
