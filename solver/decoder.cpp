// Per-frame decode of the mean-value hierarchy: dissertation chapter 6 ("The mesh is
// reconstructed by first placing the marker vertices at the specified locations ... vertex split
// and optimization ... optimization only once during the reconstruction procedure for an
// intermediate mesh with about 3% of the vertices").
#include "solver/decoder.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/thread_pool.h"
#include "solver/internal/arap.h"

namespace boneless::solver {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Best rigid motion (R, t) taking rest points p to targets q (Kabsch); translation only for
// fewer than three points.
void rigid_fit(const std::vector<Vec3d>& p, const std::vector<Vec3d>& q, Mat3d& r, Vec3d& t) {
  const std::size_t n = p.size();
  Vec3d cp = Vec3d::Zero(), cq = Vec3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    cp += p[k];
    cq += q[k];
  }
  cp /= double(n);
  cq /= double(n);
  r.setIdentity();
  if (n >= 3) {
    Mat3d h = Mat3d::Zero();
    for (std::size_t k = 0; k < n; ++k) h += (p[k] - cp) * (q[k] - cq).transpose();
    Eigen::JacobiSVD<Mat3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3d d = Mat3d::Identity();
    if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
    Mat3d cand = svd.matrixV() * d * svd.matrixU().transpose();
    if (cand.allFinite()) r = cand;
  }
  t = cq - r * cp;
}

}  // namespace

void Decoder::set_soft_misfit(double fraction_of_diagonal) {
  settings_.soft_misfit = std::max(0.0, fraction_of_diagonal);
  if (arap_) arap_->set_robust_misfit(settings_.soft_misfit * rig_->diagonal);
}

Decoder::Decoder(std::shared_ptr<const Rig> rig, DecoderSettings settings)
    : rig_(std::move(rig)), settings_(settings) {
  BONELESS_ASSERT(rig_ != nullptr, "decoder needs a rig");
  if (settings_.threads != 1) pool_ = std::make_unique<ThreadPool>(settings_.threads);
  const Hierarchy& h = rig_->hierarchy;
  if (settings_.energy == ShapeEnergy::kArap) {
    arap_ = std::make_unique<ArapSolver>(arap_graph_from_rings(rig_->welded_positions, h.opt), h.markers, h.vertex_count);
    arap_->set_robust_misfit(std::max(0.0, settings_.soft_misfit) * rig_->diagonal);
    if (arap_full_iterations() > 0) {
      std::vector<std::uint32_t> all(h.vertex_count);
      for (std::uint32_t v = 0; v < h.vertex_count; ++v) all[v] = v;
      arap_full_ = std::make_unique<ArapSolver>(arap_graph_from_triangles(rig_->welded_positions, all, rig_->welded_triangles),
                                                h.markers, h.vertex_count);
    }
  } else {
    gn_ = std::make_unique<GaussNewtonSolver>(h.opt, h.markers, h.vertex_count);
  }
  fixed_.assign(rig_->marker_count(), 1);
  // Free base vertices follow the rigid fit of their nearest markers (rest distance).
  for (std::uint32_t v : h.base) {
    std::vector<std::pair<double, std::uint32_t>> d;
    for (std::uint32_t k = 0; k < h.markers.size(); ++k)
      d.push_back({(rig_->welded_positions[h.markers[k]] - rig_->welded_positions[v]).squaredNorm(), k});
    std::sort(d.begin(), d.end());
    std::vector<std::uint32_t> order;
    for (const auto& e : d) order.push_back(e.second);
    base_nearest_.push_back(std::move(order));
  }
  if (relax_sweeps() > 0 || settings_.full_energy) full_encoding();
  reset();
}

Decoder::~Decoder() = default;

int Decoder::relax_sweeps() const {
  if (settings_.relax_sweeps >= 0) return settings_.relax_sweeps;
  if (arap_full_iterations() > 0) return 0;  // ARAP at full resolution instead of G sweeps
  const double n = std::max(1.0, double(rig_->hierarchy.vertex_count));
  return std::clamp(int(kRelaxBudget / n), 2, kMaxRelaxSweeps);
}

int Decoder::gauss_newton_steps() const {
  if (settings_.gauss_newton.max_iterations >= 0) return settings_.gauss_newton.max_iterations;
  const double n = std::max(1.0, double(rig_->hierarchy.opt.vertices.size()));
  return std::clamp(int(kGaussNewtonBudget / n), 3, 30);
}

