#pragma once
// Frames rendered on demand. The renderer comes in as a function so that vision does not depend on
// the simulator: pass [&](const Eigen::Isometry3d& T) { return renderer.render(scene, T); }. A live
// source renders each new pose a robot reports, stamped with the pose's utime; a list of poses is
// rendered in order, stamped i * period.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "esm/image_source.hpp"

namespace esm {

class RenderedSource : public ImageSource {
 public:
  using RenderFunction = std::function<cv::Mat(const Eigen::Isometry3d& T_world_camera)>;
  struct StampedPose {
    Eigen::Isometry3d T_world_camera;
    std::int64_t utime = 0;  // us, when the robot was at the pose: the frame's exposure time
  };
  // The pose of the next frame, or nullopt while there is no new one.
  using PoseFunction = std::function<std::optional<StampedPose>()>;

  // Live: a frame for every new pose next_pose reports.
  explicit RenderedSource(RenderFunction render, PoseFunction next_pose);
  // One frame per pose, in order.
  RenderedSource(RenderFunction render, std::vector<Eigen::Isometry3d> poses, std::int64_t period_us = 40000);

  std::optional<Frame> next() override;
  bool live() const override { return live_; }

 private:
  RenderFunction render_;
  PoseFunction next_pose_;
  bool live_ = true;
  std::int64_t index_ = 0;
};

}  // namespace esm
