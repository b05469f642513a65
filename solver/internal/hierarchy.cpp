// Bake of the multiresolution mean-value hierarchy: dissertation chapter 6 ("the
// multi-resolution hierarchy is constructed using a simplification procedure that removes the
// non-marker vertices ... using a sequence of half-edge collapse operations"), organised in
// levels of independent sets as DESIGN.md asks. Collapses are ranked by a quadric error
// (Garland & Heckbert 1997) normalised by area, plus a small edge-length term that keeps the
// coarse meshes evenly sampled.
#include "solver/internal/hierarchy.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/thread_pool.h"
#include "solver/internal/collapse_mesh.h"

namespace boneless::solver {

void EncodedSet::push(std::uint32_t v, std::span<const std::uint32_t> ring_ids, const VertexEncoding& enc) {
  vertices.push_back(v);
  ring.insert(ring.end(), ring_ids.begin(), ring_ids.end());
  if (enc.kind == EncodingKind::kInterior) {
    BONELESS_ASSERT(enc.weights.size() == ring_ids.size(), "weights do not match the ring");
    weights.insert(weights.end(), enc.weights.begin(), enc.weights.end());
  } else {
    weights.insert(weights.end(), ring_ids.size(), 0.0f);
  }
  offsets.push_back(static_cast<std::uint32_t>(ring.size()));
  coef.push_back(enc.kind == EncodingKind::kNone ? Vec3f::Zero() : enc.coef);
  kinds.push_back(enc.kind);
}

namespace {

constexpr double kEdgeLengthWeight = 0.1;
// Vertices whose encoding would amplify ring motion more than this stay for a later level.
constexpr double kMaxSensitivity = 2.5;

struct Quadric {
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  double area = 0.0;
};

double collapse_cost(const Quadric& qv, const Quadric& qu, const Vec3d& pv, const Vec3d& pu) {
  const Eigen::Vector4d x(pu.x(), pu.y(), pu.z(), 1.0);
  const double qem = std::max(0.0, x.dot((qv.q + qu.q) * x));
  const double area = qv.area + qu.area;
  return (area > 0.0 ? qem / area : 0.0) + kEdgeLengthWeight * (pv - pu).squaredNorm();
}

VertexEncoding encode_in(const CollapseMesh& cm, std::uint32_t v, std::span<const std::uint32_t> ring, bool boundary,
                         bool check_sensitivity = false) {
  thread_local std::vector<Vec3d> pos;
  pos.resize(ring.size());
  for (std::size_t k = 0; k < ring.size(); ++k) pos[k] = cm.position(ring[k]);
  VertexEncoding enc = encode_vertex(cm.position(v), pos, boundary);
  if (check_sensitivity && enc.kind != EncodingKind::kNone &&
      encoding_sensitivity(enc.kind, enc.weights, enc.coef, pos) > kMaxSensitivity)
    enc = VertexEncoding{};
  return enc;
}

// The same entries ordered by vertex id. A level's entries are independent, so their order is
// free; in vertex order (spatially coherent on real meshes) the threads replaying a level write
// disjoint stretches of memory instead of interleaved cache lines, and read nearby rings.
EncodedSet sorted_by_vertex(const EncodedSet& set) {
  std::vector<std::uint32_t> order(set.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return set.vertices[a] < set.vertices[b]; });
  EncodedSet out;
  out.vertices.reserve(set.size());
  out.ring.reserve(set.ring.size());
  out.weights.reserve(set.weights.size());
  for (std::uint32_t k : order) {
    out.vertices.push_back(set.vertices[k]);
    out.ring.insert(out.ring.end(), set.ring.begin() + set.offsets[k], set.ring.begin() + set.offsets[k + 1]);
    out.weights.insert(out.weights.end(), set.weights.begin() + set.offsets[k], set.weights.begin() + set.offsets[k + 1]);
    out.offsets.push_back(static_cast<std::uint32_t>(out.ring.size()));
    out.coef.push_back(set.coef[k]);
    out.kinds.push_back(set.kinds[k]);
  }
  return out;
}

void run_chunks(ThreadPool* pool, std::size_t n, std::size_t chunk, const std::function<void(std::size_t, std::size_t)>& fn) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  auto body = [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) fn(c * chunk, std::min(n, (c + 1) * chunk));
  };
  if (pool && chunks > 1)
    pool->parallel_for(chunks, 1, body);
  else
    body(0, chunks);
}

}  // namespace

