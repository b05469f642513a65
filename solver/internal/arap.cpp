// As-rigid-as-possible local-global solve (Sorkine & Alexa 2007) for the hierarchy's levels
// (issue 15; Manson & Schaefer 2011 for the coarse-to-fine use; Muller et al. 2016 for the
// rotation extraction). See arap.h.
#include "solver/internal/arap.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "core/error.h"
#include "core/thread_pool.h"
#include "solver/internal/run_chunks.h"

namespace boneless::solver {
namespace {


double cotangent(const Vec3d& a, const Vec3d& b, const Vec3d& c) {  // angle at a
  const Vec3d u = b - a, v = c - a;
  const double s = u.cross(v).norm();
  if (!(s > 1e-300)) return 0.0;
  return u.dot(v) / s;
}

using EdgeMap = std::map<std::pair<std::uint32_t, std::uint32_t>, double>;

// Builds the graph from triangles (local ids, each once) and extra spoke edges (local pairs).
ArapGraph make_graph(std::span<const Vec3d> rest, std::vector<std::uint32_t> vertices, std::vector<Tri> tris,
                     const EdgeMap& spokes, double min_weight) {
  ArapGraph g;
  g.vertices = std::move(vertices);
  const std::size_t n = g.vertices.size();
  for (std::uint32_t v : g.vertices) g.rest.push_back(rest[v]);
  EdgeMap lap;
  for (const Tri& t : tris) {
    const Vec3d& a = g.rest[t[0]];
    const Vec3d& b = g.rest[t[1]];
    const Vec3d& c = g.rest[t[2]];
    if (!((b - a).cross(c - a).norm() > 0.0)) continue;
    std::array<double, 3> w{};
    for (int k = 0; k < 3; ++k) {
      const Vec3d& p = g.rest[t[k]];
      const Vec3d& q = g.rest[t[(k + 1) % 3]];
      const Vec3d& r = g.rest[t[(k + 2) % 3]];
      w[std::size_t(k)] = std::clamp(0.5 * cotangent(p, q, r), min_weight, kArapMaxWeight);
      const std::uint32_t i = t[(k + 1) % 3], j = t[(k + 2) % 3];
      lap[{std::min(i, j), std::max(i, j)}] += w[std::size_t(k)];
    }
    g.triangles.push_back(t);
    g.triangle_weights.push_back(w);
  }
  EdgeMap spoke;
  for (const auto& [key, w] : spokes)
    if (!lap.count(key)) spoke[key] = w;
  std::vector<std::vector<std::tuple<std::uint32_t, double, double>>> rows(n);
  auto add = [&](const EdgeMap& m, bool is_spoke) {
    for (const auto& [key, w] : m) {
      rows[key.first].push_back({key.second, w, is_spoke ? w : 0.0});
      rows[key.second].push_back({key.first, w, is_spoke ? w : 0.0});
    }
  };
  add(lap, false);
  add(spoke, true);
  for (std::size_t i = 0; i < n; ++i) {
    std::sort(rows[i].begin(), rows[i].end());
    for (const auto& [j, w, sw] : rows[i]) {
      g.neighbours.push_back(j);
      g.weights.push_back(w);
      g.spoke_weights.push_back(sw);
    }
    g.offsets.push_back(std::uint32_t(g.neighbours.size()));
  }
  std::vector<std::uint32_t> count(n + 1, 0);
  for (const Tri& t : g.triangles)
    for (std::uint32_t v : t) ++count[v + 1];
  for (std::size_t i = 0; i < n; ++i) count[i + 1] += count[i];
  g.vt_offsets = count;
  g.vt_triangles.resize(count[n]);
  for (std::uint32_t f = 0; f < g.triangles.size(); ++f)
    for (std::uint32_t v : g.triangles[f]) g.vt_triangles[count[v]++] = f;
  return g;
}

}  // namespace

ArapGraph arap_graph_from_triangles(std::span<const Vec3d> rest, std::span<const std::uint32_t> vertices,
                                    std::span<const Tri> triangles, double min_weight) {
  std::vector<std::uint32_t> local(rest.size(), kInvalidIndex);
  for (std::uint32_t k = 0; k < vertices.size(); ++k) local[vertices[k]] = k;
  std::vector<Tri> tris;
  for (const Tri& t : triangles) {
    BONELESS_ASSERT(local[t[0]] != kInvalidIndex && local[t[1]] != kInvalidIndex && local[t[2]] != kInvalidIndex,
                    "triangle corner outside the ARAP vertices");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    tris.push_back({local[t[0]], local[t[1]], local[t[2]]});
  }
  return make_graph(rest, std::vector<std::uint32_t>(vertices.begin(), vertices.end()), std::move(tris), {}, min_weight);
}

ArapGraph arap_graph_from_rings(std::span<const Vec3d> rest, const EncodedSet& set, double min_weight) {
  std::vector<std::uint32_t> local(rest.size(), kInvalidIndex);
  for (std::uint32_t k = 0; k < set.size(); ++k) local[set.vertices[k]] = k;
  std::vector<Tri> tris;
  EdgeMap spokes;
  for (std::uint32_t k = 0; k < set.size(); ++k) {
    const std::uint32_t m = set.valence(k);
    const std::uint32_t* ring = set.ring.data() + set.offsets[k];
    for (std::uint32_t j = 0; j < m; ++j)
      BONELESS_ASSERT(local[ring[j]] != kInvalidIndex, "ring vertex outside the ARAP vertices");
    if (set.kinds[k] == EncodingKind::kNone) {
      for (std::uint32_t j = 0; j < m; ++j)
        if (local[ring[j]] != k) spokes[{std::min(k, local[ring[j]]), std::max(k, local[ring[j]])}] = 1.0;
      continue;
    }
    // Each triangle of the level is in the fans of its corners: kept once, from the corner
    // with the smallest id among those whose fan has it (in that fan's orientation).
    const std::uint32_t fans = set.kinds[k] == EncodingKind::kInterior ? m : m - 1;
    for (std::uint32_t j = 0; j < fans; ++j) {
      const std::uint32_t a = local[ring[j]], b = local[ring[(j + 1) % m]];
      if (a == b || a == k || b == k) continue;
      tris.push_back({k, a, b});
    }
  }
  // Deduplicate by the sorted corner triple, keeping the first (smallest first corner).
  std::vector<std::pair<Tri, std::uint32_t>> keyed;
  for (std::uint32_t f = 0; f < tris.size(); ++f) {
    Tri key = tris[f];
    std::sort(key.begin(), key.end());
    keyed.push_back({key, f});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Tri> unique;
  for (std::size_t i = 0; i < keyed.size(); ++i)
    if (i == 0 || keyed[i].first != keyed[i - 1].first) unique.push_back(tris[keyed[i].second]);
  return make_graph(rest, std::vector<std::uint32_t>(set.vertices.begin(), set.vertices.end()), std::move(unique), spokes,
                    min_weight);
}

ArapGraph clamp_arap_graph(const ArapGraph& g) {
  EdgeMap spokes;
  for (std::uint32_t i = 0; i < g.size(); ++i)
    for (std::uint32_t o = g.offsets[i]; o < g.offsets[i + 1]; ++o)
      if (g.spoke_weights[o] != 0.0 && i < g.neighbours[o]) spokes[{i, g.neighbours[o]}] = g.spoke_weights[o];
  std::vector<Vec3d> rest(g.rest);
  std::vector<std::uint32_t> ids(g.size());
  for (std::uint32_t i = 0; i < ids.size(); ++i) ids[i] = i;
  ArapGraph c = make_graph(rest, ids, g.triangles, spokes, kArapMinWeight);
  c.vertices = g.vertices;
  return c;
}

void extract_rotation(const Mat3d& a, Eigen::Quaterniond& q, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    const Mat3d r = q.toRotationMatrix();
    const Vec3d omega_num = r.col(0).cross(a.col(0)) + r.col(1).cross(a.col(1)) + r.col(2).cross(a.col(2));
    const double den = std::abs(r.col(0).dot(a.col(0)) + r.col(1).dot(a.col(1)) + r.col(2).dot(a.col(2))) + 1e-300;
    const Vec3d omega = omega_num / den;
    const double w = omega.norm();
    if (!(w > 1e-12) || !std::isfinite(w)) break;
    q = Eigen::Quaterniond(Eigen::AngleAxisd(w, omega / w)) * q;
    q.normalize();
  }
}

ArapSolver::ArapSolver(ArapGraph graph, std::span<const std::uint32_t> markers, std::size_t vertex_count)
    : g_(std::move(graph)), n_(g_.size()) {
  std::vector<std::uint32_t> local(vertex_count, kInvalidIndex);
  for (std::uint32_t k = 0; k < n_; ++k) local[g_.vertices[k]] = k;
  for (std::uint32_t m : markers) {
    BONELESS_ASSERT(m < vertex_count && local[m] != kInvalidIndex, "marker is not an ARAP vertex");
    marker_local_.push_back(local[m]);
  }
  for (int attempt = 0; attempt < 2; ++attempt) {
    // K = L + eps I.
    double mean_diag = 0;
    for (double w : g_.weights) mean_diag += std::abs(w);
    mean_diag = n_ ? mean_diag / double(n_) : 1.0;
    eps_ = 1e-6 * std::max(mean_diag, 1e-12);
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(g_.neighbours.size() + n_);
    for (std::uint32_t i = 0; i < n_; ++i) {
      double d = eps_;
      for (std::uint32_t o = g_.offsets[i]; o < g_.offsets[i + 1]; ++o) {
        trip.emplace_back(int(i), int(g_.neighbours[o]), -g_.weights[o]);
        d += g_.weights[o];
      }
      trip.emplace_back(int(i), int(i), d);
    }
    Eigen::SparseMatrix<double> k{Eigen::Index(n_), Eigen::Index(n_)};
    k.setFromTriplets(trip.begin(), trip.end());
    k_.compute(k);
    const bool definite = k_.info() == Eigen::Success && (n_ == 0 || k_.vectorD().minCoeff() > 0.0);
    if (definite) break;
    BONELESS_ASSERT(attempt == 0, "ARAP system factorisation failed");
    g_ = clamp_arap_graph(g_);
    clamped_ = true;
  }
  const std::size_t nm = marker_local_.size();
  kinv_e_.resize(Eigen::Index(n_), Eigen::Index(nm));
  Eigen::VectorXd e = Eigen::VectorXd::Zero(Eigen::Index(n_));
  for (std::size_t j = 0; j < nm; ++j) {
    e.setZero();
    e[marker_local_[j]] = 1.0;
    kinv_e_.col(Eigen::Index(j)) = k_.solve(e);
  }
  schur_.resize(Eigen::Index(nm), Eigen::Index(nm));
  for (std::size_t i = 0; i < nm; ++i)
    for (std::size_t j = 0; j < nm; ++j) schur_(Eigen::Index(i), Eigen::Index(j)) = kinv_e_(marker_local_[i], Eigen::Index(j));
  schur_ = 0.5 * (schur_ + schur_.transpose()).eval();
  force_.assign(nm, Vec3d::Zero());
  compliance_.assign(nm, 0.0);
  for (std::uint32_t m : marker_local_) {
    double d = 0;
    for (std::uint32_t o = g_.offsets[m]; o < g_.offsets[m + 1]; ++o) d += g_.weights[o];
    marker_diag_.push_back(std::max(d, 1e-12));
  }
  reset_rotations();
  x_.resize(Eigen::Index(n_), 3);
  b_.resize(Eigen::Index(n_), 3);
}

ArapSolver::~ArapSolver() = default;

void ArapSolver::reset_rotations(const Mat3d& r) {
  cold_ = true;
  const Eigen::Quaterniond q = Eigen::Quaterniond(r).normalized();
  rot_.assign(n_, q);
  rmat_.assign(n_, q.toRotationMatrix());
}

void ArapSolver::set_rotations(std::span<const Eigen::Quaterniond> rotations) {
  BONELESS_ASSERT(rotations.size() == n_, "one rotation per vertex");
  rot_.assign(rotations.begin(), rotations.end());
  for (std::size_t i = 0; i < n_; ++i) rmat_[i] = rot_[i].toRotationMatrix();
}

void ArapSolver::rotate_rotations(const Mat3d& r) {
  const Eigen::Quaterniond qr(r);
  for (std::size_t i = 0; i < n_; ++i) {
    rot_[i] = (qr * rot_[i]).normalized();
    rmat_[i] = rot_[i].toRotationMatrix();
  }
}

void ArapSolver::fit_rotations(ThreadPool* pool, int iterations) {
  run_chunks(pool, n_, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Mat3d s = Mat3d::Zero();
      const Vec3d xi = x_.row(Eigen::Index(i)).transpose();
      for (std::uint32_t o = g_.offsets[i]; o < g_.offsets[i + 1]; ++o) {
        if (g_.spoke_weights[o] == 0.0) continue;
        const std::uint32_t j = g_.neighbours[o];
        s += g_.spoke_weights[o] * (xi - x_.row(j).transpose()) * (g_.rest[i] - g_.rest[j]).transpose();
      }
      for (std::uint32_t o = g_.vt_offsets[i]; o < g_.vt_offsets[i + 1]; ++o) {
        const std::uint32_t f = g_.vt_triangles[o];
        const Tri& t = g_.triangles[f];
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t p = t[std::size_t((k + 1) % 3)], q = t[std::size_t((k + 2) % 3)];
          s += g_.triangle_weights[f][std::size_t(k)] * (x_.row(p) - x_.row(q)).transpose() *
               (g_.rest[p] - g_.rest[q]).transpose();
        }
      }
      extract_rotation(s, rot_[i], iterations);
      rmat_[i] = rot_[i].toRotationMatrix();
    }
  });
}

