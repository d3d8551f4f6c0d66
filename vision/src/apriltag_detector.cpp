#include "esm/apriltag_detector.hpp"

#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

namespace esm {

namespace {

struct FamilyFunctions {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

constexpr FamilyFunctions kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

// AprilTag puts pixel centres at half-integer coordinates (pixel i covers [i, i + 1]); camera.hpp puts
// them at integers. Measured on rendered tags: raw corners sit (+0.50, +0.50) px from the projected
// truth. AprilTag issue #121 reports the same.
constexpr double kAprilTagPixelCentre = 0.5;

using FamilyPtr = std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)>;

void no_family(apriltag_family_t*) {}

FamilyPtr create_family(const std::string& name) {
  for (const auto& f : kFamilies) {
    if (name == f.name) return FamilyPtr(f.create(), f.destroy);
  }
  return FamilyPtr(nullptr, no_family);
}

std::vector<std::string> family_names() {
  std::vector<std::string> names;
  for (const auto& f : kFamilies) names.emplace_back(f.name);
  return names;
}

}  // namespace

std::vector<std::string> apriltag_families() { return family_names(); }

void validate(const AprilTagOptions& o) {
  const auto names = family_names();
  if (std::find(names.begin(), names.end(), o.family) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("apriltag: unknown family '" + o.family + "' (known: " + list + ")");
  }
  if (!(o.quad_decimate >= 1.0f)) throw std::invalid_argument("apriltag: quad_decimate must be >= 1");
  if (!(o.quad_sigma >= 0.0f)) throw std::invalid_argument("apriltag: quad_sigma must be >= 0");
  if (!(o.decode_sharpening >= 0.0)) throw std::invalid_argument("apriltag: decode_sharpening must be >= 0");
  if (o.nthreads < 1) throw std::invalid_argument("apriltag: nthreads must be >= 1");
  if (!(o.min_decision_margin >= 0.0f)) throw std::invalid_argument("apriltag: min_decision_margin must be >= 0");
  if (o.max_hamming < 0 || o.max_hamming > 3) throw std::invalid_argument("apriltag: max_hamming must be 0-3");
}

struct AprilTagDetector::Impl {
  AprilTagOptions options;
  FamilyPtr family;  // declared before the detector, which refers to it, so it is destroyed after
  std::unique_ptr<apriltag_detector_t, void (*)(apriltag_detector_t*)> detector;

  explicit Impl(const AprilTagOptions& o)
      : options((validate(o), o)), family(create_family(o.family)),
        detector(apriltag_detector_create(), apriltag_detector_destroy) {
    apriltag_detector_add_family_bits(detector.get(), family.get(), options.max_hamming);
    detector->quad_decimate = options.quad_decimate;
    detector->quad_sigma = options.quad_sigma;
    detector->refine_edges = options.refine_edges;
    detector->decode_sharpening = options.decode_sharpening;
    detector->nthreads = options.nthreads;
  }
};

AprilTagDetector::AprilTagDetector(const AprilTagOptions& options) : impl_(std::make_unique<Impl>(options)) {}
AprilTagDetector::~AprilTagDetector() = default;
AprilTagDetector::AprilTagDetector(AprilTagDetector&&) noexcept = default;
AprilTagDetector& AprilTagDetector::operator=(AprilTagDetector&&) noexcept = default;

const AprilTagOptions& AprilTagDetector::options() const { return impl_->options; }

std::vector<TagDetection> AprilTagDetector::detect(const cv::Mat& grey) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("apriltag: the image must be 8-bit grey (CV_8UC1)");
  if (grey.empty()) return {};
  image_u8_t image{grey.cols, grey.rows, static_cast<std::int32_t>(grey.step[0]), grey.data};
  zarray_t* found = apriltag_detector_detect(impl_->detector.get(), &image);
  std::vector<TagDetection> out;
  out.reserve(static_cast<std::size_t>(zarray_size(found)));
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found, i, &d);
    if (d->hamming > impl_->options.max_hamming || d->decision_margin < impl_->options.min_decision_margin) continue;
    TagDetection t;
    t.id = d->id;
    t.hamming = d->hamming;
    t.decision_margin = d->decision_margin;
    for (int k = 0; k < 4; ++k) t.corners_px[k] = {d->p[k][0] - kAprilTagPixelCentre, d->p[k][1] - kAprilTagPixelCentre};
    t.centre_px = {d->c[0] - kAprilTagPixelCentre, d->c[1] - kAprilTagPixelCentre};
    out.push_back(t);
  }
  apriltag_detections_destroy(found);
  std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  return out;
}

}  // namespace esm
