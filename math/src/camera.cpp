#include "esm/camera.hpp"

namespace esm {

Eigen::Vector2d normalised_to_pixel(const PinholeCamera& camera, const Eigen::Vector2d& xy) {
  return {camera.fx * xy.x() + camera.cx, camera.fy * xy.y() + camera.cy};
}

Eigen::Vector2d pixel_to_normalised(const PinholeCamera& camera, const Eigen::Vector2d& uv) {
  return {(uv.x() - camera.cx) / camera.fx, (uv.y() - camera.cy) / camera.fy};
}

std::optional<Eigen::Vector2d> project_to_pixel(const PinholeCamera& camera,
                                                const Eigen::Vector3d& point_in_camera,
                                                double min_depth) {
  if (!(point_in_camera.z() > min_depth)) return std::nullopt;
  return normalised_to_pixel(camera, point_in_camera.head<2>() / point_in_camera.z());
}

Visibility visibility(const PinholeCamera& camera, const Eigen::Vector3d& point_in_camera,
                      double margin_px, double min_depth) {
  const auto uv = project_to_pixel(camera, point_in_camera, min_depth);
  if (!uv) return Visibility::behind_camera;
  const double lo = -0.5 + margin_px;
  const bool inside = uv->x() >= lo && uv->y() >= lo && uv->x() <= camera.width - 0.5 - margin_px &&
                      uv->y() <= camera.height - 0.5 - margin_px;
  return inside ? Visibility::visible : Visibility::outside_image;
}

}  // namespace esm
