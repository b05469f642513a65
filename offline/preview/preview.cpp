// Software preview of a marker map: orthographic flat-shaded rasterisation with a z-buffer, marker
// dots and labels in a built-in bitmap font, PNG through stb_image_write. (No dissertation
// chapter: this is a checking aid for the marker placement of chapter 6.)
#include "offline/preview/preview.h"

#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/atomic_file.h"
#include "core/error.h"

namespace boneless::preview {

namespace {

// 5x7 glyphs, one byte per row, bit 4 = leftmost column.
struct Glyph {
  char c;
  std::uint8_t rows[7];
};
constexpr Glyph kFont[] = {
    {'A', {14, 17, 17, 31, 17, 17, 17}}, {'B', {30, 17, 17, 30, 17, 17, 30}}, {'C', {14, 17, 16, 16, 16, 17, 14}},
    {'D', {30, 17, 17, 17, 17, 17, 30}}, {'E', {31, 16, 16, 30, 16, 16, 31}}, {'F', {31, 16, 16, 30, 16, 16, 16}},
    {'G', {14, 17, 16, 23, 17, 17, 15}}, {'H', {17, 17, 17, 31, 17, 17, 17}}, {'I', {14, 4, 4, 4, 4, 4, 14}},
    {'J', {7, 2, 2, 2, 2, 18, 12}},      {'K', {17, 18, 20, 24, 20, 18, 17}}, {'L', {16, 16, 16, 16, 16, 16, 31}},
    {'M', {17, 27, 21, 21, 17, 17, 17}}, {'N', {17, 17, 25, 21, 19, 17, 17}}, {'O', {14, 17, 17, 17, 17, 17, 14}},
    {'P', {30, 17, 17, 30, 16, 16, 16}}, {'Q', {14, 17, 17, 17, 21, 18, 13}}, {'R', {30, 17, 17, 30, 20, 18, 17}},
    {'S', {15, 16, 16, 14, 1, 1, 30}},   {'T', {31, 4, 4, 4, 4, 4, 4}},       {'U', {17, 17, 17, 17, 17, 17, 14}},
    {'V', {17, 17, 17, 17, 17, 10, 4}},  {'W', {17, 17, 17, 21, 21, 21, 10}}, {'X', {17, 17, 10, 4, 10, 17, 17}},
    {'Y', {17, 17, 17, 10, 4, 4, 4}},    {'Z', {31, 1, 2, 4, 8, 16, 31}},     {'0', {14, 17, 19, 21, 25, 17, 14}},
    {'1', {4, 12, 4, 4, 4, 4, 14}},      {'2', {14, 17, 1, 2, 4, 8, 31}},     {'3', {31, 2, 4, 2, 1, 17, 14}},
    {'4', {2, 6, 10, 18, 31, 2, 2}},     {'5', {31, 16, 30, 1, 1, 17, 14}},   {'6', {6, 8, 16, 30, 17, 17, 14}},
    {'7', {31, 1, 2, 4, 8, 8, 8}},       {'8', {14, 17, 17, 14, 17, 17, 14}}, {'9', {14, 17, 17, 15, 1, 2, 12}},
    {'-', {0, 0, 0, 31, 0, 0, 0}},       {'_', {0, 0, 0, 0, 0, 0, 31}},       {':', {0, 12, 12, 0, 12, 12, 0}},
    {'.', {0, 0, 0, 0, 0, 12, 12}},      {' ', {0, 0, 0, 0, 0, 0, 0}},        {'?', {14, 17, 1, 2, 4, 0, 4}},
};

const Glyph& glyph(char c) {
  if (c >= 'a' && c <= 'z') c = char(c - 'a' + 'A');
  for (const Glyph& g : kFont)
    if (g.c == c) return g;
  return kFont[sizeof(kFont) / sizeof(kFont[0]) - 1];
}

void put(RgbImage& im, int x, int y, std::array<std::uint8_t, 3> c) {
  if (x < 0 || y < 0 || x >= im.width || y >= im.height) return;
  const std::size_t i = 3 * (std::size_t(y) * std::size_t(im.width) + std::size_t(x));
  im.rgb[i] = c[0], im.rgb[i + 1] = c[1], im.rgb[i + 2] = c[2];
}

void disc(RgbImage& im, int cx, int cy, int r, std::array<std::uint8_t, 3> c, bool filled) {
  for (int y = -r; y <= r; ++y)
    for (int x = -r; x <= r; ++x) {
      const int d2 = x * x + y * y;
      if (d2 <= r * r && (filled || d2 >= (r - 2) * (r - 2))) put(im, cx + x, cy + y, c);
    }
}

// Rasterises one panel at x offset `x0`; draws markers and labels.
void render_view(RgbImage& im, int x0, int pw, int ph, const Panel& panel, int label_scale) {
  static const Mesh kEmpty;
  const Mesh& mesh = panel.mesh ? *panel.mesh : kEmpty;
  const std::span<const PreviewMarker> markers = panel.markers;
  const View& v = panel.view;
  const std::string& title = panel.title;
  BONELESS_ASSERT(panel.face_colours.empty() || panel.face_colours.size() == mesh.triangles.size(),
                  "preview: one face colour per triangle");
  std::vector<float> depth(std::size_t(pw) * std::size_t(ph), -std::numeric_limits<float>::infinity());
  // Fit the projected bounding box with a margin (markers included).
  float xmin = std::numeric_limits<float>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  auto fit = [&](const Vec3f& p) {
    const float a = p.dot(v.right), b = p.dot(v.up);
    xmin = std::min(xmin, a), xmax = std::max(xmax, a), ymin = std::min(ymin, b), ymax = std::max(ymax, b);
  };
  for (const Tri& t : mesh.triangles)  // referenced vertices only
    for (std::uint32_t v : t) fit(mesh.positions[v]);
  for (const PreviewMarker& m : markers) fit(m.position);
  if (!(xmax >= xmin)) return;
  const float margin = 40.0f;
  const float span = std::max((xmax - xmin) / (float(pw) - 2 * margin), (ymax - ymin) / (float(ph) - 2 * margin - 30));
  const float px = span > 0 ? 1.0f / span : 1.0f;
  const float cx = 0.5f * (xmin + xmax), cy = 0.5f * (ymin + ymax);
  auto project = [&](const Vec3f& p, float& sx, float& sy, float& sz) {
    sx = float(pw) * 0.5f + (p.dot(v.right) - cx) * px;
    sy = float(ph) * 0.5f + 15 - (p.dot(v.up) - cy) * px;
    sz = p.dot(v.toward);
  };
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Tri& t = mesh.triangles[f];
    float X[3], Y[3], Z[3];
    for (int k = 0; k < 3; ++k) project(mesh.positions[t[k]], X[k], Y[k], Z[k]);
    const Vec3f n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    const float nn = n.norm();
    if (!(nn > 0)) continue;
    const float lambert = std::abs(n.dot(v.toward)) / nn;
    const bool facing = n.dot(v.toward) > 0;
    const float shade = 0.25f + 0.75f * lambert;
    const Rgb base = !panel.face_colours.empty() ? panel.face_colours[f] : facing ? Rgb{220, 200, 180} : Rgb{120, 130, 160};
    const Rgb col{std::uint8_t(float(base[0]) * shade), std::uint8_t(float(base[1]) * shade), std::uint8_t(float(base[2]) * shade)};
    const float area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (std::abs(area) < 1e-12f) continue;
    const int bx0 = std::max(0, int(std::floor(std::min({X[0], X[1], X[2]}))));
    const int bx1 = std::min(pw - 1, int(std::ceil(std::max({X[0], X[1], X[2]}))));
    const int by0 = std::max(0, int(std::floor(std::min({Y[0], Y[1], Y[2]}))));
    const int by1 = std::min(ph - 1, int(std::ceil(std::max({Y[0], Y[1], Y[2]}))));
    for (int y = by0; y <= by1; ++y)
      for (int x = bx0; x <= bx1; ++x) {
        const float qx = float(x) + 0.5f, qy = float(y) + 0.5f;
        const float w0 = ((X[1] - qx) * (Y[2] - qy) - (X[2] - qx) * (Y[1] - qy)) / area;
        const float w1 = ((X[2] - qx) * (Y[0] - qy) - (X[0] - qx) * (Y[2] - qy)) / area;
        const float w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float z = w0 * Z[0] + w1 * Z[1] + w2 * Z[2];
        float& d = depth[std::size_t(y) * std::size_t(pw) + std::size_t(x)];
        if (z <= d) continue;
        d = z;
        put(im, x0 + x, y, col);
      }
  }
  const float eps = 0.01f * std::max(xmax - xmin, ymax - ymin);
  for (const PreviewMarker& m : markers) {
    float sx, sy, sz;
    project(m.position, sx, sy, sz);
    const int ix = int(sx), iy = int(sy);
    bool visible = true;
    if (ix >= 0 && iy >= 0 && ix < pw && iy < ph) visible = sz >= depth[std::size_t(iy) * std::size_t(pw) + std::size_t(ix)] - eps;
    const std::array<std::uint8_t, 3> col = m.flagged ? std::array<std::uint8_t, 3>{230, 20, 20}
                                                      : std::array<std::uint8_t, 3>{20, 170, 40};
    disc(im, x0 + ix, iy, 5, col, visible);
    const std::size_t colon = m.label.rfind(':');
    const std::string text = colon == std::string::npos ? m.label : m.label.substr(colon + 1);
    const std::array<std::uint8_t, 3> tc = visible ? std::array<std::uint8_t, 3>{10, 10, 90} : std::array<std::uint8_t, 3>{110, 110, 140};
    draw_text(im, x0 + ix + 7, iy - 3 * label_scale, text, tc, label_scale);
  }
  draw_text(im, x0 + 10, 10, title, {0, 0, 0}, 3);
}

}  // namespace

