// Pyramid coordinates: dissertation chapter 5.1 ("Pyramid coordinates", "Reconstruction",
// eq. 5.1 and 5.2, and the stretch scaling of the edge weights). See pyramid_coordinates.h for
// the definitions; the open-fan variant (boundary and non-manifold vertices) is ours.
#include "offline/pyramid/pyramid_coordinates.h"

#include <cmath>
#include <complex>
#include <numbers>

#include "core/error.h"
#include "core/halfedge.h"

namespace boneless::pyramid {
namespace {

constexpr double kPi = std::numbers::pi;
// Relative sizes under which a ring counts as degenerate.
constexpr double kAreaEps = 1e-12;
constexpr double kLengthEps = 1e-9;
// A stored vertex must come back from its own ring to this fraction of the ring's size.
constexpr double kReproduceTolerance = 1e-6;

double ring_size(std::span<const Vec3d> ring, const Vec3d& centre) {
  double s = 0;
  for (const Vec3d& q : ring) s = std::max(s, (q - centre).norm());
  return s;
}

// Unit vector perpendicular to n (n unit), chosen from the coordinate axis least aligned with n.
Vec3d perpendicular(const Vec3d& n) {
  Vec3d axis = Vec3d::UnitX();
  if (std::abs(n.y()) < std::abs(n.x()) && std::abs(n.y()) <= std::abs(n.z()))
    axis = Vec3d::UnitY();
  else if (std::abs(n.z()) < std::abs(n.x()) && std::abs(n.z()) < std::abs(n.y()))
    axis = Vec3d::UnitZ();
  return n.cross(axis).normalized();
}

Vec3d ring_mean(std::span<const Vec3d> ring) {
  Vec3d c = Vec3d::Zero();
  if (ring.empty()) return c;
  for (const Vec3d& q : ring) c += q;
  return c / double(ring.size());
}

// Per-entry inputs of the reconstruction (see MeshCoordinates' derived arrays).
struct EntryView {
  const double* mvc_weight;  // closed rings
  const double* cot_beta;
  const double* length;
  const double* layout_x;  // open fans
  const double* layout_y;
};

// The shared reconstruction from the per-entry inputs.
Vec3d reconstruct_entries(RingKind kind, const EntryView& e, std::span<const Vec3d> ring, const Vec3d& current,
                          const ReconstructOptions& options) {
  const std::size_t m = ring.size();
  Vec3d c, n;
  if (kind == RingKind::kNone || !ring_frame(ring, c, n)) return ring_mean(ring);
  // Projected ring (relative to c) and heights above the plane; small fixed buffers for the
  // common valences, the heap beyond.
  constexpr std::size_t kStack = 32;
  Vec3d qp_stack[kStack];
  double s_stack[kStack];
  std::vector<Vec3d> qp_heap;
  std::vector<double> s_heap;
  Vec3d* qp = qp_stack;
  double* s = s_stack;
  if (m > kStack) {
    qp_heap.resize(m);
    s_heap.resize(m);
    qp = qp_heap.data();
    s = s_heap.data();
  }
  for (std::size_t k = 0; k < m; ++k) {
    const Vec3d d = ring[k] - c;
    s[k] = d.dot(n);
    qp[k] = d - s[k] * n;
  }
  Vec3d vp = Vec3d::Zero();  // v' relative to c
  bool placed = false;
  if (kind == RingKind::kClosed) {
    const Vec3d cur = (current - c) - ((current - c).dot(n)) * n;
    for (int pass = options.stretch ? 0 : 1; pass < 2 && !placed; ++pass) {
      double sum = 0;
      Vec3d acc = Vec3d::Zero();
      for (std::size_t k = 0; k < m; ++k) {
        double w = e.mvc_weight[k];
        if (pass == 0) w *= (cur - qp[k]).norm() / e.length[k];  // the chapter's stretch term
        sum += w;
        acc += w * qp[k];
      }
      if (std::abs(sum) > 1e-300 && std::isfinite(sum) && acc.allFinite()) {
        vp = acc / sum;
        placed = vp.allFinite();
      }
    }
  } else {
    // Open fan: fit the stored polar layout to the projected ring by a 2D similarity (complex
    // a, b minimising sum |a p_k + b - q_k|^2); v' is b, the image of the layout's origin.
    const Vec3d t = perpendicular(n), b = n.cross(t);
    using C = std::complex<double>;
    C pm(0, 0), qm(0, 0);
    for (std::size_t k = 0; k < m; ++k) {
      pm += C(e.layout_x[k], e.layout_y[k]);
      qm += C(qp[k].dot(t), qp[k].dot(b));
    }
    pm /= double(m);
    qm /= double(m);
    C num(0, 0);
    double den = 0;
    for (std::size_t k = 0; k < m; ++k) {
      const C p = C(e.layout_x[k], e.layout_y[k]) - pm;
      num += std::conj(p) * (C(qp[k].dot(t), qp[k].dot(b)) - qm);
      den += std::norm(p);
    }
    if (den > 0 && std::isfinite(den)) {
      const C origin = qm - (num / den) * pm;
      vp = origin.real() * t + origin.imag() * b;
      placed = vp.allFinite();
    }
  }
  if (!placed) return ring_mean(ring);
  double h = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double l = options.scale_free ? (vp - qp[k]).norm() : e.length[k];
    h += l * e.cot_beta[k] + s[k];
  }
  h /= double(m);
  const Vec3d v = c + vp + h * n;
  return v.allFinite() ? v : ring_mean(ring);
}

// The derived per-entry values of one vertex (m ring entries; alpha has m or m - 1 entries).
void derive_entries(RingKind kind, std::uint32_t m, const double* alpha, const double* beta, const double* length,
                    double* mvc_weight, double* cot_beta, double* layout_x, double* layout_y) {
  double phi = 0;
  for (std::uint32_t k = 0; k < m; ++k) {
    cot_beta[k] = std::cos(beta[k]) / std::max(std::sin(beta[k]), 1e-12);
    mvc_weight[k] = layout_x[k] = layout_y[k] = 0;
    if (kind == RingKind::kClosed) {
      mvc_weight[k] = (std::tan(0.5 * alpha[(k + m - 1) % m]) + std::tan(0.5 * alpha[k])) / length[k];
    } else if (kind == RingKind::kOpen) {
      if (k > 0) phi += alpha[k - 1];
      layout_x[k] = length[k] * std::cos(phi);
      layout_y[k] = length[k] * std::sin(phi);
    }
  }
}

// reconstruct() for one vertex's raw coordinates.
Vec3d reconstruct_raw(RingKind kind, const double* alpha, const double* beta, const double* length,
                      std::span<const Vec3d> ring, const Vec3d& current, const ReconstructOptions& options) {
  const std::uint32_t m = static_cast<std::uint32_t>(ring.size());
  std::vector<double> buf(4 * std::size_t(m));
  derive_entries(kind, m, alpha, beta, length, buf.data(), buf.data() + m, buf.data() + 2 * m, buf.data() + 3 * m);
  const EntryView e{buf.data(), buf.data() + m, length, buf.data() + 2 * m, buf.data() + 3 * m};
  return reconstruct_entries(kind, e, ring, current, options);
}

}  // namespace