void ArapSolver::mean_rotations(ThreadPool* pool) {
  tri_rot_.resize(g_.triangles.size());
  run_chunks(pool, g_.triangles.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t f = b; f < e; ++f) {
      const Tri& t = g_.triangles[f];
      tri_rot_[f] = (rmat_[t[0]] + rmat_[t[1]] + rmat_[t[2]]) * (1.0 / 3.0);
    }
  });
}

double ArapSolver::local_energy(ThreadPool* pool) const {
  // Deterministic: per-chunk partial sums added in chunk order. Spokes by vertex, then the
  // triangles' cells.
  const std::size_t nv = (n_ + kChunk - 1) / kChunk, nt = (g_.triangles.size() + kChunk - 1) / kChunk;
  std::vector<double> part(nv + nt, 0.0);
  run_chunks(pool, n_, [&](std::size_t b, std::size_t e) {
    double sum = 0;
    for (std::size_t i = b; i < e; ++i) {
      const Vec3d xi = x_.row(Eigen::Index(i)).transpose();
      for (std::uint32_t o = g_.offsets[i]; o < g_.offsets[i + 1]; ++o) {
        if (g_.spoke_weights[o] == 0.0) continue;
        const std::uint32_t j = g_.neighbours[o];
        const Vec3d d = xi - x_.row(j).transpose() - rmat_[i] * (g_.rest[i] - g_.rest[j]);
        sum += g_.spoke_weights[o] * d.squaredNorm();
      }
    }
    part[b / kChunk] = sum;
  });
  run_chunks(pool, g_.triangles.size(), [&](std::size_t b, std::size_t e) {
    double sum = 0;
    for (std::size_t f = b; f < e; ++f) {
      const Tri& t = g_.triangles[f];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t p = t[std::size_t((k + 1) % 3)], q = t[std::size_t((k + 2) % 3)];
        const Vec3d d = (x_.row(p) - x_.row(q)).transpose();
        const Vec3d r = g_.rest[p] - g_.rest[q];
        double cell = 0;
        for (std::uint32_t i : t) cell += (d - rmat_[i] * r).squaredNorm();
        sum += g_.triangle_weights[f][std::size_t(k)] * cell * (2.0 / 3.0);  // both half-edge directions
      }
    }
    part[nv + b / kChunk] = sum;
  });
  double total = 0;
  for (double p : part) total += p;
  return 0.5 * total;
}

