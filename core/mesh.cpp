#include "core/mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "core/error.h"
#include "core/text_reader.h"

namespace boneless {

BoundingBox bounding_box(std::span<const Vec3f> points) {
  BoundingBox box;
  for (const Vec3f& p : points) box.extend(p);
  return box;
}

std::vector<Vec3f> face_normals(std::span<const Vec3f> positions, std::span<const Tri> triangles) {
  std::vector<Vec3f> out(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Tri& t = triangles[f];
    Vec3f n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    float len = n.norm();
    out[f] = len > 0.0f ? Vec3f(n / len) : Vec3f::Zero();
  }
  return out;
}

std::vector<float> face_areas(std::span<const Vec3f> positions, std::span<const Tri> triangles) {
  std::vector<float> out(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Tri& t = triangles[f];
    out[f] = 0.5f * (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]).norm();
  }
  return out;
}

std::vector<Vec3f> vertex_normals(std::span<const Vec3f> positions, std::span<const Tri> triangles) {
  std::vector<Vec3f> out(positions.size(), Vec3f::Zero());
  for (const Tri& t : triangles) {
    // The unnormalised cross product weights each face by twice its area.
    Vec3f n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (std::uint32_t v : t) out[v] += n;
  }
  for (Vec3f& n : out) {
    float len = n.norm();
    n = len > 0.0f ? Vec3f(n / len) : Vec3f::Zero();
  }
  return out;
}

void validate_mesh(const Mesh& mesh, const std::string& file) {
  const std::size_t n = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Tri& t = mesh.triangles[f];
    for (std::uint32_t v : t) {
      if (v >= n)
        throw InputError(file, "", "triangle " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                                       " but the mesh has " + std::to_string(n) + " vertices");
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InputError(file, "", "triangle " + std::to_string(f) + " repeats a vertex");
  }
  if (!mesh.normals.empty() && mesh.normals.size() != n)
    throw InputError(file, "", "normal count " + std::to_string(mesh.normals.size()) + " differs from vertex count " +
                                   std::to_string(n));
  if (!mesh.uvs.empty() && mesh.uvs.size() != n)
    throw InputError(file, "", "UV count " + std::to_string(mesh.uvs.size()) + " differs from vertex count " +
                                   std::to_string(n));
  if (!mesh.face_labels.empty() && mesh.face_labels.size() != mesh.triangles.size())
    throw InputError(file, "", "face label count differs from triangle count");
  for (const Vec3f& p : mesh.positions)
    if (!p.allFinite()) throw InputError(file, "", "vertex position is not finite (NaN or infinity)");
}

namespace {
struct PositionKey {
  std::uint32_t x, y, z;
  bool operator==(const PositionKey&) const = default;
};
struct PositionKeyHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= (k.y + 0x7F4A7C15ull + (h << 6) + (h >> 2)) * 0xBF58476D1CE4E5B9ull;
    h ^= (k.z + 0x94D049BBull + (h << 6) + (h >> 2)) * 0x94D049BB133111EBull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};
std::uint32_t float_bits(float f) {
  if (f == 0.0f) f = 0.0f;  // -0 and +0 weld together
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
}  // namespace

