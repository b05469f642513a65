// Pictures of a cross-parameterization (issue 16, `--png`, `--morph-png`) drawn by the software
// rasteriser of offline/preview: A and B side by side with each patch in its own colour and the
// features numbered; and a linear morph of the compatible meshes carrying a texture that was
// painted on A (texture transfer, chapter 3 figure 3.5).
#include <cmath>

#include "offline/crossparam/crossparam.h"
#include "offline/preview/preview.h"

namespace boneless::crossparam {
namespace {

preview::View view_for(const Mesh& mesh) {
  // Look along the bounding box's shortest axis, with its longest axis to the right.
  const Vec3f e = bounding_box(mesh.positions).extent();
  int lo = 0, hi = 0;
  for (int i = 1; i < 3; ++i) {
    if (e[i] < e[lo]) lo = i;
    if (e[i] > e[hi]) hi = i;
  }
  if (lo == hi) hi = (lo + 1) % 3;
  const int mid = 3 - lo - hi;
  preview::View v;
  v.right = Vec3f::Unit(hi);
  v.up = Vec3f::Unit(mid);
  v.toward = v.right.cross(v.up);
  return v;
}

}  // namespace

void write_patch_png(const Mesh& a, const Mesh& b, const Result& result, std::span<const FeaturePair> pairs,
                     const std::filesystem::path& path) {
  preview::Panel panel[2];
  const Mesh* mesh[2] = {&a, &b};
  const std::vector<std::uint32_t>* patch[2] = {&result.a_patch, &result.b_patch};
  for (int s = 0; s < 2; ++s) {
    panel[s].mesh = mesh[s];
    for (std::uint32_t t : *patch[s]) panel[s].face_colours.push_back(preview::label_colour(t));
    for (std::size_t k = 0; k < pairs.size(); ++k)
      panel[s].markers.push_back({std::to_string(k), mesh[s]->positions[s == 0 ? pairs[k].a : pairs[k].b], false});
    panel[s].view = view_for(*mesh[s]);
    panel[s].title = s == 0 ? "A" : "B";
  }
  preview::write_png(preview::render_panels(panel, 700, 600, 2), path);
}

void write_morph_png(const Result& result, int frames, const std::filesystem::path& path) {
  const Mesh& a = result.a_compatible;
  const Mesh& b = result.b_compatible;
  // The texture: a 3D checkerboard evaluated on A's surface at each triangle's centroid, so
  // every frame shows A's pattern wherever the map carried it on B.
  const float cell = bounding_box(a.positions).diagonal() / 24.0f;
  std::vector<preview::Rgb> colours;
  for (const Tri& t : a.triangles) {
    const Vec3f c = (a.positions[t[0]] + a.positions[t[1]] + a.positions[t[2]]) / 3.0f;
    const int parity = int(std::floor(c.x() / cell) + std::floor(c.y() / cell) + std::floor(c.z() / cell)) & 1;
    colours.push_back(parity ? preview::Rgb{230, 200, 60} : preview::Rgb{60, 90, 200});
  }
  std::vector<Mesh> meshes(std::size_t(std::max(frames, 2)));
  std::vector<preview::Panel> panels(meshes.size());
  for (std::size_t f = 0; f < meshes.size(); ++f) {
    const float s = float(f) / float(meshes.size() - 1);
    meshes[f].triangles = a.triangles;
    for (std::size_t v = 0; v < a.vertex_count(); ++v)
      meshes[f].positions.push_back((1 - s) * a.positions[v] + s * b.positions[v]);
    panels[f].mesh = &meshes[f];
    panels[f].face_colours = colours;
    panels[f].view = view_for(a);
    panels[f].title = "T " + std::to_string(int(std::lround(s * 100))) + "";
  }
  preview::write_png(preview::render_panels(panels, 400, 400, 2), path);
}

}  // namespace boneless::crossparam