Rings build_rings(std::size_t vertex_count, std::span<const Tri> triangles) {
  const HalfedgeMesh he(vertex_count, triangles);
  Rings r;
  r.kind.assign(vertex_count, RingKind::kNone);
  r.offsets.assign(vertex_count + 1, 0);
  const std::size_t guard_limit = he.face_count() + 2;
  auto is_open = [&](std::uint32_t h) { return h == kInvalidIndex || he.is_boundary_halfedge(h); };
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    const std::uint32_t h0 = he.vertex_halfedge(v);
    if (h0 != kInvalidIndex) {
      // Walk clockwise to the start of the fan (or around it once: closed).
      std::uint32_t start = h0;
      bool closed = false;
      for (std::size_t guard = 0; guard < guard_limit; ++guard) {
        const std::uint32_t o = he.opposite(start);
        if (is_open(o)) break;
        const std::uint32_t back = he.next(o);
        if (back == h0) {
          closed = true;
          start = h0;
          break;
        }
        start = back;
      }
      // Then counter-clockwise, collecting the neighbours.
      std::uint32_t h = start;
      const std::size_t first = r.ids.size();
      for (std::size_t guard = 0; guard < guard_limit; ++guard) {
        r.ids.push_back(he.to_vertex(h));
        const std::uint32_t in = he.prev(h);
        const std::uint32_t o = he.opposite(in);
        if (is_open(o)) {
          r.ids.push_back(he.from_vertex(in));
          closed = false;
          break;
        }
        h = o;
        if (h == start) break;
      }
      const std::size_t m = r.ids.size() - first;
      if (closed && m >= 3)
        r.kind[v] = RingKind::kClosed;
      else if (!closed && m >= 2)
        r.kind[v] = RingKind::kOpen;
      else
        r.ids.resize(first);
    }
    r.offsets[v + 1] = static_cast<std::uint32_t>(r.ids.size());
  }
  return r;
}

