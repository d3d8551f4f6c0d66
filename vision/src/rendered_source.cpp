#include "esm/rendered_source.hpp"

#include <exception>
#include <memory>

namespace esm {

RenderedSource::RenderedSource(RenderFunction render, PoseFunction next_pose, std::int64_t period_us)
    : render_(std::move(render)), next_pose_(std::move(next_pose)), period_us_(period_us) {}

RenderedSource::RenderedSource(RenderFunction render, std::vector<Eigen::Isometry3d> poses, std::int64_t period_us)
    : RenderedSource(std::move(render), PoseFunction{}, period_us) {
  auto shared = std::make_shared<std::vector<Eigen::Isometry3d>>(std::move(poses));
  next_pose_ = [shared, i = std::size_t{0}]() mutable -> std::optional<Eigen::Isometry3d> {
    if (i >= shared->size()) return std::nullopt;
    return (*shared)[i++];
  };
}

std::optional<Frame> RenderedSource::next() {
  const std::optional<Eigen::Isometry3d> pose = next_pose_();
  if (!pose) return std::nullopt;
  const std::int64_t utime = index_ * period_us_;
  const std::string name = "render #" + std::to_string(index_++);
  try {
    return make_frame(render_(*pose), utime, name);
  } catch (const std::exception& e) {
    return failed_frame(utime, name, std::string("render failed: ") + e.what());
  }
}

}  // namespace esm
