// esm-render: one image of a scene, seen from a camera pose.

#include <cstdio>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "esm/renderer.hpp"
#include "esm/scene.hpp"

namespace {

constexpr const char* kUsage = R"(Usage: esm-render [--scene S] [--pose tx,ty,tz,rx,ry,rz] --out FRAME.png [options]

Renders the scene's AprilTags, as its camera sees them from the pose, into an 8-bit grey image.

  --scene S             scene file (default: scene/scenes/default.yaml)
  --pose P              camera in the world, T_world_camera: translation (m), then the rotation
                        vector (rad); default 0,0,-1,0,0,0 (1 m in front of the default tag)
  --out FILE            image to write (any format OpenCV writes: .png, .pgm, ...)
  --supersampling K     samples per pixel along each axis (default 4)
  --noise SIGMA         additive Gaussian noise, grey levels (default 0)
  --blur SIGMA          Gaussian blur, pixels (default 0)
  --distort             apply the camera's lens distortion from the scene
  --seed N              noise seed (default 1)
  -h, --help            this text
)";

struct Config {
  std::string scene = ESM_DEFAULT_SCENE;
  esm::Vector6d pose = (esm::Vector6d() << 0, 0, -1, 0, 0, 0).finished();
  std::string out;
  esm::RenderOptions render;
};

double parse_number(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) throw std::invalid_argument(flag + ": '" + text + "' is not a number");
  return value;
}

esm::Vector6d parse_pose(const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) values.push_back(parse_number("--pose", item));
  if (values.size() != 6) throw std::invalid_argument("--pose needs 6 numbers tx,ty,tz,rx,ry,rz, got '" + text + "'");
  return esm::Vector6d(values.data());
}

Config parse(int argc, char** argv) {
  Config c;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
      return argv[++i];
    };
    if (flag == "-h" || flag == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (flag == "--scene") {
      c.scene = value();
    } else if (flag == "--pose") {
      c.pose = parse_pose(value());
    } else if (flag == "--out") {
      c.out = value();
    } else if (flag == "--supersampling") {
      c.render.supersampling = static_cast<int>(parse_number(flag, value()));
    } else if (flag == "--noise") {
      c.render.noise_sigma = parse_number(flag, value());
    } else if (flag == "--blur") {
      c.render.blur_sigma = parse_number(flag, value());
    } else if (flag == "--distort") {
      c.render.distort = true;
    } else if (flag == "--seed") {
      c.render.noise_seed = static_cast<std::uint64_t>(parse_number(flag, value()));
    } else {
      throw std::invalid_argument("unknown argument '" + flag + "'");
    }
  }
  if (c.out.empty()) throw std::invalid_argument("--out FILE is required");
  esm::validate(c.render);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  Config config;
  try {
    config = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "esm-render: %s\n(see esm-render --help)\n", e.what());
    return 2;
  }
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
