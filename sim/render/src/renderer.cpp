#include "esm/renderer.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "tag_bitmap.hpp"

namespace esm {

void validate(const RenderOptions& o) {
  auto level = [](double g) { return g >= 0.0 && g <= 255.0; };
  if (o.supersampling < 1 || o.supersampling > 8) throw std::invalid_argument("render: supersampling must be 1-8");
  if (!level(o.black) || !level(o.white) || !level(o.background)) {
    throw std::invalid_argument("render: grey levels must be in [0, 255]");
  }
  if (!(o.white > o.black)) throw std::invalid_argument("render: white must be brighter than black");
  if (!(o.blur_sigma >= 0.0)) throw std::invalid_argument("render: blur_sigma must be >= 0");
  if (!(o.noise_sigma >= 0.0)) throw std::invalid_argument("render: noise_sigma must be >= 0");
  if (!(o.near_m > 0.0) || !(o.far_m > o.near_m)) throw std::invalid_argument("render: need 0 < near_m < far_m");
}

namespace {

// Maps camera-frame points to GL clip coordinates so that, in an image of width x height read top row
// first (OSMESA_Y_UP = 0), a point lands on the pixel camera.hpp gives it. GL puts pixel i's centre at
// window coordinate i + 0.5 and camera.hpp at u = i, hence the half pixel; rows are flipped because
// window y grows upwards.
Eigen::Matrix4d gl_projection(double fx, double fy, double cx, double cy, int width, int height, double n,
                              double f) {
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * fx / width;
  P(0, 2) = 2.0 * (cx + 0.5) / width - 1.0;
  P(1, 1) = -2.0 * fy / height;
  P(1, 2) = 1.0 - 2.0 * (cy + 0.5) / height;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

struct Texture {
  GLuint name = 0;
  double half_extent_per_side = 0.0;  // half the bitmap's width, per metre of black square
};

}  // namespace

struct Renderer::Impl {
  RenderOptions options;
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  int buffer_width = 0;
  int buffer_height = 0;
  std::map<std::pair<std::string, int>, Texture> textures;
  // The distortion remap, for the camera it was made for (see distortion_map).
  struct DistortionMap {
    CameraCalibration camera;
    PinholeCamera ideal;  // the undistorted view to render: the camera's, widened to hold every ray
    cv::Mat x, y;         // per sample of the distorted image, where it lies in the ideal samples
  };
  DistortionMap distortion;
  cv::RNG rng;

  explicit Impl(const RenderOptions& o) : options(o), rng(o.noise_seed) {
    validate(options);
    context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!context) throw std::runtime_error("render: OSMesaCreateContextExt failed");
  }

  ~Impl() {
    if (context) OSMesaDestroyContext(context);
  }

  void make_current(int width, int height) {
    if (width != buffer_width || height != buffer_height) {
      buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
      buffer_width = width;
      buffer_height = height;
    }
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw std::runtime_error("render: OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                               std::to_string(height));
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);
  }