WeldedMesh weld(const Mesh& mesh, float tolerance, std::size_t* dropped_triangles) {
  WeldedMesh out;
  const std::size_t n = mesh.positions.size();
  out.map.file_to_welded.resize(n);
  std::unordered_map<PositionKey, std::uint32_t, PositionKeyHash> seen;
  seen.reserve(n);
  if (tolerance > 0.0f) {
    // Snap to a grid of cell `tolerance`; coincident-within-tolerance points that straddle a
    // cell border are found by checking the neighbouring cells.
    const float inv = 1.0f / tolerance;
    auto cell = [&](const Vec3f& p) {
      return Eigen::Vector3i(int(std::floor(p.x() * inv)), int(std::floor(p.y() * inv)), int(std::floor(p.z() * inv)));
    };
    std::unordered_map<PositionKey, std::vector<std::uint32_t>, PositionKeyHash> grid;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3f& p = mesh.positions[i];
      Eigen::Vector3i c = cell(p);
      std::uint32_t found = kInvalidIndex;
      for (int dx = -1; dx <= 1 && found == kInvalidIndex; ++dx)
        for (int dy = -1; dy <= 1 && found == kInvalidIndex; ++dy)
          for (int dz = -1; dz <= 1 && found == kInvalidIndex; ++dz) {
            PositionKey k{std::uint32_t(c.x() + dx), std::uint32_t(c.y() + dy), std::uint32_t(c.z() + dz)};
            auto it = grid.find(k);
            if (it == grid.end()) continue;
            for (std::uint32_t w : it->second)
              if ((out.positions[w] - p).norm() <= tolerance) { found = w; break; }
          }
      if (found == kInvalidIndex) {
        found = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(p);
        out.map.welded_to_file.push_back(static_cast<std::uint32_t>(i));
        grid[PositionKey{std::uint32_t(c.x()), std::uint32_t(c.y()), std::uint32_t(c.z())}].push_back(found);
      }
      out.map.file_to_welded[i] = found;
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3f& p = mesh.positions[i];
      PositionKey k{float_bits(p.x()), float_bits(p.y()), float_bits(p.z())};
      auto [it, inserted] = seen.try_emplace(k, static_cast<std::uint32_t>(out.positions.size()));
      if (inserted) {
        out.positions.push_back(p);
        out.map.welded_to_file.push_back(static_cast<std::uint32_t>(i));
      }
      out.map.file_to_welded[i] = it->second;
    }
  }
  std::size_t dropped = 0;
  out.triangles.reserve(mesh.triangles.size());
  for (const Tri& t : mesh.triangles) {
    Tri w{out.map.file_to_welded[t[0]], out.map.file_to_welded[t[1]], out.map.file_to_welded[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      ++dropped;
      continue;
    }
    out.triangles.push_back(w);
  }
  if (dropped_triangles) *dropped_triangles = dropped;
  return out;
}

std::vector<Vec3f> unweld_positions(const WeldMap& map, std::span<const Vec3f> welded) {
  BONELESS_ASSERT(welded.size() == map.welded_count(), "welded position count differs from the weld map");
  std::vector<Vec3f> out(map.file_to_welded.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = welded[map.file_to_welded[i]];
  return out;
}

std::uint32_t find_face_label(const Mesh& mesh, const std::string& name) {
  if (mesh.face_labels.size() != mesh.triangles.size()) return kInvalidIndex;
  const std::string want = detail::to_lower(name);
  for (std::uint32_t l = 0; l < mesh.label_names.size(); ++l)
    if (detail::to_lower(mesh.label_names[l]) == want) return l;
  return kInvalidIndex;
}

Mesh face_label_part(const Mesh& mesh, std::uint32_t label, std::vector<std::uint32_t>& part_to_file) {
  BONELESS_ASSERT(mesh.face_labels.size() == mesh.triangles.size(), "face_label_part needs per-triangle labels");
  std::vector<std::uint32_t> file_to_part(mesh.vertex_count(), kInvalidIndex);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    if (mesh.face_labels[f] == label)
      for (int k = 0; k < 3; ++k) file_to_part[mesh.triangles[f][k]] = 0;
  part_to_file.clear();
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v)
    if (file_to_part[v] != kInvalidIndex) file_to_part[v] = std::uint32_t(part_to_file.size()), part_to_file.push_back(v);
  Mesh part;
  part.label_names = mesh.label_names;
  part.base_color_texture = mesh.base_color_texture;
  part.base_color_image = mesh.base_color_image;
  for (std::uint32_t v : part_to_file) {
    part.positions.push_back(mesh.positions[v]);
    if (mesh.has_normals()) part.normals.push_back(mesh.normals[v]);
    if (mesh.has_uvs()) part.uvs.push_back(mesh.uvs[v]);
  }
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (mesh.face_labels[f] != label) continue;
    const Tri& t = mesh.triangles[f];
    part.triangles.push_back(Tri{file_to_part[t[0]], file_to_part[t[1]], file_to_part[t[2]]});
    part.face_labels.push_back(label);
  }
  return part;
}

}  // namespace boneless
