// Wavefront OBJ reader and writer (see obj_io.h for the conventions).
#include "meshio/obj_io.h"

#include <array>
#include <charconv>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_reader.h"
#include "meshio/triangulate.h"

namespace boneless {

namespace {

using detail::TextCursor;

constexpr std::int32_t kNone = -1;

struct Corner {
  std::int32_t v, vt, vn;
  bool operator==(const Corner&) const = default;
};
struct CornerHash {
  std::size_t operator()(const Corner& c) const {
    std::uint64_t h = std::uint64_t(std::uint32_t(c.v)) * 0x9E3779B97F4A7C15ull;
    h ^= (std::uint64_t(std::uint32_t(c.vt)) + (h << 6) + (h >> 2)) * 0xBF58476D1CE4E5B9ull;
    h ^= (std::uint64_t(std::uint32_t(c.vn)) + (h << 6) + (h >> 2)) * 0x94D049BB133111EBull;
    return std::size_t(h ^ (h >> 29));
  }
};

// Resolves one 1-based (or negative, relative) OBJ index against the `count` records so far.
std::int32_t resolve_index(const TextCursor& c, std::string_view s, std::size_t count, const char* kind) {
  std::int64_t i;
  if (!detail::parse_int(s, i)) c.fail(std::string("face ") + kind + " index is not an integer: '" + std::string(s) + "'");
  if (i == 0) c.fail(std::string("face uses ") + kind + " index 0 (OBJ indices start at 1)");
  if (i < 0) {
    if (-i > std::int64_t(count))
      c.fail(std::string("face uses relative ") + kind + " index " + std::to_string(i) + " but only " +
             std::to_string(count) + " " + kind + " records precede it");
    return std::int32_t(std::int64_t(count) + i);
  }
  if (i > std::int64_t(count))
    c.fail(std::string("face uses ") + kind + " " + std::to_string(i) + " but only " + std::to_string(count) + " " + kind +
           " records precede it");
  return std::int32_t(i - 1);
}

// The map_Kd of `material` in the .mtl file, relative to the OBJ's folder; empty when not found.
std::string find_texture(const std::filesystem::path& folder, const std::string& mtllib, const std::string& material,
                         MeshFileStats& stats) {
  const std::filesystem::path mtl_path = folder / mtllib;
  std::string text;
  try {
    text = detail::read_whole_file(mtl_path);
  } catch (const InputError&) {
    stats.warnings.push_back("material file '" + mtllib + "' could not be read; no texture");
    return {};
  }
  TextCursor c(text, mtl_path.string());
  bool in_material = false;
  while (!c.at_end()) {
    if (!c.line_done()) {
      std::string_view kw = c.token(false);
      if (kw == "newmtl") {
        in_material = c.rest_of_line() == material;
      } else if (in_material && kw == "map_Kd") {
        std::string_view rest = c.rest_of_line();
        // Options (-s 1 1 1, -bm 0.5 ...) come first; the file name is the last word.
        if (!rest.empty() && rest[0] == '-') {
          std::size_t sp = rest.find_last_of(" \t");
          if (sp != std::string_view::npos) rest = rest.substr(sp + 1);
        }
        if (rest.empty()) return {};
        return (std::filesystem::path(mtllib).parent_path() / std::string(rest)).lexically_normal().generic_string();
      }
    }
    c.next_line();
  }
  stats.warnings.push_back("material '" + material + "' has no map_Kd in '" + mtllib + "'");
  return {};
}

}  // namespace

Mesh parse_obj(std::string_view text, const std::string& name, const std::filesystem::path& folder,
               MeshFileStats* stats_out) {
  MeshFileStats stats;
  std::vector<Vec3f> positions;
  std::vector<Vec2f> texcoords;
  std::vector<Vec3f> normals;
  std::vector<Corner> corners;
  std::vector<std::uint32_t> face_start{0};
  std::vector<std::uint32_t> face_group;
  std::vector<std::string> groups;
  std::unordered_map<std::string, std::uint32_t> group_index;
  bool any_group = false;
  std::uint32_t current_group = kInvalidIndex;  // "default" until a g/o record
  std::string mtllib, material;
  std::size_t ignored_records = 0;

  // A rough upper bound keeps a pathological file from reserving more than it could hold.
  positions.reserve(text.size() / 32);
  corners.reserve(text.size() / 12);
  face_start.reserve(text.size() / 32);
  face_group.reserve(text.size() / 32);
  TextCursor c(text, name);
  while (!c.at_end()) {
    if (c.line_done()) {
      c.next_line();
      continue;
    }
    std::string_view kw = c.token(false);
    if (kw == "v") {
      float x = c.read_float(false, "x of the vertex");
      float y = c.read_float(false, "y of the vertex");
      float z = c.read_float(false, "z of the vertex");
      if (positions.size() >= 0x7fffffffu) c.fail("more than 2^31 vertices");
      positions.emplace_back(x, y, z);
    } else if (kw == "vt") {
      float u = c.read_float(false, "u of the texture coordinate");
      float v = c.line_done() ? 0.0f : c.read_float(false, "v of the texture coordinate");
      texcoords.emplace_back(u, v);
    } else if (kw == "vn") {
      float x = c.read_float(false, "x of the normal");
      float y = c.read_float(false, "y of the normal");
      float z = c.read_float(false, "z of the normal");
      normals.emplace_back(x, y, z);
    } else if (kw == "f") {
      const std::size_t before = corners.size();
      while (!c.line_done()) {
        std::string_view tok = c.token(false);
        Corner k{kNone, kNone, kNone};
        std::size_t s1 = tok.find('/');
        k.v = resolve_index(c, tok.substr(0, s1), positions.size(), "vertex");
        if (s1 != std::string_view::npos) {
          std::string_view rest = tok.substr(s1 + 1);
          std::size_t s2 = rest.find('/');
          std::string_view t = rest.substr(0, s2);
          if (!t.empty()) k.vt = resolve_index(c, t, texcoords.size(), "texture coordinate");
          if (s2 != std::string_view::npos) {
            std::string_view n = rest.substr(s2 + 1);
            if (!n.empty()) k.vn = resolve_index(c, n, normals.size(), "normal");
            else c.fail("face corner '" + std::string(tok) + "' ends with '/'");
          }
        }
        corners.push_back(k);
      }
      const std::size_t count = corners.size() - before;
      if (count < 3) c.fail("face has " + std::to_string(count) + " corners; at least 3 are needed");
      face_start.push_back(std::uint32_t(corners.size()));
      if (current_group == kInvalidIndex) {
        auto [it, inserted] = group_index.try_emplace("default", std::uint32_t(groups.size()));
        if (inserted) groups.push_back("default");
        current_group = it->second;
      }
      face_group.push_back(current_group);
    } else if (kw == "g" || kw == "o") {
      std::string group(c.rest_of_line());
      if (group.empty()) group = "default";
      any_group = true;
      auto [it, inserted] = group_index.try_emplace(group, std::uint32_t(groups.size()));
      if (inserted) groups.push_back(group);
      current_group = it->second;
    } else if (kw == "mtllib") {
      if (mtllib.empty()) mtllib = std::string(c.rest_of_line());
    } else if (kw == "usemtl") {
      if (material.empty()) material = std::string(c.rest_of_line());
    } else {
      ++ignored_records;
    }
    c.next_line();
  }
  if (ignored_records) stats.warnings.push_back(std::to_string(ignored_records) + " unsupported records ignored");

  // One Mesh vertex per distinct (v, vt, vn): slot v holds the first triple that used v.
  const std::size_t nv = positions.size();
  std::vector<Corner> slot(nv, Corner{kNone, -2, -2});
  std::unordered_map<Corner, std::uint32_t, CornerHash> extra;
  std::vector<std::uint32_t> extra_v;  // file `v` of each appended vertex
  std::vector<Corner> extra_corner;
  std::vector<std::uint32_t> corner_vertex(corners.size());
  bool has_vt = false, has_vn = false;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Corner& k = corners[i];
    has_vt |= k.vt != kNone;
    has_vn |= k.vn != kNone;
    Corner& s = slot[std::size_t(k.v)];
    if (s.vt == -2) {
      s = k;
      corner_vertex[i] = std::uint32_t(k.v);
    } else if (s == k) {
      corner_vertex[i] = std::uint32_t(k.v);
    } else {
      auto [it, inserted] = extra.try_emplace(k, std::uint32_t(nv + extra_v.size()));
      if (inserted) {
        extra_v.push_back(std::uint32_t(k.v));
        extra_corner.push_back(k);
      }
      corner_vertex[i] = it->second;
    }
  }
  const std::size_t total = nv + extra_v.size();
  if (total > 0xfffffff0u) throw InputError(name, "", "more than 2^32 vertices after splitting seams");