  const Texture& texture(const Tag& tag) {
    const auto key = std::make_pair(tag.family, tag.id);
    if (auto it = textures.find(key); it != textures.end()) return it->second;
    const TagBitmap bitmap = tag_bitmap(tag.family, tag.id);
    cv::Mat levels;
    bitmap.pixels.convertTo(levels, CV_8U, (options.white - options.black) / 255.0, options.black);
    Texture t;
    t.half_extent_per_side = 0.5 * bitmap.total_width / bitmap.width_at_border;
    glGenTextures(1, &t.name);
    glBindTexture(GL_TEXTURE_2D, t.name);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(levels.step1()));
    glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, levels.cols, levels.rows, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE,
                 levels.data);
    // Nearest texels keep the cell edges sharp; the supersampling does the anti-aliasing.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return textures.emplace(key, t).first->second;
  }

  void draw(const PinholeCamera& c, const Scene& scene, const Eigen::Isometry3d& T_world_camera, int k) {
    // Pixel u's k samples are the supersampled pixels k u .. k u + k - 1, centred on k u + (k - 1) / 2:
    // the supersampled camera is (k fx, k cx + (k - 1) / 2), and likewise for y.
    const double offset = 0.5 * (k - 1);
    const Eigen::Matrix4d P = gl_projection(k * c.fx, k * c.fy, k * c.cx + offset, k * c.cy + offset, k * c.width,
                                            k * c.height, options.near_m, options.far_m);
    glViewport(0, 0, k * c.width, k * c.height);
    const float g = static_cast<float>(options.background / 255.0);
    glClearColor(g, g, g, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(P.data());
    glMatrixMode(GL_MODELVIEW);
    const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
    for (const Tag& tag : scene.tags) {
      const Texture& t = texture(tag);
      const Eigen::Matrix4d M = (T_camera_world * tag.T_world_tag).matrix();
      glLoadMatrixd(M.data());
      glBindTexture(GL_TEXTURE_2D, t.name);
      const double h = t.half_extent_per_side * tag.side;
      // Texture row 0 is the bitmap's top row, at tag y = -h: the tag frame's x, y are the bitmap's.
      glBegin(GL_QUADS);
      glTexCoord2d(0, 0), glVertex3d(-h, -h, 0);
      glTexCoord2d(1, 0), glVertex3d(h, -h, 0);
      glTexCoord2d(1, 1), glVertex3d(h, h, 0);
      glTexCoord2d(0, 1), glVertex3d(-h, h, 0);
      glEnd();
    }
    glFinish();
    if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
      throw std::runtime_error("render: GL error " + std::to_string(error));
    }
  }

  static bool same_camera(const CameraCalibration& a, const CameraCalibration& b) {
    const PinholeCamera &p = a.pinhole, &q = b.pinhole;
    return a.distortion == b.distortion && p.fx == q.fx && p.fy == q.fy && p.cx == q.cx && p.cy == q.cy &&
           p.width == q.width && p.height == q.height;
  }

  // OpenCV's model maps a ray to a distorted pixel (cv::projectPoints); a distorted image is drawn by
  // looking up, for each of its k x k samples per pixel, the ray through it: cv::undistortPoints,
  // iterated to 1e-9 px (its default 5 iterations stop short of that where the distortion is strong). The
  // ideal view is rendered at the same k samples per pixel and widened, since under barrel distortion
  // the distorted image's corners see rays outside the undistorted image. The samples are then
  // averaged as in the ideal render, so edges keep their coverage-weighted grey levels.
  const DistortionMap& distortion_map(const CameraCalibration& camera) {
    if (!distortion.x.empty() && same_camera(distortion.camera, camera)) return distortion;
    const PinholeCamera& c = camera.pinhole;
    const int k = options.supersampling;
    // The rays through a grid of whole pixels from -1 to width (and height), then interpolated to the
    // samples: the map is smooth, so bilinear interpolation over one pixel errs by ~1e-4 px, and it
    // costs 1/k^2 of the undistortions.
    const int gw = c.width + 2, gh = c.height + 2;
    std::vector<cv::Point2d> grid;
    grid.reserve(static_cast<std::size_t>(gw) * gh);
    for (int v = -1; v <= c.height; ++v) {
      for (int u = -1; u <= c.width; ++u) grid.emplace_back(u, v);
    }
    const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    std::vector<cv::Point2d> ideal;
    cv::undistortPoints(grid, ideal, K, camera.distortion, cv::noArray(), K,
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-9));
    // Widen the ideal view to the rays' extent, by at most one image size on each side.
    double x_min = 0, y_min = 0, x_max = c.width - 1.0, y_max = c.height - 1.0;
    for (const cv::Point2d& p : ideal) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      x_min = std::min(x_min, p.x), x_max = std::max(x_max, p.x);
      y_min = std::min(y_min, p.y), y_max = std::max(y_max, p.y);
    }
    const int left = std::min(c.width, static_cast<int>(std::ceil(-x_min)) + 1);
    const int top = std::min(c.height, static_cast<int>(std::ceil(-y_min)) + 1);
    const int right = std::min(c.width, static_cast<int>(std::ceil(x_max - (c.width - 1))) + 1);
    const int bottom = std::min(c.height, static_cast<int>(std::ceil(y_max - (c.height - 1))) + 1);
    distortion.ideal = {c.fx, c.fy, c.cx + left, c.cy + top, c.width + left + right, c.height + top + bottom};
    // Sample (i, j) of the distorted image sits at pixel ((i + 0.5) / k - 0.5, (j + 0.5) / k - 0.5); ideal
    // pixel u holds the samples k u .. k u + k - 1, centred on k u + (k - 1) / 2 (see draw).
    distortion.x.create(k * c.height, k * c.width, CV_32F);
    distortion.y.create(k * c.height, k * c.width, CV_32F);
    const double offset = 0.5 * (k - 1);
    for (int j = 0; j < k * c.height; ++j) {
      const double gy = (j + 0.5) / k - 0.5 + 1.0;
      const int y0 = static_cast<int>(std::floor(gy));
      const double fy = gy - y0;
      for (int i = 0; i < k * c.width; ++i) {
        const double gx = (i + 0.5) / k - 0.5 + 1.0;
        const int x0 = static_cast<int>(std::floor(gx));
        const double fx = gx - x0;
        const cv::Point2d& a = ideal[static_cast<std::size_t>(y0) * gw + x0];
        const cv::Point2d& b = ideal[static_cast<std::size_t>(y0) * gw + x0 + 1];
        const cv::Point2d& d = ideal[static_cast<std::size_t>(y0 + 1) * gw + x0];
        const cv::Point2d& e = ideal[static_cast<std::size_t>(y0 + 1) * gw + x0 + 1];
        const cv::Point2d p = (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * d + fx * e);
        const bool finite = std::isfinite(p.x) && std::isfinite(p.y);
        distortion.x.at<float>(j, i) = finite ? static_cast<float>(k * (p.x + left) + offset) : -1e6f;
        distortion.y.at<float>(j, i) = finite ? static_cast<float>(k * (p.y + top) + offset) : -1e6f;
      }
    }
    distortion.camera = camera;
    return distortion;
  }

  // The k x k samples per pixel of the view from camera c, as 8-bit grey.
  cv::Mat draw_samples(const PinholeCamera& c, const Scene& scene, const Eigen::Isometry3d& T_world_camera) {
    const int k = options.supersampling;
    make_current(k * c.width, k * c.height);
    draw(c, scene, T_world_camera, k);
    const cv::Mat rgba(k * c.height, k * c.width, CV_8UC4, buffer.data());
    cv::Mat grey;
    cv::extractChannel(rgba, grey, 0);
    return grey;
  }

  cv::Mat render(const Scene& scene, const Eigen::Isometry3d& T_world_camera) {
    validate(scene.camera);
    const PinholeCamera& c = scene.camera.pinhole;
    const bool distort = options.distort && scene.camera.has_distortion();
    cv::Mat image;
    if (distort) {
      const DistortionMap& map = distortion_map(scene.camera);
      cv::Mat ideal, samples;
      draw_samples(map.ideal, scene, T_world_camera).convertTo(ideal, CV_32F);
      cv::remap(ideal, samples, map.x, map.y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(options.background));
      cv::resize(samples, image, cv::Size(c.width, c.height), 0, 0, cv::INTER_AREA);
    } else {
      // INTER_AREA with an integer factor is the box filter that averages each pixel's samples.
      cv::resize(draw_samples(c, scene, T_world_camera), image, cv::Size(c.width, c.height), 0, 0, cv::INTER_AREA);
      if (options.blur_sigma == 0.0 && options.noise_sigma == 0.0) return image;
      image.convertTo(image, CV_32F);
    }
    if (options.blur_sigma > 0.0) cv::GaussianBlur(image, image, cv::Size(), options.blur_sigma);
    if (options.noise_sigma > 0.0) {
      cv::Mat noise(image.size(), CV_32F);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
      image += noise;
    }
    image.convertTo(image, CV_8U);
    return image;
  }
};

Renderer::Renderer(const RenderOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

cv::Mat Renderer::render(const Scene& scene, const Eigen::Isometry3d& T_world_camera) {
  return impl_->render(scene, T_world_camera);
}

}  // namespace esm