double ArapSolver::energy(std::span<const Vec3d> positions, ThreadPool* pool) {
  for (std::size_t i = 0; i < n_; ++i) x_.row(Eigen::Index(i)) = positions[g_.vertices[i]].transpose();
  fit_rotations(pool, cold_ ? 12 : 4);
  cold_ = false;
  return local_energy(pool);
}

void ArapSolver::set_compliance(std::span<const double> compliance) {
  for (std::size_t k = 0; k < compliance_.size(); ++k)
    compliance_[k] = k < compliance.size() && compliance[k] > 0 && std::isfinite(compliance[k]) ? compliance[k] : 0.0;
}

void ArapSolver::refit_compliance() {
  // One marker on a spring of stiffness D (its row's weight sum) toward where its neighbours
  // put it: held with compliance c, its force is f = mu / (1/D + c) for a misfit mu, so
  // mu = |f| (1/D + c); capping the force at D tau gives c = (mu / tau - 1) / D.
  for (std::uint32_t k : held_) {
    const double d = marker_diag_[k];
    const double mu = force_[k].norm() * (1.0 / d + compliance_[k]);
    compliance_[k] = mu > tau_ ? (mu / tau_ - 1.0) / d : 0.0;
  }
}

void ArapSolver::prepare_constraints(std::span<const std::uint8_t> marker_fixed) {
  const std::size_t nm = marker_local_.size();
  const std::vector<double>& c = compliance_;
  std::vector<std::uint8_t> key(marker_fixed.begin(), marker_fixed.end());
  if (key == held_key_ && c == compliance_key_ && !held_.empty()) return;
  held_key_ = key;
  compliance_key_ = c;
  held_.clear();
  for (std::uint32_t k = 0; k < nm; ++k)
    if (marker_fixed[k]) held_.push_back(k);
  const std::size_t nh = held_.size();
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(Eigen::Index(nh), Eigen::Index(nh));
  for (std::size_t i = 0; i < nh; ++i) {
    for (std::size_t j = 0; j < nh; ++j) s(Eigen::Index(i), Eigen::Index(j)) = schur_(held_[i], held_[j]);
    s(Eigen::Index(i), Eigen::Index(i)) += c[held_[i]];
  }
  c_.compute(s);
}

