// A picture for a person to check a marker map: the mesh from the front and from the side
// (orthographic, flat shaded, z-buffered software rasteriser), each marker as a dot with its
// label. Markers hidden behind the surface are drawn hollow; flagged markers in red.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace boneless::prep {

struct PreviewMarker {
  std::string label;  // drawn after the last ':' (C3D subject prefixes are left out)
  Vec3f position;     // mesh space
  bool flagged = false;
};

struct PreviewOptions {
  int panel_width = 700;   // pixels per view
  int panel_height = 1000;
  Vec3f up = Vec3f::UnitY();
  Vec3f front = Vec3f::UnitZ();  // the direction the character faces (front view looks at it)
  int label_scale = 2;           // font pixel size
};

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const std::size_t i = 3 * (std::size_t(y) * std::size_t(width) + std::size_t(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

// Front view (left panel) and side view seen from the character's left (right panel).
// up and front must not be parallel (BONELESS_ASSERT). An empty mesh gives blank panels.
RgbImage render_preview(const Mesh& mesh, std::span<const PreviewMarker> markers, const PreviewOptions& options);

// Renders and writes a PNG atomically (stb_image_write). Throws InputError on I/O failure.
void write_preview_png(const Mesh& mesh, std::span<const PreviewMarker> markers, const PreviewOptions& options,
                       const std::filesystem::path& path);

// Draws text with the built-in 5x7 font (A-Z, 0-9, - _ : . ; lower case drawn as upper case,
// other characters as '?') with its top-left corner at (x, y), clipped to the image.
void draw_text(RgbImage& image, int x, int y, const std::string& text, std::array<std::uint8_t, 3> colour, int scale);

}  // namespace boneless::prep