  Mesh mesh;
  // Positions of Mesh vertex i < nv are the file's; seam copies follow.
  for (std::uint32_t v : extra_v) positions.push_back(positions[v]);
  mesh.positions = std::move(positions);
  stats.file_vertices = nv;
  stats.file_vertex_of.resize(total);
  if (has_vt) mesh.uvs.assign(total, Vec2f::Zero());
  if (has_vn) mesh.normals.assign(total, Vec3f::Zero());
  std::size_t missing_vt = 0, missing_vn = 0;
  auto fill = [&](std::size_t out, const Corner& k) {
    stats.file_vertex_of[out] = std::uint32_t(k.v);
    if (has_vt) {
      if (k.vt >= 0) mesh.uvs[out] = Vec2f(texcoords[std::size_t(k.vt)].x(), 1.0f - texcoords[std::size_t(k.vt)].y());
      else if (k.vt == kNone) ++missing_vt;
    }
    if (has_vn) {
      if (k.vn >= 0) mesh.normals[out] = normals[std::size_t(k.vn)];
      else if (k.vn == kNone) ++missing_vn;
    }
  };
  for (std::size_t v = 0; v < nv; ++v) {
    Corner k = slot[v];
    k.v = std::int32_t(v);
    fill(v, k);  // unreferenced vertices (vt == -2) keep zero UV / normal
  }
  for (std::size_t e = 0; e < extra_v.size(); ++e) fill(nv + e, extra_corner[e]);
  if (missing_vt) stats.warnings.push_back(std::to_string(missing_vt) + " vertices have no texture coordinate (set to 0,0)");
  if (missing_vn) stats.warnings.push_back(std::to_string(missing_vn) + " vertices have no normal (set to 0)");

