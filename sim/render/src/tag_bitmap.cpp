#include "tag_bitmap.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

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

}  // namespace

TagBitmap tag_bitmap(const std::string& family, int id) {
  for (const auto& f : kFamilies) {
    if (family != f.name) continue;
    const std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> fam(f.create(), f.destroy);
    if (id < 0 || static_cast<std::uint32_t>(id) >= fam->ncodes) {
      throw std::invalid_argument(family + " has no id " + std::to_string(id) + " (ids 0-" +
                                  std::to_string(fam->ncodes - 1) + ")");
    }
    const std::unique_ptr<image_u8_t, void (*)(image_u8_t*)> image(apriltag_to_image(fam.get(), id),
                                                                   image_u8_destroy);
    TagBitmap bitmap;
    // The image's stride is wider than its width (96 for tag36h11): honour it, then own a copy.
    bitmap.pixels = cv::Mat(image->height, image->width, CV_8UC1, image->buf, image->stride).clone();
    bitmap.width_at_border = fam->width_at_border;
    bitmap.total_width = fam->total_width;
    return bitmap;
  }
  throw std::invalid_argument("unknown tag family '" + family + "'");
}

}  // namespace esm