int Decoder::arap_iterations() const {
  if (settings_.arap_iterations >= 0) return settings_.arap_iterations;
  const double n = std::max(1.0, double(rig_->hierarchy.opt.vertices.size()));
  return std::clamp(int(kArapBudget / n), 3, 20);
}

int Decoder::arap_full_iterations() const {
  if (settings_.energy != ShapeEnergy::kArap) return 0;
  if (settings_.arap_full_iterations >= 0) return settings_.arap_full_iterations;
  const std::size_t n = rig_->hierarchy.vertex_count;
  if (n > kArapFullMaxVertices) return 0;
  return std::clamp(int(kArapFullBudget / double(std::max<std::size_t>(n, 1))), 2, 16);
}

void Decoder::reset() {
  if (arap_) arap_->reset_rotations(), arap_->set_compliance({});
  if (arap_full_) arap_full_->reset_rotations();
  x_ = rig_->welded_positions;
  last_good_ = x_;
  out_ = rig_->mesh.positions;
  have_previous_ = false;
  report_ = FrameReport{};
}

void Decoder::replay(const EncodedSet& level) {
  const std::size_t n = level.size();
  auto body = [&](std::size_t b, std::size_t e) {
    const Vec3d* pos = x_.data();
    for (std::size_t k = b; k < e; ++k) {
      const std::uint32_t o = level.offsets[k];
      x_[level.vertices[k]] = decode_vertex_indexed(level.kinds[k], level.weights.data() + o, level.coef[k],
                                                    level.ring.data() + o, level.offsets[k + 1] - o, pos);
    }
  };
  run_split(n, body);
}

void Decoder::run_split(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body) {
  // Entries are in vertex order (spatially coherent): thread p always starts on the p-th stretch,
  // so each core keeps writing the positions it already holds (ThreadPool::parallel_for_affine).
  if (pool_ && n >= 512)
    pool_->parallel_for_affine(n, body);
  else
    body(0, n);
}

void Decoder::fall_back(const std::string& reason) {
  x_ = last_good_;
  const auto& map = rig_->file_to_welded;
  out_.resize(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) out_[i] = x_[map[i]].cast<float>();
  report_.fell_back = true;
  report_.reason = reason;
}

bool Decoder::optimise_arap(const Mat3d& dr, const Vec3d& dt, std::span<const Vec3d> goal) {
  // Start from the coarse replay, or from the previous pose moved by the change of the markers'
  // rigid fit, whichever has the lower ARAP energy (the rotations carried along with it).
  const Hierarchy& h = rig_->hierarchy;
  const double norm = 1.0 / (rig_->diagonal * rig_->diagonal);
  report_.energy_opt_initial = energy(h.opt, x_, pool_.get()) * norm;
  if (settings_.warm_start && have_previous_) {
    trial_.resize(x_.size());
    for (std::uint32_t v : h.opt.vertices) trial_[v] = dr * last_good_[v] + dt;
    for (std::size_t k = 0, j = 0; k < fixed_.size(); ++k)
      if (fixed_[k]) trial_[h.markers[k]] = goal[j++];
    const double e_warm = arap_->energy(trial_, pool_.get());
    const std::vector<Eigen::Quaterniond> warm(arap_->rotations().begin(), arap_->rotations().end());
    const double e_cold = arap_->energy(x_, pool_.get());
    if (std::isfinite(e_warm) && e_warm < e_cold) {
      for (std::uint32_t v : h.opt.vertices) x_[v] = trial_[v];
      arap_->set_rotations(warm);
      report_.warm_started = true;
    }
  }
  const ArapStats st = arap_->solve(x_, fixed_, arap_iterations(), pool_.get());
  if (!st.finite) return false;
  report_.iterations = st.iterations;
  report_.energy_opt = energy(h.opt, x_, pool_.get()) * norm;
  report_.marker_miss.assign(fixed_.size(), 0.0f);
  for (std::size_t k = 0, j = 0; k < fixed_.size(); ++k) {
    if (!fixed_[k]) continue;
    report_.marker_miss[k] = float((x_[h.markers[k]] - goal[j++]).norm());
    if (arap_->compliance()[k] > 0) ++report_.markers_soft;
  }
  return true;
}

