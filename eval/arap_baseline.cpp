// As-rigid-as-possible surface deformation, Sorkine & Alexa 2007: energy (their eq. 3)
// E = sum_i sum_j w_ij ||(x_i - x_j) - R_i (p_i - p_j)||^2 over one-ring spokes, cotangent
// weights w_ij = (cot a_ij + cot b_ij) / 2 (eq. 4-5; clamped positive here), local step
// R_i = V U^T from the SVD of S_i = sum_j w_ij e_ij e'_ij^T (eq. 5-6, the determinant fixed),
// global step L x = b with b_i = sum_j w_ij / 2 (R_i + R_j)(p_i - p_j) (eq. 8-9), handles as
// hard constraints eliminated from L, which is factored once.
#include "eval/arap_baseline.h"

#include <Eigen/SVD>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"

namespace boneless::eval {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Weights below this fraction of the mean absolute weight are raised to it: obtuse pairs give
// negative cotangent weights, which make the energy indefinite.
constexpr double kMinWeightFraction = 1e-3;

}  // namespace

struct ArapDeformer::Impl {
  std::vector<Vec3d> rest, x;
  std::vector<std::uint32_t> handles;
  std::vector<std::uint8_t> fixed;
  std::vector<std::uint32_t> column;  // per vertex: free column or kInvalidIndex
  std::vector<std::uint32_t> free;
  // One-ring spokes with weights (CSR, symmetric: j in ring(i) iff i in ring(j)).
  std::vector<std::uint32_t> offsets, nbr;
  std::vector<double> weight;
  std::vector<Mat3d> rot;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool have_previous = false;
  double seconds_factor = 0;

  void local_step() {
    for (std::size_t i = 0; i < rest.size(); ++i) {
      Mat3d s = Mat3d::Zero();
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        s += weight[k] * (rest[i] - rest[j]) * (x[i] - x[j]).transpose();
      }
      if (offsets[i] == offsets[i + 1]) {
        rot[i] = Mat3d::Identity();
        continue;
      }
      const Eigen::JacobiSVD<Mat3d> svd(s, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Mat3d v = svd.matrixV();
      Mat3d r = v * svd.matrixU().transpose();
      if (r.determinant() < 0) {
        v.col(2) = -v.col(2);  // the smallest singular value's vector
        r = v * svd.matrixU().transpose();
      }
      rot[i] = r.allFinite() ? r : Mat3d::Identity();
    }
  }

  void global_step() {
    if (free.empty()) return;
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(Eigen::Index(free.size()), 3);
    for (std::size_t c = 0; c < free.size(); ++c) {
      const std::uint32_t i = free[c];
      Vec3d acc = Vec3d::Zero();
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        acc += 0.5 * weight[k] * (rot[i] + rot[j]) * (rest[i] - rest[j]);
        if (fixed[j]) acc += weight[k] * x[j];
      }
      b.row(Eigen::Index(c)) = acc.transpose();
    }
    const Eigen::MatrixXd sol = solver.solve(b);
    if (!sol.allFinite()) return;
    for (std::size_t c = 0; c < free.size(); ++c) x[free[c]] = sol.row(Eigen::Index(c)).transpose();
  }

  double energy() const {
    double e = 0;
    for (std::size_t i = 0; i < rest.size(); ++i)
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        e += weight[k] * ((x[i] - x[j]) - rot[i] * (rest[i] - rest[j])).squaredNorm();
      }
    return e;
  }
};

