#pragma once
// Shared by the vision tests: the default scene, a rendered view of it, a scratch folder.

#include <filesystem>
#include <string>

#include <unistd.h>

#include "esm/renderer.hpp"
#include "esm/scene.hpp"

namespace esm::test {

inline Scene default_scene() { return load_scene(ESM_SCENE_DIR "/default.yaml"); }

// A camera 1 m in front of the world origin, facing the default scene's tag.
inline Eigen::Isometry3d facing_camera(double distance = 1.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.01, -0.02, -distance);
  return T;
}

inline cv::Mat render(const Scene& scene, const Eigen::Isometry3d& T_world_camera = facing_camera()) {
  static Renderer renderer;
  return renderer.render(scene, T_world_camera);
}

// A fresh folder, removed with the object.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() { std::filesystem::remove_all(path); }
  std::string operator/(const std::string& file) const { return (path / file).string(); }
};

}  // namespace esm::test