void draw_text(RgbImage& im, int x, int y, const std::string& text, std::array<std::uint8_t, 3> colour, int scale) {
  scale = std::max(1, scale);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph& g = glyph(text[i]);
    const int gx = x + int(i) * 6 * scale;
    for (int r = 0; r < 7; ++r)
      for (int c = 0; c < 5; ++c)
        if (g.rows[r] & (1u << (4 - c)))
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx) put(im, gx + c * scale + sx, y + r * scale + sy, colour);
  }
}

RgbImage render_preview(const Mesh& mesh, std::span<const PreviewMarker> markers, const PreviewOptions& o) {
  const std::vector<PreviewMarker> marker_list(markers.begin(), markers.end());
  const Panel panels[2] = {{&mesh, {}, marker_list, front_view(o.up, o.front), "FRONT"},
                           {&mesh, {}, marker_list, side_view(o.up, o.front), "SIDE"}};
  return render_panels(panels, o.panel_width, o.panel_height, o.label_scale);
}

View front_view(const Vec3f& up_in, const Vec3f& front_in) {
  const Vec3f up = up_in.normalized();
  Vec3f front = front_in - front_in.dot(up) * up;
  BONELESS_ASSERT(front.norm() > 1e-6f, "preview: up and front are parallel");
  front.normalize();
  return {up.cross(front), up, front};
}

