#pragma once
// AprilTag's tag families by name: the detector needs their codes, the renderer their bitmaps.

#include <apriltag/apriltag.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace esm {

using TagFamilyPtr = std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)>;

// Every family Debian's AprilTag 3.3 ships, tag36h11 first.
std::vector<std::string> tag_family_names();

// Throws std::invalid_argument, listing the known families, when the name is not one.
TagFamilyPtr make_tag_family(std::string_view name);

}  // namespace esm
