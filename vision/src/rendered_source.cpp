#include "esm/rendered_source.hpp"

#include <exception>
#include <memory>

namespace esm {

RenderedSource::RenderedSource(RenderFunction render, PoseFunction next_pose)
    : render_(std::move(render)), next_pose_(std::move(next_pose)) {}

RenderedSource::RenderedSource(RenderFunction render, std::vector<Eigen::Isometry3d> poses, std::int64_t period_us)
    : RenderedSource(std::move(render), PoseFunction{}) {
  live_ = false;
  auto shared = std::make_shared<std::vector<Eigen::Isometry3d>>(std::move(poses));
  next_pose_ = [shared, period_us, i = std::size_t{0}]() mutable -> std::optional<StampedPose> {
    if (i >= shared->size()) return std::nullopt;
    const auto utime = static_cast<std::int64_t>(i) * period_us;
    return StampedPose{(*shared)[i++], utime};
  };
}

std::optional<Frame> RenderedSource::next() {
  const std::optional<StampedPose> pose = next_pose_();
  if (!pose) return std::nullopt;
  const std::int64_t utime = pose->utime;
  const std::string name = "render #" + std::to_string(index_++);
  try {
    return make_frame(render_(pose->T_world_camera), utime, name);
  } catch (const std::exception& e) {
    return failed_frame(utime, name, std::string("render failed: ") + e.what());
  }
}

}  // namespace esm
