#include "esm/domain_study.hpp"

#include <stdexcept>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <thread>

namespace esm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxRedraws = 10000;

// One generator per (seed, stream, sample): streams keep the start and the noise independent.
std::mt19937_64 generator(std::uint64_t seed, std::uint64_t stream, long sample) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(sample),
                    static_cast<std::uint32_t>(static_cast<std::uint64_t>(sample) >> 32)};
  return std::mt19937_64(seq);
}

Eigen::Vector3d uniform_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d v;
  do {
    v = {normal(rng), normal(rng), normal(rng)};
  } while (v.norm() < 1e-9);
  return v.normalized();
}

Eigen::Vector3d target_centre() { return default_target().rowwise().mean(); }

bool target_visible(const Eigen::Isometry3d& pose) {
  const PinholeCamera camera = domain_camera();
  const Eigen::Matrix3Xd in_camera = pose.inverse() * default_target();
  for (Eigen::Index i = 0; i < in_camera.cols(); ++i) {
    if (visibility(camera, in_camera.col(i)) != Visibility::visible) return false;
  }
  return true;
}

double sweep_max_angle(const DomainOptions& options) {
  if (options.max_angle > 0.0) return options.max_angle;
  return options.sweep == Sweep::rz ? std::numbers::pi : 120.0 * std::numbers::pi / 180.0;
}