View side_view(const Vec3f& up_in, const Vec3f& front_in) {
  const View f = front_view(up_in, front_in);
  const Vec3f left = f.toward.cross(f.up) * -1.0f;  // the character's left (camera on that side)
  return {f.up.cross(left), f.up, left};
}

RgbImage render_panels(std::span<const Panel> panels, int panel_width, int panel_height, int label_scale) {
  RgbImage im;
  im.width = int(panels.size()) * panel_width;
  im.height = panel_height;
  im.rgb.assign(std::size_t(im.width) * std::size_t(im.height) * 3, 245);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    render_view(im, int(p) * panel_width, panel_width, panel_height, panels[p], label_scale);
    if (p > 0)
      for (int y = 0; y < im.height; ++y) put(im, int(p) * panel_width, y, {0, 0, 0});
  }
  return im;
}

Rgb label_colour(std::uint32_t label) {
  // Golden-angle hue steps: neighbouring labels get far-apart hues; value alternates.
  const float h = std::fmod(float(label) * 137.508f, 360.0f) / 60.0f;
  const float s = 0.65f, val = (label % 2) ? 0.80f : 0.95f;
  const float c = val * s, x = c * (1 - std::abs(std::fmod(h, 2.0f) - 1)), m = val - c;
  float r = 0, g = 0, b = 0;
  if (h < 1) r = c, g = x; else if (h < 2) r = x, g = c; else if (h < 3) g = c, b = x;
  else if (h < 4) g = x, b = c; else if (h < 5) r = x, b = c; else r = c, b = x;
  return {std::uint8_t(255 * (r + m)), std::uint8_t(255 * (g + m)), std::uint8_t(255 * (b + m))};
}

void draw_line(RgbImage& im, float x0, float y0, float x1, float y1, Rgb colour, int width) {
  const float len = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  const int steps = std::max(1, int(std::ceil(len)));
  const int r = std::max(0, (width - 1) / 2);
  for (int i = 0; i <= steps; ++i) {
    const float t = float(i) / float(steps);
    const int x = int(std::lround(x0 + t * (x1 - x0))), y = int(std::lround(y0 + t * (y1 - y0)));
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) put(im, x + dx, y + dy, colour);
  }
}

void write_png(const RgbImage& im, const std::filesystem::path& path) {
  std::string bytes;
  if (im.width > 0 && im.height > 0)
    stbi_write_png_to_func(
        [](void* ctx, void* data, int size) { static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), std::size_t(size)); },
        &bytes, im.width, im.height, 3, im.rgb.data(), im.width * 3);
  if (bytes.empty()) throw InputError(path.string(), "", "PNG encoding failed");
  write_file_atomically(path, bytes);
}

void write_preview_png(const Mesh& mesh, std::span<const PreviewMarker> markers, const PreviewOptions& options,
                       const std::filesystem::path& path) {
  write_png(render_preview(mesh, markers, options), path);
}

}  // namespace boneless::preview