  // Faces: drop degenerate ones, triangulate the rest.
  const std::size_t nf = face_group.size();
  stats.file_faces = nf;
  mesh.triangles.reserve(corners.size() > 2 * nf ? corners.size() - 2 * nf : nf);
  std::vector<std::uint32_t> keys, verts;
  std::array<std::size_t, 16> size_counts{};
  std::vector<std::uint32_t> labels;
  labels.reserve(mesh.triangles.capacity());
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t b = face_start[f], e = face_start[f + 1];
    if (e - b < size_counts.size()) ++size_counts[e - b];
    else ++stats.face_sizes[e - b];
    keys.clear();
    verts.clear();
    for (std::size_t i = b; i < e; ++i) {
      keys.push_back(std::uint32_t(corners[i].v));
      verts.push_back(corner_vertex[i]);
    }
    if (!detail::clean_polygon(keys, verts)) {
      ++stats.degenerate_faces;
      continue;
    }
    const std::size_t before = mesh.triangles.size();
    detail::triangulate_polygon(mesh.positions, verts, mesh.triangles);
    labels.resize(mesh.triangles.size(), face_group[f]);
    (void)before;
  }
  for (std::size_t k = 0; k < size_counts.size(); ++k)
    if (size_counts[k]) stats.face_sizes[k] += size_counts[k];
  if (stats.degenerate_faces)
    stats.warnings.push_back(std::to_string(stats.degenerate_faces) + " faces with a repeated vertex dropped");
  if (any_group) {
    mesh.face_labels = std::move(labels);
    mesh.label_names = std::move(groups);
  }
  if (!mtllib.empty() && !material.empty() && !folder.empty())
    mesh.base_color_texture = find_texture(folder, mtllib, material, stats);
  validate_mesh(mesh, name);
  if (stats_out) *stats_out = std::move(stats);
  return mesh;
}

Mesh read_obj(const std::filesystem::path& path, MeshFileStats* stats) {
  const detail::FileBytes text(path);
  std::filesystem::path folder = path.parent_path();
  if (folder.empty()) folder = ".";
  return parse_obj(text.view(), path.string(), folder, stats);
}

void write_obj(const Mesh& mesh, const std::filesystem::path& path) {
  validate_mesh(mesh, path.string());
  std::string out;
  out.reserve(mesh.positions.size() * 40 + mesh.triangles.size() * 30);
  out += "# written by boneless\n";
  auto put3 = [&](const char* kw, const Vec3f& p) {
    out += kw;
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      detail::append_number(out, p[k]);
    }
    out += '\n';
  };
  for (const Vec3f& p : mesh.positions) put3("v", p);
  for (const Vec2f& t : mesh.uvs) {
    out += "vt ";
    detail::append_number(out, t.x());
    out += ' ';
    detail::append_number(out, 1.0f - t.y());
    out += '\n';
  }
  for (const Vec3f& n : mesh.normals) put3("vn", n);
  const bool labels = !mesh.face_labels.empty();
  std::uint32_t current = kInvalidIndex;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (labels && mesh.face_labels[f] != current) {
      current = mesh.face_labels[f];
      out += "g ";
      out += current < mesh.label_names.size() && !mesh.label_names[current].empty() ? mesh.label_names[current]
                                                                                      : "label" + std::to_string(current);
      out += '\n';
    }
    out += 'f';
    for (std::uint32_t v : mesh.triangles[f]) {
      out += ' ';
      detail::append_number(out, std::uint64_t(v) + 1);
      if (mesh.has_uvs() || mesh.has_normals()) {
        out += '/';
        if (mesh.has_uvs()) detail::append_number(out, std::uint64_t(v) + 1);
        if (mesh.has_normals()) {
          out += '/';
          detail::append_number(out, std::uint64_t(v) + 1);
        }
      }
    }
    out += '\n';
  }
  write_file_atomically(path, out);
}

}  // namespace boneless
