#pragma once
// Frames rendered on demand. The renderer comes in as a function so that vision does not depend on
// the simulator: pass [&](const Eigen::Isometry3d& T) { return renderer.render(scene, T); }.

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
  // The camera pose of the next frame, or nullopt to end the stream (a simulator's current pose).
  using PoseFunction = std::function<std::optional<Eigen::Isometry3d>()>;

  // utime of frame i is i * period_us.
  RenderedSource(RenderFunction render, PoseFunction next_pose, std::int64_t period_us = 40000);
  // One frame per pose, in order.
  RenderedSource(RenderFunction render, std::vector<Eigen::Isometry3d> poses, std::int64_t period_us = 40000);

  std::optional<Frame> next() override;

 private:
  RenderFunction render_;
  PoseFunction next_pose_;
  std::int64_t period_us_;
  std::int64_t index_ = 0;
};

}  // namespace esm