bool ring_frame(std::span<const Vec3d> ring, Vec3d& centre, Vec3d& normal) {
  centre = ring_mean(ring);
  normal = Vec3d::Zero();
  const std::size_t m = ring.size();
  if (m < 2) return false;
  Vec3d area = Vec3d::Zero();
  for (std::size_t k = 0; k < m; ++k) area += (ring[k] - centre).cross(ring[(k + 1) % m] - centre);
  const double size = ring_size(ring, centre);
  const double norm = area.norm();
  if (!(norm > kAreaEps * size * size) || !std::isfinite(norm)) return false;
  normal = area / norm;
  return true;
}

VertexCoordinates compute_coordinates(const Vec3d& vertex, std::span<const Vec3d> ring, RingKind kind) {
  VertexCoordinates out;
  const std::size_t m = ring.size();
  if (kind == RingKind::kNone || (kind == RingKind::kClosed && m < 3) || (kind == RingKind::kOpen && m < 2))
    return out;
  Vec3d c, n;
  if (!ring_frame(ring, c, n)) return out;
  const double size = ring_size(ring, c);
  const Vec3d vp = (vertex - c) - ((vertex - c).dot(n)) * n;
  std::vector<Vec3d> e(m);
  out.length.resize(m);
  out.beta.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const Vec3d d = ring[k] - c;
    e[k] = (d - d.dot(n) * n) - vp;  // projected edge v' -> q'_k
    out.length[k] = e[k].norm();
    if (!(out.length[k] > kLengthEps * size)) return VertexCoordinates{};
    out.beta[k] = std::atan2(out.length[k], n.dot(vertex - ring[k]));
  }
  const std::size_t angles = kind == RingKind::kClosed ? m : m - 1;
  out.alpha.resize(angles);
  for (std::size_t k = 0; k < angles; ++k) {
    const Vec3d& a = e[k];
    const Vec3d& b = e[(k + 1) % m];
    out.alpha[k] = std::atan2(a.cross(b).dot(n), a.dot(b));
    // A projected edge pair pointing apart (v' on the line through two neighbours) has no
    // usable tan(alpha / 2).
    if (kind == RingKind::kClosed && std::abs(out.alpha[k]) > kPi - 1e-6) return VertexCoordinates{};
  }
  out.kind = kind;
  // The weights can still cancel (v' on the ring's outline): check that the ring gives the
  // vertex back.
  const Vec3d back = reconstruct_raw(kind, out.alpha.data(), out.beta.data(), out.length.data(), ring, vertex, {});
  if (!((back - vertex).norm() <= kReproduceTolerance * std::max(size, 1e-300))) return VertexCoordinates{};
  return out;
}

Vec3d reconstruct(const VertexCoordinates& coords, std::span<const Vec3d> ring, const Vec3d& current,
                  const ReconstructOptions& options) {
  if (coords.kind == RingKind::kNone || ring.size() != coords.beta.size()) return ring_mean(ring);
  return reconstruct_raw(coords.kind, coords.alpha.data(), coords.beta.data(), coords.length.data(), ring, current,
                         options);
}

void MeshCoordinates::derive(const Rings& rings) {
  const std::size_t entries = rings.ids.size();
  mvc_weight.assign(entries, 0.0);
  cot_beta.assign(entries, 0.0);
  layout_x.assign(entries, 0.0);
  layout_y.assign(entries, 0.0);
  for (std::uint32_t v = 0; v < rings.vertex_count(); ++v) {
    if (kind[v] == RingKind::kNone) continue;
    const std::uint32_t o = rings.offsets[v];
    derive_entries(kind[v], rings.valence(v), alpha.data() + o, beta.data() + o, length.data() + o,
                   mvc_weight.data() + o, cot_beta.data() + o, layout_x.data() + o, layout_y.data() + o);
  }
}