Hierarchy build_hierarchy(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                          std::span<const std::uint32_t> markers, const BakeOptions& options) {
  const std::size_t n = positions.size();
  ThreadPool pool(options.threads);
  CollapseMesh cm(positions, triangles);
  std::vector<std::uint8_t> is_marker(n, 0);
  for (std::uint32_t m : markers) {
    BONELESS_ASSERT(m < n, "marker vertex out of range");
    BONELESS_ASSERT(!is_marker[m], "duplicate marker vertex");
    is_marker[m] = 1;
  }
  Hierarchy h;
  h.vertex_count = static_cast<std::uint32_t>(n);
  h.markers.assign(markers.begin(), markers.end());

  std::vector<Quadric> quadrics(n);
  for (const Tri& t : triangles) {
    const Vec3d &a = positions[t[0]], &b = positions[t[1]], &c = positions[t[2]];
    Vec3d nrm = (b - a).cross(c - a);
    const double len = nrm.norm();
    if (!(len > 0.0)) continue;
    nrm /= len;
    const Eigen::Vector4d p(nrm.x(), nrm.y(), nrm.z(), -nrm.dot(a));
    const Eigen::Matrix4d k = (0.5 * len) * (p * p.transpose());
    for (std::uint32_t v : t) {
      quadrics[v].q += k;
      quadrics[v].area += 0.5 * len;
    }
  }

  const std::size_t target_opt =
      std::max<std::size_t>(markers.size(), static_cast<std::size_t>(std::llround(options.opt_fraction * double(n))));
  const std::size_t removable = n > markers.size() ? n - markers.size() : 1;
  const CollapseLimits limits;
  bool snapped = false;
  auto snapshot = [&] {
    std::vector<std::uint32_t> ring;
    for (std::uint32_t v = 0; v < n; ++v) {
      if (!cm.alive(v)) continue;
      bool boundary = false;
      VertexEncoding enc;
      // Ill-conditioned encodings (vertex far above a thin or tiny ring) would make the fixed
      // Hessian a poor model of G; such a vertex is an unknown without its own residual.
      if (cm.ring(v, ring, boundary)) enc = encode_in(cm, v, ring, boundary, true);
      if (enc.kind == EncodingKind::kNone) ring.clear();
      h.opt.push(v, ring, enc);
    }
    h.opt_level = static_cast<std::uint32_t>(h.levels.size());
    snapped = true;
  };
  if (cm.alive_count() <= target_opt) snapshot();

  std::vector<std::uint32_t> stamp(n, 0);
  std::vector<std::uint32_t> candidates;
  std::vector<double> best_cost;
  std::vector<std::uint32_t> best_target;
  auto best_collapse = [&](std::uint32_t v, std::span<const std::uint32_t> ring, double& cost) {
    std::uint32_t best = kInvalidIndex;
    cost = 0.0;
    for (std::uint32_t u : ring) {
      if (!cm.can_collapse(v, u, limits)) continue;
      const double c = collapse_cost(quadrics[v], quadrics[u], cm.position(v), cm.position(u));
      if (best == kInvalidIndex || c < cost) {
        best = u;
        cost = c;
      }
    }
    return best;
  };

  for (std::uint32_t level = 1;; ++level) {
    candidates.clear();
    for (std::uint32_t v = 0; v < n; ++v)
      if (cm.alive(v) && !is_marker[v] && !cm.faces_of(v).empty()) candidates.push_back(v);
    best_cost.assign(candidates.size(), 0.0);
    best_target.assign(candidates.size(), kInvalidIndex);
    run_chunks(&pool, candidates.size(), 512, [&](std::size_t b, std::size_t e) {
      std::vector<std::uint32_t> ring;
      for (std::size_t i = b; i < e; ++i) {
        bool boundary = false;
        if (!cm.ring(candidates[i], ring, boundary)) continue;
        if (ring.size() < 3) continue;
        best_target[i] = best_collapse(candidates[i], ring, best_cost[i]);
      }
    });
    std::vector<std::uint32_t> order;
    for (std::uint32_t i = 0; i < candidates.size(); ++i)
      if (best_target[i] != kInvalidIndex) order.push_back(i);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      if (best_cost[a] != best_cost[b]) return best_cost[a] < best_cost[b];
      return candidates[a] < candidates[b];
    });

    EncodedSet removed;
    std::vector<std::uint32_t> ring;
    for (std::uint32_t i : order) {
      if (!snapped && cm.alive_count() <= target_opt) break;
      const std::uint32_t v = candidates[i];
      if (stamp[v] == level) continue;
      bool boundary = false;
      if (!cm.ring(v, ring, boundary)) continue;
      std::uint32_t u = best_target[i];
      if (stamp[u] == level || !cm.can_collapse(v, u, limits)) {
        // An earlier collapse of this level changed u's neighbourhood; pick again.
        double c = 0.0;
        u = best_collapse(v, ring, c);
        if (u == kInvalidIndex) continue;
      }
      const VertexEncoding enc = encode_in(cm, v, ring, boundary, true);
      if (enc.kind == EncodingKind::kNone) continue;
      removed.push(v, ring, enc);
      quadrics[u].q += quadrics[v].q;
      quadrics[u].area += quadrics[v].area;
      cm.collapse(v, u);
      stamp[v] = level;
      for (std::uint32_t w : ring) stamp[w] = level;
    }
    if (removed.size() == 0) break;
    h.levels.push_back(sorted_by_vertex(removed));
    if (!snapped && cm.alive_count() <= target_opt) snapshot();
    if (options.progress) options.progress(std::min(1.0, double(n - cm.alive_count()) / double(removable)));
  }
  if (!snapped) snapshot();
  for (std::uint32_t v = 0; v < n; ++v)
    if (cm.alive(v)) h.base.push_back(v);
  if (options.progress) options.progress(1.0);
  return h;
}

