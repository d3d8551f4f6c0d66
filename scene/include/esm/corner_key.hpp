#pragma once
// The name of one tag corner: (tag id, corner index 0-3), in AprilTag's corner order (see scene.hpp).
// Features from the scene and from the detector are matched by this key.

#include <compare>

namespace esm {

struct CornerKey {
  int tag_id = 0;
  int corner = 0;

  friend auto operator<=>(const CornerKey&, const CornerKey&) = default;
};

}  // namespace esm
