#pragma once
// The convergence domain of each law: from how far can it start and still converge? The paper
// (Sec. VII) expects the second-order laws to have the larger domain and leaves it to future work;
// this measures it, by Monte Carlo, with noise, depth and calibration errors.
//
// Sampling. Sample i of a sweep depends only on (seed, sweep, i), never on threads or laws:
//  - rz:          theta ~ U(0, pi) with a random sign, about the optical axis; no translation.
//  - rotation:    axis uniform on the sphere, theta ~ U(0, 120 deg). The camera orbits the target's
//                 centre C by that rotation, so it keeps facing the target: R0 = R, t0 = C - R C.
//  - translation: direction uniform on the sphere, offset ~ U(0, 0.5 D), D the distance to C;
//                 the orientation is the desired one.
//  - combined:    the rotation of `rotation`, then the offset of `translation` added to t0.
// A start from which a point is outside the image is redrawn, and counted: the study asks which
// laws reach the goal, not which starts see the target.
//
// Camera: 640 x 480, f = 600 px, principal point at the centre. A run fails as soon as a point
// leaves the image or goes behind the camera, as the true projection sees it.
//
// Perturbations change what the law is given, never the simulated truth:
//  - noise_px: Gaussian noise of that sigma on every measured pixel coordinate, at every iteration
//    (the desired features were taught once, without noise);
//  - depth_scale: every depth the law uses is scaled; or use_desired_depth: each point's desired
//    depth is used at every pose, as systems without depth estimation do;
//  - focal_error (relative) and principal_error_px: the intrinsics the law uses to turn pixels into
//    normalised coordinates, for the current and the desired features alike.
//
// Path ratio = (translation path + D * rotation path) / (|t1 - t0| + D * angle(R0^T R1)), from the
// start (t0, R0) to where the run stopped (t1, R1): one radian counts as the arc a point at the
// target's distance sweeps. It is 1 for a straight translation together with a
// rotation about a fixed axis (the geodesic of R^3 x SO(3), the paper's ideal), more otherwise.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "esm/camera.hpp"
#include "esm/ibvs_simulation.hpp"
#include "esm/least_squares_laws.hpp"
#include "esm/wilson_interval.hpp"

namespace esm {

enum class Sweep { rz, rotation, translation, combined };

std::string_view sweep_name(Sweep sweep);
std::optional<Sweep> sweep_from_name(std::string_view name);

struct Perturbation {
  double noise_px = 0.0;
  double depth_scale = 1.0;
  bool use_desired_depth = false;
  double focal_error = 0.0;         // the law's fx, fy are (1 + focal_error) times the true ones
  double principal_error_px = 0.0;  // added to the law's cx and cy
};

// "none", or the perturbations that differ from none, e.g. "noise 0.5 px, depth x1.3".
std::string describe(const Perturbation& perturbation);

PinholeCamera domain_camera();  // 640 x 480, f = 600 px

// One of `count` disjoint parts of a study: samples [(index - 1) S / count, index S / count) of the
// S samples. Each sample depends only on (seed, sweep, sample), so N machines can run the N parts
// and `esm-experiment domain-merge` joins their CSVs into the whole study's, byte for byte.
struct Shard {
  long index = 1;  // 1..count
  long count = 1;
};

struct DomainOptions {
  Sweep sweep = Sweep::rz;
  long samples = 1000;
  std::uint64_t seed = 1;
  std::vector<const Law<6>*> laws;  // empty means every law
  Perturbation perturbation;
  double max_angle = 0.0;           // rad; 0 means the sweep's own (pi for rz, 120 deg otherwise)
  double max_offset_ratio = 0.5;    // of D, for translation and combined
  double tolerance_px = 0.5;        // converged when the RMS true pixel error is below this
  int max_iterations = 1500;
  ServoConfig servo = experiment_servo();  // the law is replaced by each of `laws`
  int threads = 0;                  // 0 means one per core
  Shard shard;
};

// The samples [first, end) that options.shard runs.
struct SampleRange {
  long first = 0;
  long end = 0;
};
SampleRange shard_samples(const DomainOptions& options);

// Throws std::invalid_argument naming what is wrong when the options are not usable.
void validate(const DomainOptions& options);

struct DomainStart {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // camera in the desired frame
  double angle = 0.0;        // theta0 (rad)
  double translation = 0.0;  // |t0| (m)
  int redraws = 0;           // starts thrown away because a point was out of view
};

// Sample `index` of the sweep, for the default target (ibvs_simulation.hpp) at the domain camera.
DomainStart draw_start(const DomainOptions& options, long index);

struct DomainRecord {
  const Law<6>* law = nullptr;
  long sample = 0;
  double angle = 0.0;
  double translation = 0.0;
  bool converged = false;
  RunFailure failure = RunFailure::none;
  int iterations = 0;
  double path_ratio = 0.0;  // NaN unless converged; 1 for a run that started within the tolerance
  double max_abs_tz = 0.0;
};

// Every law on every sample of the shard, on options.threads threads. progress(done, total) is called from the
// calling thread five times a second; records come out ordered by law, then sample.
std::vector<DomainRecord> run_domain_study(const DomainOptions& options,
                                           const std::function<void(long, long)>& progress = {});

struct LawSummary {
  const Law<6>* law = nullptr;
  long runs = 0;
  Proportion success;
  double median_iterations = 0.0;  // over the converged runs; NaN if none
  double median_path_ratio = 0.0;  // likewise
};

std::vector<LawSummary> summarise(const std::vector<DomainRecord>& records);

}  // namespace esm
