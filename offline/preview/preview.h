// Pictures for a person to check a result (a marker map, patches, parts): meshes in orthographic
// panels, flat shaded by a z-buffered software rasteriser, optionally one colour per triangle,
// markers as dots with labels (hidden ones hollow, flagged ones red), lines and text, as PNG.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace boneless::preview {

using Rgb = std::array<std::uint8_t, 3>;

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

// An orthographic view: screen right and up, and `toward` from the mesh to the camera.
struct View {
  Vec3f right, up, toward;
};
// The view looking at the front of a character whose up and facing direction are given (up and
// front need not be orthogonal, but must not be parallel: BONELESS_ASSERT).
View front_view(const Vec3f& up, const Vec3f& front);
// The view from the character's left side.
View side_view(const Vec3f& up, const Vec3f& front);

// One panel of a picture: a mesh seen in a view, each triangle flat shaded in its own colour.
struct Panel {
  const Mesh* mesh = nullptr;     // nullptr or empty: a blank panel (with its title)
  std::vector<Rgb> face_colours;  // empty: skin tone in front, blue-grey back faces; else one per triangle
  std::vector<PreviewMarker> markers;
  View view{Vec3f::UnitX(), Vec3f::UnitY(), Vec3f::UnitZ()};
  std::string title;
};

// The panels side by side, each panel_width x panel_height, separated by black lines. Each panel
// fits its mesh and markers with a margin. face_colours of the wrong length is a caller bug
// (BONELESS_ASSERT).
RgbImage render_panels(std::span<const Panel> panels, int panel_width, int panel_height, int label_scale = 2);

// A distinct, saturated colour for a part or patch label (deterministic; neighbouring labels differ).
Rgb label_colour(std::uint32_t label);

// Writes an image as PNG atomically (stb_image_write). Throws InputError on I/O failure.
void write_png(const RgbImage& image, const std::filesystem::path& path);

// Front view (left panel) and side view seen from the character's left (right panel).
// up and front must not be parallel (BONELESS_ASSERT). An empty mesh gives blank panels.
RgbImage render_preview(const Mesh& mesh, std::span<const PreviewMarker> markers, const PreviewOptions& options);

// Renders and writes a PNG atomically. Throws InputError on I/O failure.
void write_preview_png(const Mesh& mesh, std::span<const PreviewMarker> markers, const PreviewOptions& options,
                       const std::filesystem::path& path);

// Draws text with the built-in 5x7 font (A-Z, 0-9, - _ : . ; lower case drawn as upper case,
// other characters as '?') with its top-left corner at (x, y), clipped to the image.
void draw_text(RgbImage& image, int x, int y, const std::string& text, std::array<std::uint8_t, 3> colour, int scale);

// Draws a line segment `width` pixels wide, clipped to the image.
void draw_line(RgbImage& image, float x0, float y0, float x1, float y1, Rgb colour, int width = 1);

}  // namespace boneless::preview