DomainStart draw_once(const DomainOptions& options, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d C = target_centre();
  DomainStart start;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (options.sweep == Sweep::rz) {
    start.angle = sweep_max_angle(options) * unit(rng);
    const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
    R = Eigen::AngleAxisd(sign * start.angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  if (options.sweep == Sweep::rotation || options.sweep == Sweep::combined) {
    start.angle = sweep_max_angle(options) * unit(rng);
    R = Eigen::AngleAxisd(start.angle, uniform_direction(rng)).toRotationMatrix();
    t = C - R * C;
  }
  if (options.sweep == Sweep::translation || options.sweep == Sweep::combined) {
    t += options.max_offset_ratio * C.norm() * unit(rng) * uniform_direction(rng);
  }
  start.pose.linear() = R;
  start.pose.translation() = t;
  start.translation = t.norm();
  return start;
}

// What the law is given: the true features re-measured through the perturbation.
class PerturbedMeasurement {
 public:
  PerturbedMeasurement(const Perturbation& p, std::mt19937_64 noise)
      : perturbation_(p), noise_(std::move(noise)), truth_camera_(domain_camera()), law_camera_(truth_camera_) {
    law_camera_.fx *= 1.0 + p.focal_error;
    law_camera_.fy *= 1.0 + p.focal_error;
    law_camera_.cx += p.principal_error_px;
    law_camera_.cy += p.principal_error_px;
  }

  void desired(const PointFeatures& truth, PointFeatures& seen) {
    desired_depth_ = truth.depth;
    remeasure(truth, seen, false);
  }

  void current(const PointFeatures& truth, PointFeatures& seen) { remeasure(truth, seen, true); }

 private:
  void remeasure(const PointFeatures& truth, PointFeatures& seen, bool noisy) {
    for (Eigen::Index i = 0; i < truth.size(); ++i) {
      Eigen::Vector2d uv = normalised_to_pixel(truth_camera_, truth.xy.col(i));
      if (noisy && perturbation_.noise_px > 0.0) uv += perturbation_.noise_px * Eigen::Vector2d(normal_(noise_), normal_(noise_));
      seen.xy.col(i) = pixel_to_normalised(law_camera_, uv);
      const double depth = perturbation_.use_desired_depth ? desired_depth_(i) : truth.depth(i);
      seen.depth(i) = perturbation_.depth_scale * depth;
    }
  }

  Perturbation perturbation_;
  std::mt19937_64 noise_;
  std::normal_distribution<double> normal_;
  PinholeCamera truth_camera_, law_camera_;
  Eigen::VectorXd desired_depth_;
};

DomainRecord run_one(const DomainOptions& options, const Law<6>* law, long sample, const DomainStart& start) {
  IbvsScenario scenario;
  scenario.target = default_target();
  scenario.start = pose_vector(start.pose);
  scenario.camera = domain_camera();

  IbvsRunOptions run;
  run.servo = options.servo;
  run.servo.law = law;
  run.max_iterations = options.max_iterations;
  const double points = static_cast<double>(scenario.target.cols());
  run.tolerance = options.tolerance_px / domain_camera().fx * std::sqrt(2.0 * points);

  PerturbedMeasurement measurement(options.perturbation, generator(options.seed, 1, sample));
  run.measurement.desired = [&](const PointFeatures& truth, PointFeatures& seen) { measurement.desired(truth, seen); };
  run.measurement.current = [&](int, const PointFeatures& truth, PointFeatures& seen) {
    measurement.current(truth, seen);
  };

  const IbvsResult result = run_ibvs(scenario, run);
  DomainRecord record;
  record.law = law;
  record.sample = sample;
  record.angle = start.angle;
  record.translation = start.translation;
  record.converged = result.converged;
  record.failure = result.failure;
  record.iterations = result.iterations;
  record.max_abs_tz = result.max_abs_tz;
  // The geodesic to where the run stopped, within the tolerance of the goal, not to the goal itself.
  const double reach = target_centre().norm();
  const Eigen::Isometry3d travel = start.pose.inverse() * result.final_pose;
  const double geodesic = (result.final_pose.translation() - start.pose.translation()).norm() +
                          reach * Eigen::AngleAxisd(travel.linear()).angle();
  const double path = result.path_length + reach * result.rotation_path;
  if (!result.converged) {
    record.path_ratio = kNaN;
  } else if (result.iterations == 0) {
    record.path_ratio = 1.0;  // it started within the tolerance and never moved: trivially on its geodesic
  } else {
    record.path_ratio = geodesic > 0.0 ? path / geodesic : std::numeric_limits<double>::infinity();
  }
  return record;
}

double median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

}  // namespace

std::string_view sweep_name(Sweep sweep) {
  switch (sweep) {
    case Sweep::rz: return "rz";
    case Sweep::rotation: return "rotation";
    case Sweep::translation: return "translation";
    case Sweep::combined: return "combined";
  }
  return "?";
}

std::optional<Sweep> sweep_from_name(std::string_view name) {
  for (Sweep s : {Sweep::rz, Sweep::rotation, Sweep::translation, Sweep::combined}) {
    if (sweep_name(s) == name) return s;
  }
  return std::nullopt;
}

std::string describe(const Perturbation& p) {
  std::ostringstream out;
  const char* separator = "";
  auto item = [&](const auto&... parts) {
    out << separator;
    (out << ... << parts);
    separator = ", ";
  };
  if (p.noise_px > 0.0) item("noise ", p.noise_px, " px");
  if (p.use_desired_depth) item("desired depths");
  if (p.depth_scale != 1.0) item("depth x", p.depth_scale);
  if (p.focal_error != 0.0) item("focal ", std::showpos, 100.0 * p.focal_error, std::noshowpos, " %");
  if (p.principal_error_px != 0.0) item("principal point ", std::showpos, p.principal_error_px, std::noshowpos, " px");
  const std::string text = out.str();
  return text.empty() ? "none" : text;
}

PinholeCamera domain_camera() { return PinholeCamera{600.0, 600.0, 319.5, 239.5, 640, 480}; }

void validate(const DomainOptions& options) {
  if (options.samples <= 0) throw std::invalid_argument("--samples must be positive");
  if (options.shard.count < 1 || options.shard.index < 1 || options.shard.index > options.shard.count) {
    throw std::invalid_argument("--shard K/N needs 1 <= K <= N");
  }
  if (options.shard.count > options.samples) throw std::invalid_argument("--shard K/N: N must not exceed --samples");
  if (!(options.max_angle >= 0.0 && options.max_angle <= std::numbers::pi)) throw std::invalid_argument("--max-angle must be in [0, pi]");
  if (!(options.max_offset_ratio >= 0.0 && options.max_offset_ratio < 1.0)) throw std::invalid_argument("--max-offset must be in [0, 1)");
  if (!(options.tolerance_px > 0.0)) throw std::invalid_argument("--tol-px must be positive");
  if (options.max_iterations <= 0) throw std::invalid_argument("--max-iter must be positive");
  const Perturbation& p = options.perturbation;
  if (!(p.noise_px >= 0.0 && std::isfinite(p.noise_px))) throw std::invalid_argument("--noise-px must be a non-negative number");
  if (!(p.depth_scale > 0.0 && std::isfinite(p.depth_scale))) throw std::invalid_argument("--depth-scale must be positive");
  if (!(p.focal_error > -0.5 && p.focal_error < 0.5)) throw std::invalid_argument("--focal-error must be within +-50 %");
  if (!std::isfinite(p.principal_error_px)) throw std::invalid_argument("--principal-error must be a number");
  for (const Law<6>* law : options.laws) {
    if (law == nullptr) throw std::invalid_argument("unknown law");
  }
  validate(options.servo);
}

DomainStart draw_start(const DomainOptions& options, long index) {
  std::mt19937_64 rng = generator(options.seed, 0x5a4d0000u + static_cast<unsigned>(options.sweep), index);
  for (int redraws = 0; redraws < kMaxRedraws; ++redraws) {
    DomainStart start = draw_once(options, rng);
    if (target_visible(start.pose)) {
      start.redraws = redraws;
      return start;
    }
  }
  DomainStart fallback;
  fallback.redraws = kMaxRedraws;
  return fallback;
}

SampleRange shard_samples(const DomainOptions& options) {
  const Shard& s = options.shard;
  return {(s.index - 1) * options.samples / s.count, s.index * options.samples / s.count};
}

std::vector<DomainRecord> run_domain_study(const DomainOptions& options,
                                           const std::function<void(long, long)>& progress) {
  std::vector<const Law<6>*> laws = options.laws;
  if (laws.empty()) {
    for (const Law<6>& law : esm::laws<6>()) laws.push_back(&law);
  }
  const SampleRange range = shard_samples(options);
  const long per_law = range.end - range.first;
  std::vector<DomainStart> starts(static_cast<std::size_t>(per_law));
  for (long i = 0; i < per_law; ++i) starts[static_cast<std::size_t>(i)] = draw_start(options, range.first + i);

  const long total = static_cast<long>(laws.size()) * per_law;
  std::vector<DomainRecord> records(static_cast<std::size_t>(total));
  std::atomic<long> next{0}, done{0};
  auto worker = [&] {
    for (long job = next++; job < total; job = next++) {
      const long offset = job % per_law;
      records[static_cast<std::size_t>(job)] =
          run_one(options, laws[static_cast<std::size_t>(job / per_law)], range.first + offset,
                  starts[static_cast<std::size_t>(offset)]);
      ++done;
    }
  };
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned count = options.threads > 0 ? static_cast<unsigned>(options.threads) : cores;
  std::vector<std::thread> threads;
  for (unsigned i = 0; i < count; ++i) threads.emplace_back(worker);
  while (done.load() < total) {
    std::this_thread::sleep_for(std::chrono::milliseconds(progress ? 200 : 20));
    if (progress) progress(done.load(), total);
  }
  for (std::thread& t : threads) t.join();
  return records;
}

std::vector<LawSummary> summarise(const std::vector<DomainRecord>& records) {
  std::vector<LawSummary> out;
  for (std::size_t begin = 0; begin < records.size();) {
    std::size_t end = begin;
    while (end < records.size() && records[end].law == records[begin].law) ++end;
    LawSummary summary;
    summary.law = records[begin].law;
    summary.runs = static_cast<long>(end - begin);
    std::vector<double> iterations, ratios;
    for (std::size_t i = begin; i < end; ++i) {
      if (!records[i].converged) continue;
      iterations.push_back(records[i].iterations);
      ratios.push_back(records[i].path_ratio);
    }
    summary.success = wilson_interval(static_cast<long>(iterations.size()), summary.runs);
    summary.median_iterations = median(iterations);
    summary.median_path_ratio = median(ratios);
    out.push_back(summary);
    begin = end;
  }
  return out;
}

}  // namespace esm