const EncodedSet& Decoder::full_encoding() {
  if (!full_) {
    full_ = std::make_unique<EncodedSet>(encode_mesh(rig_->welded_positions, rig_->welded_triangles));
    // Vertices whose encoding amplifies ring motion (high above a thin ring) relax less, so the
    // sweeps cannot amplify noise in the targets.
    const EncodedSet& f = *full_;
    relax_weight_.assign(f.size(), 0.0f);
    auto body = [&](std::size_t b, std::size_t e) {
      std::vector<Vec3d> ring;
      for (std::size_t k = b; k < e; ++k) {
        if (f.kinds[k] == EncodingKind::kNone) continue;
        ring.clear();
        for (std::uint32_t o = f.offsets[k]; o < f.offsets[k + 1]; ++o) ring.push_back(rig_->welded_positions[f.ring[o]]);
        const double s = encoding_sensitivity(
            f.kinds[k], std::span<const float>(f.weights.data() + f.offsets[k], f.valence(k)), f.coef[k], ring);
        relax_weight_[k] = float(1.0 / std::max(1.0, s * s));
      }
    };
    if (pool_)
      pool_->parallel_for(f.size(), 4096, body);
    else
      body(0, f.size());
    // Colours for Gauss-Seidel: a greedy colouring of the full mesh in vertex order, so no two
    // vertices of one colour are neighbours and a colour relaxes in place, in parallel and
    // deterministically. 6 or 7 colours on our meshes, so a sweep costs that many dispatches
    // (colouring by hierarchy level, which is also valid, gave 31 at 100K, most of them small:
    // on 2 threads the barriers cost more than the arithmetic, and a descheduled worker stalls
    // each one). Markers are
    // coloured too: a freed marker relaxes. Each colour keeps its own compact copy of the
    // encodings so a sweep streams through memory.
    std::vector<std::vector<std::uint32_t>> groups;
    {
      // Neighbours both ways: a ring that lists u for v while u's ring lacks v (open or odd
      // rings) must still keep u and v apart, since relaxing v reads u.
      const std::size_t n = f.size();
      std::vector<std::uint32_t> start(n + 1, 0), adj;
      for (std::size_t v = 0; v < n; ++v)
        for (std::uint32_t o = f.offsets[v]; o < f.offsets[v + 1]; ++o) ++start[v + 1], ++start[f.ring[o] + 1];
      for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
      adj.resize(start[n]);
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t v = 0; v < n; ++v)
        for (std::uint32_t o = f.offsets[v]; o < f.offsets[v + 1]; ++o)
          adj[fill[v]++] = f.ring[o], adj[fill[f.ring[o]]++] = std::uint32_t(v);
      constexpr std::uint8_t kUncoloured = 0xff;
      std::vector<std::uint8_t> colour(n, kUncoloured);
      for (std::size_t v = 0; v < n; ++v) {
        std::uint64_t used = 0;
        for (std::uint32_t o = start[v]; o < start[v + 1]; ++o)
          if (colour[adj[o]] != kUncoloured) used |= std::uint64_t(1) << colour[adj[o]];
        std::uint8_t c = 0;
        while (used & (std::uint64_t(1) << c)) ++c;
        BONELESS_ASSERT(c < 64, "relaxation colouring: more than 63 neighbours");
        colour[v] = c;
        if (groups.size() <= c) groups.resize(std::size_t(c) + 1);
        groups[c].push_back(std::uint32_t(v));
      }
    }
    relax_sets_.clear();
    for (const std::vector<std::uint32_t>& group : groups) {  // each in vertex order
      RelaxSet rs;
      for (std::uint32_t v : group) {
        if (f.kinds[v] == EncodingKind::kNone) continue;
        const VertexEncoding enc{f.kinds[v],
                                 std::vector<float>(f.weights.begin() + f.offsets[v], f.weights.begin() + f.offsets[v + 1]),
                                 f.coef[v]};
        rs.set.push(v, std::span<const std::uint32_t>(f.ring.data() + f.offsets[v], f.valence(v)), enc);
        rs.weight.push_back(relax_weight_[v]);
      }
      relax_sets_.push_back(std::move(rs));
    }
    build_marker_neighbourhoods();
  }
  return *full_;
}

