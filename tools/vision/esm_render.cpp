// esm-render: one image of a scene, seen from a camera pose.

#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "esm/data_files.hpp"
#include "esm/flag_parser.hpp"
#include "esm/render_flags.hpp"
#include "esm/renderer.hpp"
#include "esm/scene.hpp"

namespace {

struct Config {
  std::string scene = esm::default_scene_path().string();
  esm::Vector6d pose = (esm::Vector6d() << 0, 0, -1, 0, 0, 0).finished();
  std::string out;
  esm::RenderOptions render;
};

std::optional<int> parse(int argc, char** argv, Config& c) {
  esm::FlagParser flags("esm-render",
                        "Renders the scene's AprilTags, as its camera sees them from the pose, into an 8-bit grey image.");
  flags.add("scene", "scene file", c.scene, "FILE");
  flags.add("pose", "camera in the world, T_world_camera: translation (m), then the rotation vector (rad); the default is 1 m in front of the default tag",
            std::span<double>(c.pose.data(), 6), "TX,TY,TZ,RX,RY,RZ");
  flags.add("out", "image to write (any format OpenCV writes: .png, .pgm, ...); required", c.out, "FILE");
  esm::add_pixel_flags(flags, c.render);
  flags.add("noise", "additive Gaussian noise, grey levels", c.render.noise_sigma, "SIGMA");
  flags.add("blur", "Gaussian blur, pixels", c.render.blur_sigma, "SIGMA");
  flags.add_switch("distort", "apply the camera's lens distortion from the scene", c.render.distort);
  std::int64_t seed = static_cast<std::int64_t>(c.render.noise_seed);
  flags.add("seed", "noise seed, >= 0", seed);
  if (const auto exit = flags.parse(argc, argv)) return exit;
  try {
    if (c.out.empty()) throw std::invalid_argument("--out FILE is required");
    if (seed < 0) throw std::invalid_argument("--seed must be >= 0");
    c.render.noise_seed = static_cast<std::uint64_t>(seed);
    esm::validate(c.render);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "esm-render: %s\n(see esm-render --help)\n", e.what());
    return 2;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  Config config;
  if (const auto exit = parse(argc, argv, config)) return *exit;
  try {
    const esm::Scene scene = esm::load_scene(config.scene);
    esm::Renderer renderer(config.render);
    const cv::Mat image = renderer.render(scene, esm::pose_from_vector(config.pose));
    if (!cv::imwrite(config.out, image)) throw std::runtime_error("cannot write '" + config.out + "'");
    std::printf("wrote %s (%dx%d, %zu tags)\n", config.out.c_str(), image.cols, image.rows, scene.tags.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "esm-render: %s\n", e.what());
    return 1;
  }
  return 0;
}
