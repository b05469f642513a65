// Triangulation of one polygon face for the mesh readers. Convex polygons become a fan from
// the first corner; concave ones are ear-clipped in the plane of their Newell normal, so the
// triangles keep the polygon's orientation and never fold over.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "meshio/mesh_file_stats.h"
#include "core/types.h"

namespace boneless::detail {

// Appends the triangles of polygon `corners` (indices into `positions`, in order around the
// face) to `out`: corners.size() - 2 triangles. The caller has removed repeated corners and
// guarantees corners.size() >= 3 and every index < positions.size(). Degenerate (zero-area
// or self-intersecting) polygons still yield corners.size() - 2 triangles without failing.
void triangulate_polygon(std::span<const Vec3f> positions, std::span<const std::uint32_t> corners,
                         std::vector<Tri>& out);

// Removes consecutive repeated corners (cyclically) in place, comparing `keys` (the file's
// position index of each corner) and editing `corners` (may be the same vector) alongside.
// Returns false when the face is degenerate: fewer than three corners remain or a key still
// appears twice.
bool clean_polygon(std::vector<std::uint32_t>& keys, std::vector<std::uint32_t>& corners);

// For readers whose Mesh vertices are the file's (OFF, PLY, glTF): add() cleans `polygon`
// (file vertex indices, all < positions.size()), counts it in stats.file_faces and
// face_sizes, and appends its triangles to `out`, or counts it in stats.degenerate_faces;
// it returns the number of triangles appended. The face-size histogram reaches `stats`
// when finish() is called (or the sink is destroyed).
class PolygonSink {
 public:
  explicit PolygonSink(MeshFileStats& stats) : stats_(stats) {}
  ~PolygonSink() { finish(); }
  PolygonSink(const PolygonSink&) = delete;
  PolygonSink& operator=(const PolygonSink&) = delete;

  std::size_t add(std::span<const Vec3f> positions, std::vector<std::uint32_t>& polygon, std::vector<Tri>& out);
  void finish();

 private:
  MeshFileStats& stats_;
  std::size_t small_[16] = {};
};

}  // namespace boneless::detail
