// Statistics overlay text through stb_easy_font (public domain, Debian libstb-dev).
#include "runtime/internal/overlay_text.h"

#include <stb/stb_easy_font.h>

namespace boneless::runtime {
namespace {

struct EasyVertex {
  float x, y, z;
  unsigned char color[4];
};

void push_quad(std::vector<OverlayVertex>& out, const OverlayVertex (&q)[4]) {
  const int order[6] = {0, 1, 2, 0, 2, 3};
  for (int i : order) out.push_back(q[i]);
}

}  // namespace

std::vector<OverlayVertex> build_overlay(const std::string& text, float x, float y, float scale) {
  std::vector<OverlayVertex> out;
  if (text.empty()) return out;
  std::string copy = text;
  std::vector<EasyVertex> quads(copy.size() * 300 / sizeof(EasyVertex) + 64);
  unsigned char white[4] = {235, 240, 245, 255};
  const int n = stb_easy_font_print(0, 0, copy.data(), white, quads.data(),
                                    static_cast<int>(quads.size() * sizeof(EasyVertex)));
  const float w = static_cast<float>(stb_easy_font_width(copy.data())) * scale;
  const float h = static_cast<float>(stb_easy_font_height(copy.data())) * scale;
  const float pad = 4.0f * scale;
  const OverlayVertex panel[4] = {{x - pad, y - pad, {0, 0, 0, 150}},
                                  {x + w + pad, y - pad, {0, 0, 0, 150}},
                                  {x + w + pad, y + h + pad, {0, 0, 0, 150}},
                                  {x - pad, y + h + pad, {0, 0, 0, 150}}};
  out.reserve(6 * (n + 1));
  push_quad(out, panel);
  for (int q = 0; q < n; ++q) {
    OverlayVertex v[4];
    for (int k = 0; k < 4; ++k) {
      const EasyVertex& e = quads[4 * q + k];
      v[k] = {x + e.x * scale, y + e.y * scale, {e.color[0], e.color[1], e.color[2], e.color[3]}};
    }
    push_quad(out, v);
  }
  return out;
}

}  // namespace boneless::runtime
