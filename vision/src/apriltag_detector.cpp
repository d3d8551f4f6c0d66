#include "esm/apriltag_detector.hpp"

#include "esm/tag_family.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>

namespace esm {

namespace {

// AprilTag puts pixel centres at half-integer coordinates (pixel i covers [i, i + 1]); camera.hpp puts
// them at integers. Measured on rendered tags: raw corners sit (+0.50, +0.50) px from the projected
// truth. AprilTag issue #121 reports the same.
constexpr double kAprilTagPixelCentre = 0.5;

}  // namespace

void validate(const AprilTagOptions& o) {
  make_tag_family(o.family);  // throws for an unknown family, listing the known ones
  if (!(o.quad_decimate >= 1.0f)) throw std::invalid_argument("apriltag: quad_decimate must be >= 1");
  if (!(o.quad_sigma >= 0.0f)) throw std::invalid_argument("apriltag: quad_sigma must be >= 0");
  if (!(o.decode_sharpening >= 0.0)) throw std::invalid_argument("apriltag: decode_sharpening must be >= 0");
  if (o.nthreads < 1) throw std::invalid_argument("apriltag: nthreads must be >= 1");
  if (!(o.min_decision_margin >= 0.0f)) throw std::invalid_argument("apriltag: min_decision_margin must be >= 0");
  if (o.max_hamming < 0 || o.max_hamming > 3) throw std::invalid_argument("apriltag: max_hamming must be 0-3");
}

struct AprilTagDetector::Impl {
  AprilTagOptions options;
  TagFamilyPtr family;  // declared before the detector, which refers to it, so it is destroyed after
  std::unique_ptr<apriltag_detector_t, void (*)(apriltag_detector_t*)> detector;

  explicit Impl(const AprilTagOptions& o)
      : options((validate(o), o)), family(make_tag_family(o.family)),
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

apriltag_detector* AprilTagDetector::native_handle() { return impl_->detector.get(); }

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
