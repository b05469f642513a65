// Procedural shapes. The humanoid is the zero set of a smooth union of capsules (a signed
// distance field), polygonised by marching tetrahedra on a Freudenthal grid (watertight and
// manifold by construction), then relaxed tangentially and projected back onto the surface so
// that triangles are well shaped enough for the mean-value encoding.
#include "assets/shapes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "core/error.h"
#include "core/halfedge.h"
#include "assets/humanoid.h"

namespace boneless {

// ---------------------------------------------------------------- icosphere
Mesh make_icosphere(int subdivisions, float radius) {
  BONELESS_ASSERT(subdivisions >= 0 && subdivisions <= 9, "icosphere subdivisions out of range");
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<Vec3f> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Tri> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                        {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (Vec3f& p : v) p.normalize();
  Mesh m;
  m.positions = std::move(v);
  m.triangles = std::move(f);
  for (int s = 0; s < subdivisions; ++s) {
    m = subdivide_midpoint(m);
    for (Vec3f& p : m.positions) p.normalize();
  }
  for (Vec3f& p : m.positions) p *= radius;
  return m;
}

// ---------------------------------------------------------------- subdivision
Mesh subdivide_midpoint(const Mesh& mesh) {
  Mesh out;
  out.positions = mesh.positions;
  out.positions.reserve(mesh.positions.size() + 3 * mesh.triangles.size() / 2 + 3);
  std::unordered_map<std::uint64_t, std::uint32_t> mid;
  mid.reserve(3 * mesh.triangles.size() / 2 + 3);
  auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
    auto [it, inserted] = mid.try_emplace(key, static_cast<std::uint32_t>(out.positions.size()));
    if (inserted) out.positions.push_back(0.5f * (mesh.positions[a] + mesh.positions[b]));
    return it->second;
  };
  out.triangles.reserve(mesh.triangles.size() * 4);
  for (const Tri& tri : mesh.triangles) {
    const std::uint32_t ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]), ca = midpoint(tri[2], tri[0]);
    out.triangles.push_back({tri[0], ab, ca});
    out.triangles.push_back({tri[1], bc, ab});
    out.triangles.push_back({tri[2], ca, bc});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

// ---------------------------------------------------------------- capsule
Mesh make_capsule(float radius, float height, int segments, int rings, int cap_rings) {
  BONELESS_ASSERT(segments >= 3 && rings >= 1 && cap_rings >= 0, "capsule resolution out of range");
  Mesh m;
  // Rows of vertices from bottom to top: bottom cap rings, body rings, top cap rings.
  std::vector<std::pair<float, float>> rows;  // (y, ring radius)
  const float pi = std::numbers::pi_v<float>;
  for (int k = 1; k <= cap_rings; ++k) {
    float a = -pi / 2 + pi / 2 * float(k) / float(cap_rings + 1);
    rows.push_back({radius * std::sin(a), radius * std::cos(a)});
  }
  for (int k = 0; k <= rings; ++k) rows.push_back({height * float(k) / float(rings), radius});
  for (int k = cap_rings; k >= 1; --k) {
    float a = pi / 2 - pi / 2 * float(k) / float(cap_rings + 1);
    rows.push_back({height + radius * std::sin(a), radius * std::cos(a)});
  }
  const float bottom_y = cap_rings > 0 ? -radius : 0.0f;
  const float top_y = cap_rings > 0 ? height + radius : height;
  m.positions.push_back({0, bottom_y, 0});
  for (auto [y, r] : rows)
    for (int s = 0; s < segments; ++s) {
      float phi = 2 * pi * float(s) / float(segments);
      m.positions.push_back({r * std::cos(phi), y, -r * std::sin(phi)});
    }
  m.positions.push_back({0, top_y, 0});
  const std::uint32_t top = static_cast<std::uint32_t>(m.positions.size() - 1);
  auto at = [&](std::size_t row, int s) { return static_cast<std::uint32_t>(1 + row * segments + (s % segments)); };
  // Counter-clockwise seen from outside; phi runs counter-clockwise seen from +y.
  for (int s = 0; s < segments; ++s) m.triangles.push_back({0, at(0, s + 1), at(0, s)});
  for (std::size_t r = 0; r + 1 < rows.size(); ++r)
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  const std::size_t last = rows.size() - 1;
  for (int s = 0; s < segments; ++s) m.triangles.push_back({top, at(last, s), at(last, s + 1)});
  return m;
}

// ---------------------------------------------------------------- humanoid
namespace {

float capsule_distance(const HumanoidPart& c, const Vec3f& p) {
  Vec3f ab = c.b - c.a;
  float t = std::clamp((p - c.a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
  return (p - (c.a + t * ab)).norm() - (c.ra + t * (c.rb - c.ra));
}

// Polynomial smooth minimum (blend radius k): joins parts with fillets, keeping one surface.
float smooth_min(float a, float b, float k) {
  float h = std::clamp(0.5f + 0.5f * (b - a) / k, 0.0f, 1.0f);
  return b + (a - b) * h - k * h * (1.0f - h);
}

float humanoid_sdf(const Vec3f& p) {
  float d = 1e9f;
  for (const HumanoidPart& c : humanoid_parts()) d = smooth_min(d, capsule_distance(c, p), 0.03f);
  return d;
}

Vec3f humanoid_gradient(const Vec3f& p) {
  const float e = 1e-4f;
  return Vec3f(humanoid_sdf(p + Vec3f(e, 0, 0)) - humanoid_sdf(p - Vec3f(e, 0, 0)),
               humanoid_sdf(p + Vec3f(0, e, 0)) - humanoid_sdf(p - Vec3f(0, e, 0)),
               humanoid_sdf(p + Vec3f(0, 0, e)) - humanoid_sdf(p - Vec3f(0, 0, e))) /
         (2 * e);
}

// Marching tetrahedra over the grid [lo, lo + h * n): each cube split into the six
// tetrahedra of the Freudenthal triangulation around its main diagonal.
Mesh marching_tetrahedra(const Vec3f& lo, float h, const Eigen::Vector3i& n) {
  const std::size_t nx = n.x() + 1, ny = n.y() + 1, nz = n.z() + 1;
  auto index = [&](std::size_t x, std::size_t y, std::size_t z) { return (x * ny + y) * nz + z; };
  std::vector<float> value(nx * ny * nz);
  for (std::size_t x = 0; x < nx; ++x)
    for (std::size_t y = 0; y < ny; ++y)
      for (std::size_t z = 0; z < nz; ++z) {
        float f = humanoid_sdf(lo + h * Vec3f(float(x), float(y), float(z)));
        value[index(x, y, z)] = f == 0.0f ? 1e-12f : f;  // no vertex exactly on a grid point
      }
  auto point = [&](std::size_t i) {
    std::size_t z = i % nz, y = (i / nz) % ny, x = i / (nz * ny);
    return Vec3f(lo + h * Vec3f(float(x), float(y), float(z)));
  };
  Mesh m;
  std::unordered_map<std::uint64_t, std::uint32_t> edge_vertex;
  auto vertex_on = [&](std::size_t a, std::size_t b) {
    std::uint64_t key = std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
    auto [it, inserted] = edge_vertex.try_emplace(key, static_cast<std::uint32_t>(m.positions.size()));
    if (inserted) {
      float fa = value[a], fb = value[b];
      float t = fa / (fa - fb);
      m.positions.push_back(point(a) + t * (point(b) - point(a)));
    }
    return it->second;
  };
  // Orient each triangle by the tetrahedron it cuts (normal from its inside corners to its
  // outside corners): robust even for the slivers whose own normal is mostly rounding noise.
  auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, const Vec3f& outward) {
    Vec3f normal = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
    if (normal.dot(outward) < 0) std::swap(b, c);
    m.triangles.push_back({a, b, c});
  };
  // Cube corners: bit 0 = x, bit 1 = y, bit 2 = z. Six tetrahedra share the diagonal 0-7.
  static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (std::size_t x = 0; x + 1 < nx; ++x)
    for (std::size_t y = 0; y + 1 < ny; ++y)
      for (std::size_t z = 0; z + 1 < nz; ++z) {
        std::size_t corner[8];
        bool any_in = false, any_out = false;
        for (int c = 0; c < 8; ++c) {
          corner[c] = index(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
          (value[corner[c]] < 0 ? any_in : any_out) = true;
        }
        if (!any_in || !any_out) continue;
        for (const auto& tet : kTets) {
          std::size_t in[4], out[4];
          int ni = 0, no = 0;
          for (int k = 0; k < 4; ++k) {
            std::size_t g = corner[tet[k]];
            if (value[g] < 0) in[ni++] = g; else out[no++] = g;
          }
          if (ni == 0 || no == 0) continue;
          Vec3f in_centre = Vec3f::Zero(), out_centre = Vec3f::Zero();
          for (int k = 0; k < ni; ++k) in_centre += point(in[k]) / float(ni);
          for (int k = 0; k < no; ++k) out_centre += point(out[k]) / float(no);
          const Vec3f outward = out_centre - in_centre;
          if (ni == 1 || no == 1) {
            std::size_t lone = ni == 1 ? in[0] : out[0];
            const std::size_t* other = ni == 1 ? out : in;
            emit(vertex_on(lone, other[0]), vertex_on(lone, other[1]), vertex_on(lone, other[2]), outward);
          } else {
            // The cut is the quad in0-out0, in0-out1, in1-out1, in1-out0 (a cycle).
            std::uint32_t a = vertex_on(in[0], out[0]), b = vertex_on(in[0], out[1]);
            std::uint32_t c = vertex_on(in[1], out[1]), d = vertex_on(in[1], out[0]);
            emit(a, b, c, outward);
            emit(a, c, d, outward);
          }
        }
      }
  return m;
}

// Tangential relaxation: each vertex moves toward the centroid of its ring within its tangent
// plane, then Newton-projects back onto the zero set. Evens out the slivers of marching
// tetrahedra without changing the shape.
void relax_on_surface(Mesh& m, int iterations) {
  HalfedgeMesh he(m.positions.size(), m.triangles);
  std::vector<std::uint32_t> ring;
  std::vector<Vec3f> next(m.positions.size());
  for (int it = 0; it < iterations; ++it) {
    std::vector<Vec3f> normals = vertex_normals(m.positions, m.triangles);
    for (std::uint32_t v = 0; v < m.positions.size(); ++v) {
      he.one_ring(v, ring);
      Vec3f c = Vec3f::Zero();
      for (std::uint32_t w : ring) c += m.positions[w];
      c /= float(ring.size());
      Vec3f d = c - m.positions[v];
      d -= normals[v] * normals[v].dot(d);
      Vec3f p = m.positions[v] + 0.5f * d;
      for (int k = 0; k < 2; ++k) {
        Vec3f g = humanoid_gradient(p);
        float g2 = g.squaredNorm();
        if (g2 > 1e-12f) p -= humanoid_sdf(p) * g / g2;
      }
      next[v] = p;
    }
    m.positions.swap(next);
  }
}

Mesh humanoid_at_cell_size(float h) {
  const Vec3f lo(-0.75f, -0.05f, -0.25f), hi(0.75f, 1.85f, 0.35f);
  Eigen::Vector3i n((hi - lo).x() / h + 1, (hi - lo).y() / h + 1, (hi - lo).z() / h + 1);
  return marching_tetrahedra(lo, h, n);
}

}  // namespace

Mesh make_humanoid(std::size_t target_vertices) {
  target_vertices = std::clamp<std::size_t>(target_vertices, 5000, 200000);
  // Vertex count scales with 1 / h^2; calibrate on a coarse grid, then polygonise once.
  const float h0 = 0.03f;
  const std::size_t n0 = humanoid_at_cell_size(h0).positions.size();
  const float h = h0 * std::sqrt(float(n0) / float(target_vertices));
  Mesh m = humanoid_at_cell_size(h);
  relax_on_surface(m, 4);
  return m;
}

std::vector<std::pair<std::string, std::uint32_t>> humanoid_landmarks(const Mesh& humanoid) {
  std::vector<std::pair<std::string, Vec3f>> all;
  for (const HumanoidLandmark& l : humanoid_landmark_points()) all.push_back({l.name, l.rest});
  std::vector<std::pair<std::string, std::uint32_t>> out;
  std::vector<std::uint8_t> taken(humanoid.positions.size(), 0);
  for (const auto& [name, at] : all) {
    std::uint32_t best = kInvalidIndex;
    float best_d = std::numeric_limits<float>::infinity();
    for (std::uint32_t v = 0; v < humanoid.positions.size(); ++v) {
      float d = (humanoid.positions[v] - at).squaredNorm();
      if (!taken[v] && d < best_d) best_d = d, best = v;
    }
    if (best == kInvalidIndex) break;
    taken[best] = 1;
    out.push_back({name, best});
  }
  return out;
}

}  // namespace boneless
