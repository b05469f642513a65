// Halfedge connectivity of a triangle mesh, built once from (vertex count, triangles) and
// read-only afterwards. Interior halfedge 3f+k runs from triangle f's corner k to corner k+1.
// Every edge with a single triangle gets a boundary halfedge (index >= 3F, face() invalid)
// so that boundary loops and open one-rings can be walked. Non-manifold edges (three or more
// triangles) and edges whose two triangles disagree on orientation are left unpaired: each
// side is treated as boundary for traversal, and the report counts them.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless {

struct TopologyReport {
  std::size_t vertices = 0;               // all vertices, referenced or not
  std::size_t unreferenced_vertices = 0;  // on no triangle
  std::size_t faces = 0;
  std::size_t edges = 0;                  // distinct undirected edges
  std::size_t boundary_edges = 0;
  std::size_t boundary_loops = 0;
  std::size_t non_manifold_edges = 0;     // on three or more triangles
  std::size_t non_manifold_vertices = 0;  // whose triangles form more than one fan
  std::size_t orientation_conflicts = 0;  // edges whose two triangles run the same way
  std::size_t components = 0;             // edge-connected triangle components
  long euler_characteristic = 0;          // V_referenced - E + F
  // 2 - 2g = chi + b, defined for one manifold, consistently oriented component.
  std::optional<long> genus;

  bool is_manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
  bool is_oriented() const { return orientation_conflicts == 0; }
  bool is_closed() const { return boundary_edges == 0; }
};

class HalfedgeMesh {
 public:
  HalfedgeMesh() = default;
  // Triangles must index below vertex_count (validate_mesh checks that for file input); a
  // triangle with a repeated corner is a caller bug (BONELESS_ASSERT).
  HalfedgeMesh(std::size_t vertex_count, std::span<const Tri> triangles);

  std::size_t vertex_count() const { return vertex_out_.size(); }
  std::size_t face_count() const { return face_count_; }
  std::size_t halfedge_count() const { return to_.size(); }

  std::uint32_t to_vertex(std::uint32_t h) const { return to_[h]; }
  std::uint32_t from_vertex(std::uint32_t h) const { return to_[prev(h)]; }
  std::uint32_t next(std::uint32_t h) const { return next_[h]; }
  std::uint32_t prev(std::uint32_t h) const { return prev_[h]; }
  std::uint32_t opposite(std::uint32_t h) const { return opp_[h]; }
  // Triangle of an interior halfedge; kInvalidIndex for a boundary halfedge.
  std::uint32_t face(std::uint32_t h) const { return h < 3 * face_count_ ? h / 3 : kInvalidIndex; }
  bool is_boundary_halfedge(std::uint32_t h) const { return h >= 3 * face_count_; }

  // An outgoing interior halfedge of v; for a boundary vertex the one whose edge lies on the
  // boundary (the start of its open fan). kInvalidIndex for an unreferenced vertex.
  std::uint32_t vertex_halfedge(std::uint32_t v) const { return vertex_out_[v]; }
  bool is_boundary_vertex(std::uint32_t v) const { return boundary_vertex_[v] != 0; }
  bool is_manifold_vertex(std::uint32_t v) const { return manifold_vertex_[v] != 0; }

  // Neighbours of v in counter-clockwise order (seen from outside). For a boundary vertex
  // the open fan from one boundary neighbour to the other. For a non-manifold vertex only
  // the fan containing vertex_halfedge(v). Appends to `out` after clearing it.
  void one_ring(std::uint32_t v, std::vector<std::uint32_t>& out) const;
  std::vector<std::uint32_t> one_ring(std::uint32_t v) const;

  // Boundary loops, each as its vertices in order along the boundary halfedges.
  std::vector<std::vector<std::uint32_t>> boundary_loops() const;

  // Per-face component id (0-based, in order of first face) and the number of components.
  std::vector<std::uint32_t> face_components(std::size_t* count = nullptr) const;

  const TopologyReport& report() const { return report_; }

 private:
  std::size_t face_count_ = 0;
  std::vector<std::uint32_t> to_, next_, prev_, opp_;
  std::vector<std::uint32_t> vertex_out_;
  std::vector<std::uint8_t> boundary_vertex_, manifold_vertex_;
  TopologyReport report_;
};

}  // namespace boneless
