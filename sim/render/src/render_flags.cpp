#include "esm/render_flags.hpp"

#include <string>

namespace esm {

void add_pixel_flags(FlagParser& flags, RenderOptions& options, std::string_view help_prefix) {
  const std::string prefix(help_prefix);
  flags.add_custom("pixel-filter", "F",
                   prefix + "area (each pixel the share of it each cell covers) or point (the samples' mean)",
                   std::string(describe(options.filter)),
                   [&options](std::string_view v) { options.filter = parse_pixel_filter(v); });
  flags.add("supersampling", prefix + "samples per pixel along each axis, averaged (point and 4: the 16-sample reference)",
            options.supersampling, "K");
}

}  // namespace esm
