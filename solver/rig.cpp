// Rig bake: weld the file mesh, map the markers, build the mean-value hierarchy (chapter 6).
#include "solver/rig.h"

#include <algorithm>
#include <numeric>
#include <set>

#include "core/error.h"

namespace boneless::solver {
namespace {

// Interleaves the low 21 bits of x, y, z (Morton / Z-order code).
std::uint64_t morton3(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  auto spread = [](std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  return spread(x) | spread(y) << 1 | spread(z) << 2;
}

// Renumbers the welded vertices along a Z-order curve of their positions. The solver's per-frame
// passes read each vertex's ring: with neighbours close in memory they run from cache, and the
// threads of a level write disjoint stretches (file order, e.g. midpoints appended by a
// subdivision, made a 100K decode 2x slower and stopped it scaling to two threads).
// Deterministic: ties keep the weld's order.
void order_welded_spatially(Rig& rig) {
  const std::size_t n = rig.welded_positions.size();
  if (n < 2) return;
  const BoundingBox box = bounding_box(rig.mesh.positions);
  const Vec3f ext = box.max - box.min;
  const float scale = float((1u << 21) - 1) / std::max({ext.x(), ext.y(), ext.z(), 1e-30f});
  std::vector<std::uint64_t> code(n);
  for (std::size_t w = 0; w < n; ++w) {
    const Vec3f q = ((rig.welded_positions[w].cast<float>() - box.min) * scale).cwiseMax(0.0f).cwiseMin(float((1u << 21) - 1));
    code[w] = morton3(std::uint32_t(q.x()), std::uint32_t(q.y()), std::uint32_t(q.z()));
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
  std::vector<std::uint32_t> rank(n);
  for (std::uint32_t i = 0; i < n; ++i) rank[order[i]] = i;
  for (std::uint32_t& w : rig.file_to_welded) w = rank[w];
  rig.derive();
}

}  // namespace

std::vector<std::uint32_t> Rig::marker_vertices() const {
  std::vector<std::uint32_t> out;
  out.reserve(markers.size());
  for (const MarkerBinding& m : markers) out.push_back(m.file_vertex);
  return out;
}

void Rig::derive() {
  const std::size_t nf = mesh.vertex_count();
  std::uint32_t count = 0;
  for (std::uint32_t w : file_to_welded) count = std::max(count, w + 1);
  welded_to_file.assign(count, kInvalidIndex);
  for (std::uint32_t i = 0; i < nf; ++i)
    if (welded_to_file[file_to_welded[i]] == kInvalidIndex) welded_to_file[file_to_welded[i]] = i;
  welded_positions.resize(count);
  for (std::uint32_t w = 0; w < count; ++w) welded_positions[w] = mesh.positions[welded_to_file[w]].cast<double>();
  welded_triangles.clear();
  welded_triangles.reserve(mesh.triangles.size());
  for (const Tri& t : mesh.triangles) {
    Tri w{file_to_welded[t[0]], file_to_welded[t[1]], file_to_welded[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    welded_triangles.push_back(w);
  }
  const float d = bounding_box(mesh.positions).diagonal();
  diagonal = d > 0.0f ? double(d) : 1.0;
}

Rig bake_rig(const Mesh& mesh, std::span<const MarkerBinding> markers, const BakeOptions& options,
             const std::string& file) {
  if (mesh.triangles.empty()) throw InputError(file, "", "the mesh has no triangles");
  Rig rig;
  rig.mesh = mesh;
  rig.mesh.face_labels.clear();
  rig.mesh.label_names.clear();
  const WeldedMesh welded = weld(mesh);
  rig.file_to_welded = welded.map.file_to_welded;
  rig.opt_fraction = options.opt_fraction;
  rig.derive();
  order_welded_spatially(rig);
  std::set<std::string> names;
  std::vector<std::string> owner(rig.welded_positions.size());
  std::vector<std::uint32_t> welded_markers;
  for (const MarkerBinding& m : markers) {
    if (m.name.empty()) throw InputError(file, "", "a marker has an empty name");
    if (m.file_vertex >= mesh.vertex_count()) {
      // Counted as `inspect` and the marker map count: the file's positions are its vertices; the
      // corners split where UVs or normals differ are render vertices (ids past the positions name
      // those).
      const std::size_t nv = mesh.vertex_count(), positions = rig.welded_positions.size();
      std::string has = std::to_string(nv) + " vertices";
      if (positions < nv)
        has = std::to_string(positions) + " vertices (ids up to " + std::to_string(nv - 1) + " name its " +
              std::to_string(nv) + " render vertices, corners split where UVs or normals differ)";
      throw InputError(file, "", "marker '" + m.name + "' uses vertex " + std::to_string(m.file_vertex) +
                                     " but the mesh has " + has);
    }
    if (!names.insert(m.name).second) throw InputError(file, "", "marker name '" + m.name + "' appears twice");
    const std::uint32_t w = rig.file_to_welded[m.file_vertex];
    if (!owner[w].empty())
      throw InputError(file, "", "markers '" + owner[w] + "' and '" + m.name + "' sit on the same vertex");
    owner[w] = m.name;
    rig.markers.push_back(m);
    welded_markers.push_back(w);
  }
  rig.hierarchy = build_hierarchy(rig.welded_positions, rig.welded_triangles, welded_markers, options);
  return rig;
}

}  // namespace boneless::solver
