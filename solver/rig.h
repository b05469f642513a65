// A baked character: the file mesh as it was read (so outputs keep its vertex count and order),
// the weld map onto the connectivity the solver runs on, the markers, and the hierarchy.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/axis.h"
#include "core/marker_binding.h"
#include "core/mesh.h"
#include "solver/internal/hierarchy.h"

namespace boneless::solver {

struct Rig {
  Mesh mesh;                                   // file mesh: positions, triangles, normals, uvs, texture
  std::vector<std::uint32_t> file_to_welded;   // size mesh.vertex_count()
  std::vector<MarkerBinding> markers;          // distinct names and vertices, in the marker map's order
  std::optional<SignedAxis> mesh_up;           // the mesh's up axis, from the marker map (empty: +Y)
  std::optional<std::int64_t> align_frame;     // the clip frame the marker map was fitted on
  Hierarchy hierarchy;                         // on the welded mesh; hierarchy.markers = welded ids
  double opt_fraction = 0.03;

  // Derived on bake / load (not stored): welded rest positions and triangles.
  std::vector<Vec3d> welded_positions;
  std::vector<Tri> welded_triangles;
  std::vector<std::uint32_t> welded_to_file;
  double diagonal = 1.0;  // bounding-box diagonal of the rest mesh (> 0)

  std::size_t marker_count() const { return markers.size(); }
  // The markers' file vertex ids, in marker order.
  std::vector<std::uint32_t> marker_vertices() const;
  // Fills the derived members from mesh + file_to_welded. Called by bake_rig and load_rig.
  void derive();
};

// Bakes a rig. Throws InputError(file, "", reason) when a marker vertex is out of range, two
// markers share a name or a (welded) vertex, or the mesh has no triangles. Deterministic.
Rig bake_rig(const Mesh& mesh, std::span<const MarkerBinding> markers, const BakeOptions& options,
             const std::string& file = "");

}  // namespace boneless::solver