ArapDeformer::ArapDeformer(std::span<const Vec3d> rest, std::span<const Tri> triangles,
                           std::span<const std::uint32_t> handles)
    : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  const std::size_t n = rest.size();
  m.rest.assign(rest.begin(), rest.end());
  m.x = m.rest;
  m.handles.assign(handles.begin(), handles.end());
  m.rot.assign(n, Mat3d::Identity());

  // Cotangent weight of every undirected edge, summed over its triangles.
  std::vector<std::pair<std::uint64_t, double>> edges;
  edges.reserve(3 * triangles.size());
  for (const Tri& t : triangles)
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t i = t[c], j = t[(c + 1) % 3], k = t[(c + 2) % 3];
      BONELESS_ASSERT(i < n && j < n && k < n, "triangle indexes past the vertices");
      const Vec3d a = m.rest[i] - m.rest[k], b = m.rest[j] - m.rest[k];
      const double cr = a.cross(b).norm();
      const double cot = cr > 0 ? a.dot(b) / cr : 0.0;
      const std::uint64_t key = (std::uint64_t(std::min(i, j)) << 32) | std::max(i, j);
      edges.emplace_back(key, 0.5 * cot);
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::pair<std::uint64_t, double>> merged;
  for (const auto& e : edges) {
    if (!merged.empty() && merged.back().first == e.first)
      merged.back().second += e.second;
    else
      merged.push_back(e);
  }
  double mean = 0;
  for (const auto& e : merged) mean += std::abs(e.second);
  mean = merged.empty() ? 1.0 : mean / double(merged.size());
  const double floor = std::max(kMinWeightFraction * mean, 1e-300);
  std::vector<std::uint32_t> degree(n, 0);
  for (const auto& e : merged) {
    ++degree[e.first >> 32];
    ++degree[e.first & 0xffffffffu];
  }
  m.offsets.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) m.offsets[v + 1] = m.offsets[v] + degree[v];
  m.nbr.resize(m.offsets[n]);
  m.weight.resize(m.offsets[n]);
  std::vector<std::uint32_t> fill(m.offsets.begin(), m.offsets.end() - 1);
  for (const auto& e : merged) {
    const std::uint32_t i = std::uint32_t(e.first >> 32), j = std::uint32_t(e.first & 0xffffffffu);
    const double w = std::isfinite(e.second) ? std::max(e.second, floor) : floor;
    m.nbr[fill[i]] = j;
    m.weight[fill[i]++] = w;
    m.nbr[fill[j]] = i;
    m.weight[fill[j]++] = w;
  }

  m.fixed.assign(n, 0);
  for (std::uint32_t h : m.handles) {
    BONELESS_ASSERT(h < n && !m.fixed[h], "handles distinct and in range");
    m.fixed[h] = 1;
  }
  for (std::size_t v = 0; v < n; ++v)
    if (degree[v] == 0) m.fixed[v] = 1;
  m.column.assign(n, kInvalidIndex);
  for (std::uint32_t v = 0; v < n; ++v)
    if (!m.fixed[v]) {
      m.column[v] = std::uint32_t(m.free.size());
      m.free.push_back(v);
    }
  // Free components without a handle would make L singular: a tiny diagonal keeps them put.
  std::vector<Eigen::Triplet<double>> trip;
  for (std::uint32_t i : m.free) {
    double diag = 0;
    for (std::uint32_t k = m.offsets[i]; k < m.offsets[i + 1]; ++k) {
      diag += m.weight[k];
      const std::uint32_t j = m.nbr[k];
      if (!m.fixed[j]) trip.emplace_back(m.column[i], m.column[j], -m.weight[k]);
    }
    trip.emplace_back(m.column[i], m.column[i], diag * (1 + 1e-12));
  }
  if (!m.free.empty()) {
    Eigen::SparseMatrix<double> l(Eigen::Index(m.free.size()), Eigen::Index(m.free.size()));
    l.setFromTriplets(trip.begin(), trip.end());
    m.solver.compute(l);
    BONELESS_ASSERT(m.solver.info() == Eigen::Success, "ARAP factorisation failed");
  }
  m.seconds_factor = seconds_since(t0);
}

ArapDeformer::~ArapDeformer() = default;

void ArapDeformer::reset() {
  impl_->x = impl_->rest;
  impl_->have_previous = false;
}

std::vector<Vec3d> ArapDeformer::deform(std::span<const Vec3d> targets, int iterations, double tolerance,
                                        ArapReport* report) {
  Impl& m = *impl_;
  BONELESS_ASSERT(targets.size() == m.handles.size(), "one target per handle");
  const auto t0 = std::chrono::steady_clock::now();
  ArapReport local;
  ArapReport& r = report ? *report : local;
  r = ArapReport{};
  r.seconds_factor = m.seconds_factor;
  for (std::size_t k = 0; k < m.handles.size(); ++k) m.x[m.handles[k]] = targets[k];
  if (!m.have_previous) {
    std::fill(m.rot.begin(), m.rot.end(), Mat3d::Identity());
    m.global_step();  // the linear solution: rest spokes kept unrotated
  }
  m.local_step();
  double previous = m.energy();
  for (int it = 0; it < iterations; ++it) {
    m.global_step();
    m.local_step();
    const double e = m.energy();
    r.energy.push_back(e);
    ++r.iterations;
    if (!(previous - e > tolerance * previous)) break;
    previous = e;
  }
  m.have_previous = true;
  r.seconds_solve = seconds_since(t0);
  return m.x;
}

}  // namespace boneless::eval
