// Text overlay geometry: stb_easy_font's quads turned into triangles in pixel coordinates,
// over a translucent dark panel. Internal to the renderer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace boneless::runtime {

struct OverlayVertex {
  float x, y;              // pixels, origin top left, y down
  std::uint8_t rgba[4];
};

// Triangles (3 vertices each) for `text` ('\n' separates lines) at pixel (x, y) with glyphs
// scaled by `scale` (1 = about 7 px tall). Empty text: no vertices.
std::vector<OverlayVertex> build_overlay(const std::string& text, float x, float y, float scale);

}  // namespace boneless::runtime
