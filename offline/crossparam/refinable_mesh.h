// A closed triangle mesh that can be refined by edge splits while the cross-parameterization is
// built (chapter 3.1.1: Steiner vertices where paths would otherwise block each other). The
// read-only core HalfedgeMesh cannot change, so this small structure keeps its own halfedges:
// halfedge 3f+k runs from corner k to corner k+1 of triangle f, every halfedge has an opposite
// (the mesh is closed), and each triangle remembers the input triangle it lies in.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::crossparam {

class RefinableMesh {
 public:
  RefinableMesh() = default;
  // The mesh must be closed, manifold and consistently oriented (validate_pair checks that).
  RefinableMesh(std::span<const Vec3f> positions, std::span<const Tri> triangles);

  std::size_t vertex_count() const { return positions_.size(); }
  std::size_t face_count() const { return tris_.size(); }
  std::size_t input_vertex_count() const { return input_vertices_; }

  const Vec3d& position(std::uint32_t v) const { return positions_[v]; }
  const std::vector<Vec3d>& positions() const { return positions_; }
  const Tri& triangle(std::uint32_t f) const { return tris_[f]; }
  const std::vector<Tri>& triangles() const { return tris_; }
  // The input triangle that contains triangle f.
  std::uint32_t input_face(std::uint32_t f) const { return input_face_[f]; }

  std::uint32_t from(std::uint32_t h) const { return tris_[h / 3][h % 3]; }
  std::uint32_t to(std::uint32_t h) const { return tris_[h / 3][(h % 3 + 1) % 3]; }
  std::uint32_t opposite(std::uint32_t h) const { return opp_[h]; }
  std::uint32_t prev(std::uint32_t h) const { return 3 * (h / 3) + (h % 3 + 2) % 3; }
  std::uint32_t next(std::uint32_t h) const { return 3 * (h / 3) + (h % 3 + 1) % 3; }
  // An outgoing halfedge of v.
  std::uint32_t out(std::uint32_t v) const { return out_[v]; }
  // The next outgoing halfedge of from(h) counter-clockwise (seen from outside).
  std::uint32_t rotate_ccw(std::uint32_t h) const { return opp_[prev(h)]; }

  // Neighbours of v in counter-clockwise order, starting at to(out(v)); clears `ring` first.
  void one_ring(std::uint32_t v, std::vector<std::uint32_t>& ring) const;
  // The halfedge from a to b, or kInvalidIndex when they are not adjacent.
  std::uint32_t find_halfedge(std::uint32_t a, std::uint32_t b) const;

  // Splits the edge of halfedge h at its midpoint; returns the new vertex. The two triangles
  // on the edge become four (same orientation, same input triangles).
  std::uint32_t split_edge(std::uint32_t h);

 private:
  void link(std::uint32_t a, std::uint32_t b) {
    opp_[a] = b;
    opp_[b] = a;
  }
  std::vector<Vec3d> positions_;
  std::vector<Tri> tris_;
  std::vector<std::uint32_t> opp_, out_, input_face_;
  std::size_t input_vertices_ = 0;
};

}  // namespace boneless::crossparam
