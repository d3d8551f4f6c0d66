#include "tag_bitmap.hpp"

#include "esm/tag_family.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <memory>
#include <stdexcept>

namespace esm {

TagBitmap tag_bitmap(const std::string& family, int id) {
  const TagFamilyPtr fam = make_tag_family(family);
  {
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
}

}  // namespace esm