MeshCoordinates compute_mesh_coordinates(const Rings& rings, std::span<const Vec3d> positions) {
  BONELESS_ASSERT(positions.size() == rings.vertex_count(), "one position per ring");
  MeshCoordinates out;
  const std::size_t n = rings.vertex_count();
  out.kind.assign(n, RingKind::kNone);
  out.alpha.assign(rings.ids.size(), 0.0);
  out.beta.assign(rings.ids.size(), 0.0);
  out.length.assign(rings.ids.size(), 0.0);
  std::vector<Vec3d> ring;
  for (std::uint32_t v = 0; v < n; ++v) {
    ring.clear();
    for (std::uint32_t j : rings.ring(v)) ring.push_back(positions[j]);
    const VertexCoordinates vc = compute_coordinates(positions[v], ring, rings.kind[v]);
    if (vc.kind == RingKind::kNone) continue;
    out.kind[v] = vc.kind;
    const std::uint32_t o = rings.offsets[v];
    std::copy(vc.alpha.begin(), vc.alpha.end(), out.alpha.begin() + o);
    std::copy(vc.beta.begin(), vc.beta.end(), out.beta.begin() + o);
    std::copy(vc.length.begin(), vc.length.end(), out.length.begin() + o);
  }
  out.derive(rings);
  return out;
}

VertexCoordinates vertex_coordinates(const MeshCoordinates& coords, const Rings& rings, std::uint32_t v) {
  VertexCoordinates vc;
  vc.kind = coords.kind[v];
  if (vc.kind == RingKind::kNone) return vc;
  const std::uint32_t o = rings.offsets[v], m = rings.valence(v);
  const std::uint32_t angles = vc.kind == RingKind::kClosed ? m : m - 1;
  vc.alpha.assign(coords.alpha.begin() + o, coords.alpha.begin() + o + angles);
  vc.beta.assign(coords.beta.begin() + o, coords.beta.begin() + o + m);
  vc.length.assign(coords.length.begin() + o, coords.length.begin() + o + m);
  return vc;
}

Vec3d reconstruct_vertex(const MeshCoordinates& coords, const Rings& rings, std::uint32_t v,
                         std::span<const Vec3d> positions, const Vec3d& current, const ReconstructOptions& options) {
  const std::uint32_t o = rings.offsets[v], m = rings.valence(v);
  constexpr std::size_t kStack = 32;
  Vec3d stack[kStack];
  std::vector<Vec3d> heap;
  Vec3d* ring = stack;
  if (m > kStack) {
    heap.resize(m);
    ring = heap.data();
  }
  for (std::uint32_t k = 0; k < m; ++k) ring[k] = positions[rings.ids[o + k]];
  const EntryView e{coords.mvc_weight.data() + o, coords.cot_beta.data() + o, coords.length.data() + o,
                    coords.layout_x.data() + o, coords.layout_y.data() + o};
  return reconstruct_entries(coords.kind[v], e, std::span<const Vec3d>(ring, m), current, options);
}

MeshCoordinates interpolate(const Rings& rings, const MeshCoordinates& a, const MeshCoordinates& b, double t) {
  BONELESS_ASSERT(a.kind.size() == b.kind.size() && a.alpha.size() == b.alpha.size(), "same rings");
  MeshCoordinates out;
  out.kind.resize(a.kind.size());
  for (std::size_t v = 0; v < a.kind.size(); ++v) out.kind[v] = a.kind[v] == b.kind[v] ? a.kind[v] : RingKind::kNone;
  out.alpha.resize(a.alpha.size());
  out.beta.resize(a.beta.size());
  out.length.resize(a.length.size());
  for (std::size_t k = 0; k < a.alpha.size(); ++k) {
    out.alpha[k] = (1 - t) * a.alpha[k] + t * b.alpha[k];
    out.beta[k] = (1 - t) * a.beta[k] + t * b.beta[k];
    out.length[k] = (1 - t) * a.length[k] + t * b.length[k];
  }
  out.derive(rings);
  return out;
}

}  // namespace boneless::pyramid
