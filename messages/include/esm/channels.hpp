#pragma once
// The LCM channels of the system, written once. Every process takes these as the defaults of its
// --*-channel flags; a hardware driver that speaks the same channels replaces a process.
//
// The clock rule of every message: a utime is the sender's wall clock, and the processes may run on
// different hosts whose clocks differ (or step). So no rule compares a sender's utime with the
// receiver's clock: an age is measured on the receiver's monotonic clock from the message's arrival,
// order comes from the sender's seq, and a sender's utime is compared only with that sender's earlier
// utimes (a FEATURES frame is new only if its utime advances: feature_frame.hpp). Only tools that
// measure latency across senders (timing_report.py) need synchronised clocks.

#include <string_view>

namespace esm::channel {

inline constexpr std::string_view kFeatures = "FEATURES";                   // vision -> controller
inline constexpr std::string_view kTwist = "TWIST";                         // controller -> robot driver
inline constexpr std::string_view kCameraPose = "CAMERA_POSE";              // robot driver -> vision (render)
inline constexpr std::string_view kImage = "IMAGE";                         // camera -> vision, and logs
inline constexpr std::string_view kControllerStatus = "CONTROLLER_STATUS";  // controller -> monitors
inline constexpr std::string_view kControllerConfig = "CONTROLLER_CONFIG";  // controller -> logs (replay)
inline constexpr std::string_view kJointState = "JOINT_STATE";              // arm driver -> monitors, calibration
inline constexpr std::string_view kDriverCommand = "DRIVER_COMMAND";        // tools, launch -> robot driver
inline constexpr std::string_view kDriverStatus = "DRIVER_STATUS";          // robot driver -> controller, monitors
inline constexpr std::string_view kVisionStatus = "VISION_STATUS";          // vision -> monitors, logs (per frame)

}  // namespace esm::channel