EncodedSet encode_mesh(std::span<const Vec3d> positions, std::span<const Tri> triangles) {
  CollapseMesh cm(positions, triangles);
  EncodedSet set;
  std::vector<std::uint32_t> ring;
  for (std::uint32_t v = 0; v < positions.size(); ++v) {
    bool boundary = false;
    VertexEncoding enc;
    if (cm.ring(v, ring, boundary)) enc = encode_in(cm, v, ring, boundary);
    if (enc.kind == EncodingKind::kNone) ring.clear();
    set.push(v, ring, enc);
  }
  return set;
}

double energy(const EncodedSet& set, std::span<const Vec3d> positions, ThreadPool* pool) {
  constexpr std::size_t kChunk = 2048;
  const std::size_t chunks = (set.size() + kChunk - 1) / kChunk;
  std::vector<double> partial(chunks, 0.0);
  run_chunks(pool, set.size(), kChunk, [&](std::size_t b, std::size_t e) {
    double sum = 0.0;
    for (std::size_t k = b; k < e; ++k) {
      const std::uint32_t v = set.vertices[k];
      if (set.kinds[k] == EncodingKind::kNone) continue;
      const std::uint32_t o = set.offsets[k];
      const Vec3d f = decode_vertex_indexed(set.kinds[k], set.weights.data() + o, set.coef[k], set.ring.data() + o,
                                            set.valence(k), positions.data());
      sum += 0.5 * (positions[v] - f).squaredNorm();
    }
    partial[b / kChunk] = sum;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

}  // namespace boneless::solver