void Decoder::relax(int sweeps) {
  full_encoding();
  const double omega = settings_.relax_damping;
  for (int s = 0; s < sweeps; ++s) {
    for (std::size_t g = 0; g < relax_sets_.size(); ++g) {
      const EncodedSet& set = relax_sets_[g].set;
      const std::vector<float>& weight = relax_sets_[g].weight;
      // In place: a colour never reads its own vertices.
      auto body = [&](std::size_t b, std::size_t e) {
        Vec3d* pos = x_.data();
        for (std::size_t k = b; k < e; ++k) {
          const std::uint32_t v = set.vertices[k];
          if (vertex_fixed_[v]) continue;
          const std::uint32_t o = set.offsets[k];
          const Vec3d f = decode_vertex_indexed(set.kinds[k], set.weights.data() + o, set.coef[k], set.ring.data() + o,
                                                set.offsets[k + 1] - o, pos);
          pos[v] += (omega * double(weight[k])) * (f - pos[v]);
        }
      };
      run_split(set.size(), body);
    }
    attach_marker_neighbourhoods();
  }
}

void Decoder::build_marker_neighbourhoods() {
  // For each marker, the vertices closer to it (at rest) than the nearest other marker, reached
  // through the mesh, weighted 1 - d / (that distance): the correction fades out where another
  // marker pins its own neighbourhood, so it scales with the marker density (a 290-vertex fox
  // and a 100K scan alike). Stored by vertex, so a sweep's update runs in parallel.
  const EncodedSet& f = *full_;
  const Hierarchy& h = rig_->hierarchy;
  const std::vector<Vec3d>& rest = rig_->welded_positions;
  std::vector<std::vector<std::pair<std::uint32_t, float>>> by_vertex(f.size());
  std::vector<std::uint8_t> seen(f.size(), 0);
  for (std::uint32_t k = 0; k < h.markers.size(); ++k) {
    const std::uint32_t m = h.markers[k];
    double reach = std::numeric_limits<double>::max();
    for (const std::uint32_t o : h.markers)
      if (o != m) reach = std::min(reach, (rest[o] - rest[m]).norm());
    if (reach == std::numeric_limits<double>::max()) continue;  // a single marker
    std::vector<std::uint32_t> front{m}, visited{m};
    seen[m] = 1;
    while (!front.empty()) {
      std::vector<std::uint32_t> next;
      for (const std::uint32_t v : front)
        for (std::uint32_t o = f.offsets[v]; o < f.offsets[v + 1]; ++o) {
          const std::uint32_t u = f.ring[o];
          if (seen[u]) continue;
          seen[u] = 1;
          visited.push_back(u);
          const double d = (rest[u] - rest[m]).norm();
          if (d >= reach) continue;
          // Linear in the distance: smoothstep, (1-t)^2 and 1-t^2 measured no better on
          // CesiumMan, Fox and the camel.
          by_vertex[u].push_back({k, float(1.0 - d / reach)});
          next.push_back(u);
        }
      front.swap(next);
    }
    for (const std::uint32_t v : visited) seen[v] = 0;
  }
  attach_vertices_.clear();
  attach_offsets_.assign(1, 0);
  attach_.clear();
  for (std::uint32_t v = 0; v < by_vertex.size(); ++v) {
    if (by_vertex[v].empty()) continue;
    attach_vertices_.push_back(v);
    attach_.insert(attach_.end(), by_vertex[v].begin(), by_vertex[v].end());
    attach_offsets_.push_back(std::uint32_t(attach_.size()));
  }
  marker_residual_.assign(h.markers.size(), Vec3d::Zero());
}

void Decoder::attach_marker_neighbourhoods() {
  // A sweep zeroes each free vertex's own residual but never sees a held marker's, so the
  // marker's ring drifts off it (a spike or fin at the marker; G then sits mostly in the
  // markers' own terms). Each held marker's residual e = v_m - F_m is moved onto its
  // neighbourhood: its ring moves by nearly e (F_m follows a translation of the ring, so e
  // nearly vanishes) and farther vertices by less. All residuals are taken before any vertex
  // moves, so the update is parallel and deterministic.
  const EncodedSet& f = *full_;
  const Hierarchy& h = rig_->hierarchy;
  for (std::size_t k = 0; k < h.markers.size(); ++k) {
    const std::uint32_t m = h.markers[k];
    marker_residual_[k].setZero();
    if (!fixed_[k] || f.kinds[m] == EncodingKind::kNone) continue;
    const std::uint32_t o = f.offsets[m];
    marker_residual_[k] = x_[m] - decode_vertex_indexed(f.kinds[m], f.weights.data() + o, f.coef[m],
                                                        f.ring.data() + o, f.valence(m), x_.data());
  }
  run_split(attach_vertices_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const std::uint32_t v = attach_vertices_[i];
      if (vertex_fixed_[v]) continue;
      Vec3d d = Vec3d::Zero();
      for (std::uint32_t j = attach_offsets_[i]; j < attach_offsets_[i + 1]; ++j)
        d += double(attach_[j].second) * marker_residual_[attach_[j].first];
      x_[v] += d;
    }
  });
}

