// Input validation for the cross-parameterization (chapter 3.1: "two closed manifold meshes"
// of genus 0 with matching feature vertices): one InputError line per problem.
#include <set>
#include <string>

#include "core/error.h"
#include "core/halfedge.h"
#include "offline/crossparam/crossparam.h"

namespace boneless::crossparam {
namespace {

void check_mesh(const Mesh& mesh, const std::string& name) {
  if (mesh.triangles.empty()) throw InputError(name, "", "mesh has no triangles");
  const HalfedgeMesh he(mesh.vertex_count(), mesh.triangles);
  const TopologyReport& r = he.report();
  if (r.unreferenced_vertices > 0) {
    std::vector<std::uint8_t> used(mesh.vertex_count(), 0);
    for (const Tri& t : mesh.triangles)
      for (std::uint32_t v : t) used[v] = 1;
    std::size_t v = 0;
    while (used[v]) ++v;
    throw InputError(name, "vertex " + std::to_string(v),
                     "vertex on no triangle (" + std::to_string(r.unreferenced_vertices) + " such vertices)");
  }
  if (r.non_manifold_edges > 0 || r.non_manifold_vertices > 0) {
    std::size_t v = 0;
    while (v < he.vertex_count() && he.is_manifold_vertex(std::uint32_t(v))) ++v;
    throw InputError(name, v < he.vertex_count() ? "vertex " + std::to_string(v) : "",
                     "not manifold (" + std::to_string(r.non_manifold_edges) + " edges on three or more triangles, " +
                         std::to_string(r.non_manifold_vertices) + " non-manifold vertices)");
  }
  if (!r.is_closed()) {
    const auto loops = he.boundary_loops();
    throw InputError(name, loops.empty() || loops[0].empty() ? "" : "vertex " + std::to_string(loops[0][0]),
                     "not closed (" + std::to_string(r.boundary_edges) + " boundary edges in " +
                         std::to_string(r.boundary_loops) + " holes)");
  }
  if (!r.is_oriented())
    throw InputError(name, "", "not consistently oriented (" + std::to_string(r.orientation_conflicts) + " edges)");
  if (r.components != 1) throw InputError(name, "", "has " + std::to_string(r.components) + " components, not one");
  if (!r.genus || *r.genus != 0)
    throw InputError(name, "", "not genus 0 (genus " + (r.genus ? std::to_string(*r.genus) : std::string("?")) +
                                   ", Euler characteristic " + std::to_string(r.euler_characteristic) + ")");
}

}  // namespace

void validate_input(const Mesh& a, const Mesh& b, std::span<const FeaturePair> pairs,
                    const std::array<std::string, 2>& names) {
  const std::string both = names[0] + "," + names[1];
  if (pairs.size() < 4)
    throw InputError(both, "", "need at least 4 feature pairs, got " + std::to_string(pairs.size()));
  std::set<std::uint32_t> seen[2];
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::uint32_t id[2] = {pairs[k].a, pairs[k].b};
    const std::size_t count[2] = {a.vertex_count(), b.vertex_count()};
    for (int s = 0; s < 2; ++s) {
      if (id[s] >= count[s])
        throw InputError(names[s], "feature " + std::to_string(k),
                         "vertex id " + std::to_string(id[s]) + " out of range (mesh has " + std::to_string(count[s]) +
                             " vertices)");
      if (!seen[s].insert(id[s]).second)
        throw InputError(names[s], "feature " + std::to_string(k),
                         "duplicate feature: vertex " + std::to_string(id[s]) + " is used by an earlier pair");
    }
  }
  check_mesh(a, names[0]);
  check_mesh(b, names[1]);
}

}  // namespace boneless::crossparam
