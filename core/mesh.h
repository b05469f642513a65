// The triangle mesh every stage works on: structure of arrays, one entry per vertex in
// `positions` (and in `normals` / `uvs` when present), one per triangle in `triangles`
// (and in `face_labels` when present). Vertex order is the file's own order.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/types.h"

namespace boneless {

struct Mesh {
  std::vector<Vec3f> positions;
  std::vector<Tri> triangles;
  std::vector<Vec3f> normals;  // empty, or one per vertex
  std::vector<Vec2f> uvs;      // empty, or one per vertex (glTF convention: v down)

  // Per-triangle label (OBJ group / object, glTF primitive); empty, or one per triangle,
  // each an index into label_names.
  std::vector<std::uint32_t> face_labels;
  std::vector<std::string> label_names;

  // Base-colour texture: a path relative to the mesh file, "embedded:<n>" for glTF image n
  // stored inside the file, or empty.
  std::string base_color_texture;
  // The encoded image (PNG/JPEG bytes) when the base-colour texture is embedded in the
  // source file (GLB buffer view or data: URI); empty otherwise.
  std::vector<std::uint8_t> base_color_image;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  bool has_normals() const { return !normals.empty(); }
  bool has_uvs() const { return !uvs.empty(); }
};

// Bounding box of the points (empty box for no points).
BoundingBox bounding_box(std::span<const Vec3f> points);

// Area-weighted vertex normals (unit length; zero for vertices on no triangle or only on
// degenerate triangles). `triangles` must index into `positions`.
std::vector<Vec3f> vertex_normals(std::span<const Vec3f> positions, std::span<const Tri> triangles);

// Unit face normals (zero for a degenerate triangle).
std::vector<Vec3f> face_normals(std::span<const Vec3f> positions, std::span<const Tri> triangles);

// Triangle areas.
std::vector<float> face_areas(std::span<const Vec3f> positions, std::span<const Tri> triangles);

// Throws InputError(file, "", reason) when a triangle indexes past the vertex array, repeats a
// vertex, or an attribute array has the wrong length. Readers call it before returning.
void validate_mesh(const Mesh& mesh, const std::string& file);

// Welding: files split vertices wherever UVs or normals differ. Geometry processing runs on
// the welded connectivity; outputs go back to the file's order through the map.
struct WeldMap {
  std::vector<std::uint32_t> file_to_welded;   // size = file vertex count
  std::vector<std::uint32_t> welded_to_file;   // one representative file vertex per welded one
  std::size_t welded_count() const { return welded_to_file.size(); }
};

struct WeldedMesh {
  std::vector<Vec3f> positions;  // one per welded vertex
  std::vector<Tri> triangles;    // the file's triangles in order, welded indices, collapsed ones dropped
  WeldMap map;
};

// Note: welding also merges vertices the file keeps apart on purpose (a pinched scan, a
// teapot's lid seam), so topology that must match the file's own indexing (MANIFEST counts)
// is computed on the file's vertices (MeshFileStats::file_vertex_of), not the welded ones.
// Merges vertices whose positions are bit-identical (what exporters write at seams), or
// within `tolerance` (absolute) when tolerance > 0. Deterministic: welded vertex k is the
// k-th distinct position in file order. Triangles that collapse (two corners welded together)
// are dropped; their count is in `dropped_triangles` when non-null.
WeldedMesh weld(const Mesh& mesh, float tolerance = 0.0f, std::size_t* dropped_triangles = nullptr);

// Positions in the file's vertex order from positions on the welded vertices.
std::vector<Vec3f> unweld_positions(const WeldMap& map, std::span<const Vec3f> welded);

// Index of the face label called `name`, compared ignoring ASCII case; kInvalidIndex when the
// mesh has none (or no per-triangle labels).
std::uint32_t find_face_label(const Mesh& mesh, const std::string& name);

// The part of `mesh` made of the triangles whose face label is `label`: the vertices they use,
// in file order, with their normals and UVs; labels and texture kept. part_to_file receives
// each part vertex's index in `mesh`.
Mesh face_label_part(const Mesh& mesh, std::uint32_t label, std::vector<std::uint32_t>& part_to_file);

}  // namespace boneless
