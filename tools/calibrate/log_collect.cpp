#include "log_collect.hpp"

#include "esm/image_message.hpp"
#include "esm/image_t.hpp"
#include "esm/joint_state_t.hpp"
#include "esm/log_reader.hpp"
#include "esm/pushed_frame_source.hpp"
#include "esm/safe_decode.hpp"
#include "esm/target_detection.hpp"

namespace esm {

LogCollection collect_from_log(const std::string& path, const std::string& joint_state_channel,
                               const std::string& image_channel, const CameraCalibration& camera,
                               const CalibrationTarget& target, const HandEyeCollectorOptions& options) {
  LogCollection out;
  HandEyeCollector collector(options);
  TargetDetector detector(target);
  const LogSummary summary = for_each_event(path, [&](const LogEvent& event) {
    const double time_s = static_cast<double>(event.timestamp) * 1e-6;
    if (event.channel == joint_state_channel) {
      joint_state_t m;
      const auto T = safe_decode(event.data, m) == DecodeStatus::ok
                         ? flange_pose_from_joint_state(m.flange_position, m.flange_orientation)
                         : std::nullopt;
      if (!T) {
        ++out.refused_joint_states;
        return;
      }
      ++out.flange_poses;
      collector.add_flange_pose(time_s, *T);
    } else if (event.channel == image_channel) {
      image_t m;
      if (safe_decode(event.data, m) != DecodeStatus::ok || !image_problem(m).empty()) {
        ++out.refused_images;
        return;
      }
      ++out.images;
      RawFrame raw;
      raw.utime = m.utime;
      raw.width = m.width;
      raw.height = m.height;
      raw.stride = m.stride;
      raw.format = m.pixel_format == image_t::PIXEL_FORMAT_GRAY8  ? PixelFormat::grey8
                   : m.pixel_format == image_t::PIXEL_FORMAT_RGB8 ? PixelFormat::rgb8
                                                                  : PixelFormat::bgr8;  // image_problem refused others
      raw.data = std::span<const std::uint8_t>(m.data.data(), m.data.size());
      const Frame frame = frame_from_buffer(raw);
      const auto pose = frame.grey.empty() ? std::nullopt
                                           : estimate_target_pose(detector.detect(frame.grey, "IMAGE"), camera);
      if (!pose) {
        ++out.no_target;
        return;
      }
      switch (collector.add_target_pose(time_s, pose->T_camera_target)) {
        case CollectStatus::recorded: break;
        case CollectStatus::arm_moving: ++out.arm_moving; break;
        case CollectStatus::same_place: ++out.same_place; break;
        case CollectStatus::no_flange_pose: ++out.no_flange_pose; break;
      }
    }
  });
  out.log_end = std::string(describe(summary.end));
  if (!summary.problem.empty()) out.log_end += " at byte " + std::to_string(summary.end_offset) + ": " + summary.problem;
  out.samples = collector.samples();
  return out;
}

}  // namespace esm
