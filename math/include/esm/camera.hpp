#pragma once
// The pinhole camera.
//
// Camera frame: x right, y down, z along the optical axis, away from the camera.
// Normalised coordinates of a point P = (X, Y, Z) in the camera frame: (x, y) = (X/Z, Y/Z).
// Pixels: u = fx x + cx, v = fy y + cy. Pixel centres sit at integer coordinates: the pixel in
// column i, row j covers [i - 0.5, i + 0.5] x [j - 0.5, j + 0.5] (OpenCV's and AprilTag's convention),
// so the image spans u in [-0.5, width - 0.5].

#include <Eigen/Core>
#include <optional>

namespace esm {

struct PinholeCamera {
  double fx = 600.0;
  double fy = 600.0;
  double cx = 319.5;
  double cy = 239.5;
  int width = 640;
  int height = 480;
};

// Why a camera could not see a point.
enum class Visibility { visible, behind_camera, outside_image };

Eigen::Vector2d normalised_to_pixel(const PinholeCamera& camera, const Eigen::Vector2d& xy);
Eigen::Vector2d pixel_to_normalised(const PinholeCamera& camera, const Eigen::Vector2d& uv);

// Pixel of a point given in the camera frame; nullopt when Z <= min_depth.
std::optional<Eigen::Vector2d> project_to_pixel(const PinholeCamera& camera,
                                                const Eigen::Vector3d& point_in_camera,
                                                double min_depth = 1e-9);

// Whether the point is in front of the camera (Z > min_depth) and inside the image, shrunk by
// margin_px on every side.
Visibility visibility(const PinholeCamera& camera, const Eigen::Vector3d& point_in_camera,
                      double margin_px = 0.0, double min_depth = 1e-9);

}  // namespace esm
