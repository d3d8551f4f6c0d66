#pragma once
// The render's pixel flags, --pixel-filter and --supersampling, written once for every binary that
// renders (esm-render, esm-render-poses, esm-vision).

#include <string_view>

#include "esm/flag_parser.hpp"
#include "esm/renderer.hpp"

namespace esm {

// help_prefix goes before each flag's help ("render: " where the binary does more than render).
void add_pixel_flags(FlagParser& flags, RenderOptions& options, std::string_view help_prefix = "");

}  // namespace esm