double Decoder::full_energy(std::span<const Vec3d> welded) {
  full_encoding();
  return energy(*full_, welded, pool_.get()) / (rig_->diagonal * rig_->diagonal);
}

const FrameReport& Decoder::decode(std::span<const Vec3f> targets, std::span<const std::uint8_t> valid) {
  const auto t_start = Clock::now();
  report_ = FrameReport{};
  try {
    const Rig& rig = *rig_;
    const Hierarchy& h = rig.hierarchy;
    const std::size_t nm = rig.marker_count();
    if (targets.size() != nm || (!valid.empty() && valid.size() != nm)) {
      fall_back("expected " + std::to_string(nm) + " marker targets");
      report_.ms_total = ms_since(t_start);
      return report_;
    }
    const double limit = 1e6 * rig.diagonal + 1e6;
    std::vector<Vec3d> rest, goal;
    for (std::size_t k = 0; k < nm; ++k) {
      const Vec3d q = targets[k].cast<double>();
      fixed_[k] = (valid.empty() || valid[k]) && q.allFinite() && q.cwiseAbs().maxCoeff() < limit;
      if (fixed_[k]) {
        rest.push_back(rig.welded_positions[h.markers[k]]);
        goal.push_back(q);
        ++report_.markers_fixed;
      } else {
        ++report_.markers_free;
      }
    }
    if (report_.markers_fixed == 0) {
      fall_back("no valid marker in this frame");
      report_.ms_total = ms_since(t_start);
      return report_;
    }
    // Base: markers at their targets, everything else rigidly with the markers.
    Mat3d r;
    Vec3d t;
    rigid_fit(rest, goal, r, t);
    {
      constexpr std::size_t kLocalMarkers = 4;
      std::vector<Vec3d> lp, lq;
      for (std::size_t b = 0; b < h.base.size(); ++b) {
        const std::uint32_t v = h.base[b];
        lp.clear();
        lq.clear();
        for (std::uint32_t k : base_nearest_[b]) {
          if (!fixed_[k]) continue;
          lp.push_back(rig.welded_positions[h.markers[k]]);
          lq.push_back(targets[k].cast<double>());
          if (lp.size() == kLocalMarkers) break;
        }
        Mat3d lr;
        Vec3d lt;
        rigid_fit(lp, lq, lr, lt);
        x_[v] = lr * rig.welded_positions[v] + lt;
      }
    }
    for (std::size_t k = 0, j = 0; k < nm; ++k)
      if (fixed_[k]) x_[h.markers[k]] = goal[j++];
    report_.ms_place = ms_since(t_start);

    auto t_stage = Clock::now();
    for (std::size_t l = h.levels.size(); l-- > h.opt_level;) replay(h.levels[l]);
    report_.ms_coarse = ms_since(t_stage);

    t_stage = Clock::now();
    const double norm = 1.0 / (rig.diagonal * rig.diagonal);
    const Mat3d dr = r * prev_r_.transpose();
    const Vec3d dt = t - dr * prev_t_;
    if (arap_) {
      // Rotations: last frame's moved by the frame's rigid change, or on a first frame the
      // markers' rigid fit (so a rigid motion is exact from the first frame).
      if (have_previous_) {
        arap_->rotate_rotations(dr);
        if (arap_full_) arap_full_->rotate_rotations(dr);
      } else {
        arap_->reset_rotations(r);
        if (arap_full_) arap_full_->reset_rotations(r);
      }
      if (!optimise_arap(dr, dt, goal)) {
        report_.ms_optimise = ms_since(t_stage);
        fall_back("ARAP produced a non-finite value");
        report_.ms_total = ms_since(t_start);
        return report_;
      }
      report_.ms_optimise = ms_since(t_stage);
    } else {
      double g_start = gn_->energy(x_, pool_.get());
      if (settings_.warm_start && have_previous_) {
        trial_.resize(x_.size());  // the optimisation level's energy reads its own vertices only
        // The previous pose, moved by the change of the markers' rigid fit since then.
        for (std::uint32_t v : h.opt.vertices) trial_[v] = dr * last_good_[v] + dt;
        for (std::size_t k = 0, j = 0; k < nm; ++k)
          if (fixed_[k]) trial_[h.markers[k]] = goal[j++];
        const double g_warm = gn_->energy(trial_, pool_.get());
        if (std::isfinite(g_warm) && g_warm < g_start) {
          for (std::uint32_t v : h.opt.vertices) x_[v] = trial_[v];
          g_start = g_warm;
          report_.warm_started = true;
        }
      }
      GaussNewtonOptions gopt = settings_.gauss_newton;
      gopt.initial_energy = g_start;
      gopt.max_iterations = gauss_newton_steps();
      gopt.absolute_tolerance = std::max(gopt.absolute_tolerance, 1e-14 / norm);
      const GaussNewtonStats stats = gn_->solve(x_, fixed_, gopt, pool_.get());
      report_.energy_opt_initial = stats.initial_energy * norm;
      report_.energy_opt = stats.final_energy * norm;
      report_.iterations = stats.iterations;
      report_.line_search_steps = stats.line_search_steps;
      report_.ms_optimise = ms_since(t_stage);
      if (!stats.finite) {
        fall_back("Gauss-Newton produced a non-finite value");
        report_.ms_total = ms_since(t_start);
        return report_;
      }
    }

    t_stage = Clock::now();
    for (std::size_t l = h.opt_level; l-- > 0;) replay(h.levels[l]);
    if (arap_full_) {
      const ArapStats st = arap_full_->solve(x_, fixed_, arap_full_iterations(), pool_.get());
      if (!st.finite) {
        fall_back("ARAP produced a non-finite value");
        report_.ms_total = ms_since(t_start);
        return report_;
      }
      report_.full_iterations = st.iterations;
      // A held marker sits on its target exactly, as with the G decode (the constrained solve
      // leaves round-off of 1e-12 there); one that gave way (soft) stays where the solve put it.
      for (std::size_t k = 0, j = 0; k < nm; ++k) {
        if (!fixed_[k]) continue;
        const Vec3d& g = goal[j++];
        if (arap_ && arap_->compliance()[k] == 0) x_[h.markers[k]] = g;
      }
    }
    if (relax_sweeps() > 0) {
      vertex_fixed_.assign(h.vertex_count, 0);
      for (std::size_t k = 0; k < nm; ++k) vertex_fixed_[h.markers[k]] = fixed_[k];
      relax(relax_sweeps());
    }
    std::atomic<bool> finite{true};
    run_split(x_.size(), [&](std::size_t b, std::size_t e) {
      bool ok = true;
      for (std::size_t v = b; v < e; ++v) ok &= x_[v].allFinite() && x_[v].cwiseAbs().maxCoeff() < 1e30;
      if (!ok) finite = false;
    });
    report_.ms_fine = ms_since(t_stage);
    if (!finite) {
      fall_back("decode produced a non-finite position");
      report_.ms_total = ms_since(t_start);
      return report_;
    }
    if (settings_.full_energy) {
      t_stage = Clock::now();
      report_.energy = full_energy(x_);
      report_.ms_energy = ms_since(t_stage);
    }
    const auto& map = rig.file_to_welded;
    out_.resize(map.size());
    run_split(map.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) out_[i] = x_[map[i]].cast<float>();
    });
    // Every vertex of x_ is rewritten next frame (base, then the levels), so the pose moves to
    // last_good_ by a swap instead of a 100K-vertex copy.
    std::swap(x_, last_good_);
    have_previous_ = true;
    prev_r_ = r;
    prev_t_ = t;
  } catch (const std::exception& e) {
    fall_back(std::string("solver error: ") + e.what());
  } catch (...) {
    fall_back("solver error");
  }
  report_.ms_total = ms_since(t_start);
  return report_;
}

}  // namespace boneless::solver