ArapStats ArapSolver::solve(std::span<Vec3d> positions, std::span<const std::uint8_t> marker_fixed, int iterations,
                            ThreadPool* pool, bool energies) {
  ArapStats st;
  const std::size_t nm = marker_local_.size();
  BONELESS_ASSERT(marker_fixed.size() == nm, "one fixed flag per marker");
  for (std::size_t i = 0; i < n_; ++i) x_.row(Eigen::Index(i)) = positions[g_.vertices[i]].transpose();
  prepare_constraints(marker_fixed);
  const std::size_t nh = held_.size();
  Eigen::MatrixX3d q = Eigen::MatrixX3d::Zero(Eigen::Index(nh), 3);
  for (std::size_t i = 0; i < nh; ++i) q.row(Eigen::Index(i)) = x_.row(marker_local_[held_[i]]);
  std::fill(force_.begin(), force_.end(), Vec3d::Zero());
  // Rotations fitted to the start; a cold rotation state (identity) needs more extraction steps,
  // a warm one (last frame's, moved by the caller) a couple.
  fit_rotations(pool, cold_ ? 12 : 2);
  cold_ = false;
  if (energies) st.initial_energy = local_energy(pool);
  for (int it = 0; it < iterations; ++it) {
    mean_rotations(pool);
    run_chunks(pool, n_, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        Vec3d r = eps_ * x_.row(Eigen::Index(i)).transpose();
        for (std::uint32_t o = g_.offsets[i]; o < g_.offsets[i + 1]; ++o) {
          if (g_.spoke_weights[o] == 0.0) continue;
          const std::uint32_t j = g_.neighbours[o];
          r += (0.5 * g_.spoke_weights[o]) * ((rmat_[i] + rmat_[j]) * (g_.rest[i] - g_.rest[j]));
        }
        // Each incident triangle's two edges at i, with the triangle's mean rotation.
        for (std::uint32_t o = g_.vt_offsets[i]; o < g_.vt_offsets[i + 1]; ++o) {
          const std::uint32_t f = g_.vt_triangles[o];
          const Tri& t = g_.triangles[f];
          const int c = t[0] == i ? 0 : t[1] == i ? 1 : 2;
          const std::uint32_t j = t[std::size_t((c + 1) % 3)], k = t[std::size_t((c + 2) % 3)];
          // Edge (i, j) is opposite corner k's index (c + 2), edge (i, k) opposite (c + 1).
          const double wij = g_.triangle_weights[f][std::size_t((c + 2) % 3)];
          const double wik = g_.triangle_weights[f][std::size_t((c + 1) % 3)];
          r += tri_rot_[f] * (wij * (g_.rest[i] - g_.rest[j]) + wik * (g_.rest[i] - g_.rest[k]));
        }
        b_.row(Eigen::Index(i)) = r.transpose();
      }
    });
    y_ = k_.solve(b_);
    if (nh) {
      Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(Eigen::Index(nh), 3);
      for (std::size_t i = 0; i < nh; ++i) rhs.row(Eigen::Index(i)) = q.row(Eigen::Index(i)) - y_.row(marker_local_[held_[i]]);
      const Eigen::MatrixX3d lambda = c_.solve(rhs);
      run_chunks(pool, n_, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
          Eigen::RowVector3d d = Eigen::RowVector3d::Zero();
          const double* row = kinv_e_.data() + i * std::size_t(kinv_e_.cols());
          for (std::size_t h = 0; h < nh; ++h) d += row[held_[h]] * lambda.row(Eigen::Index(h));
          y_.row(Eigen::Index(i)) += d;
        }
      });
      for (std::size_t h = 0; h < nh; ++h) force_[held_[h]] = lambda.row(Eigen::Index(h)).transpose();
    }
    if (!y_.allFinite()) {
      st.finite = false;
      return st;
    }
    x_.swap(y_);
    fit_rotations(pool, 2);
    ++st.iterations;
    if (tau_ > 0 && nh && it + 1 < iterations) {
      refit_compliance();
      prepare_constraints(marker_fixed);
    }
  }
  if (energies) st.final_energy = local_energy(pool);
  if (!x_.allFinite()) {
    st.finite = false;
    return st;
  }
  for (std::size_t i = 0; i < n_; ++i) positions[g_.vertices[i]] = x_.row(Eigen::Index(i)).transpose();
  return st;
}

}  // namespace boneless::solver
