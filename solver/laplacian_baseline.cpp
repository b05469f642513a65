// Linear Laplacian-coordinate deformation (the baseline of dissertation chapter 6, Table 6.3).
#include "solver/laplacian_baseline.h"

#include <Eigen/SparseCholesky>

#include "core/error.h"

namespace boneless::solver {

std::vector<Vec3d> laplacian_deform(const Rig& rig, std::span<const Vec3f> targets, std::span<const std::uint8_t> valid) {
  const Hierarchy& h = rig.hierarchy;
  const std::size_t n = h.vertex_count;
  BONELESS_ASSERT(targets.size() == rig.marker_count(), "one target per marker");
  const EncodedSet full = encode_mesh(rig.welded_positions, rig.welded_triangles);
  std::vector<Vec3d> x = rig.welded_positions;
  std::vector<std::uint8_t> fixed(n, 0);
  std::size_t nfixed = 0;
  for (std::size_t k = 0; k < targets.size(); ++k)
    if ((valid.empty() || valid[k]) && targets[k].allFinite()) {
      fixed[h.markers[k]] = 1;
      x[h.markers[k]] = targets[k].cast<double>();
      ++nfixed;
    }
  if (nfixed == 0) throw InputError("", "", "Laplacian deformation needs at least one marker");
  std::vector<std::uint32_t> unknown(n, kInvalidIndex);
  std::uint32_t nu = 0;
  for (std::uint32_t v = 0; v < n; ++v)
    if (!fixed[v]) unknown[v] = nu++;
  // Rows: one per encoded vertex, held markers' included (the same terms as G).
  // A x = delta - A_fixed x_fixed.
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<Eigen::Vector3d> rhs;
  for (std::uint32_t k = 0; k < full.size(); ++k) {
    const std::uint32_t v = full.vertices[k];
    if (full.kinds[k] == EncodingKind::kNone) continue;
    const std::uint32_t row = static_cast<std::uint32_t>(rhs.size());
    const std::uint32_t o = full.offsets[k], m = full.valence(k);
    Eigen::Vector3d delta = rig.welded_positions[v];
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    if (fixed[v])
      b -= x[v];
    else
      trip.emplace_back(row, unknown[v], 1.0);
    for (std::uint32_t s = 0; s < m; ++s) {
      const std::uint32_t j = full.ring[o + s];
      const double w = full.kinds[k] == EncodingKind::kInterior ? double(full.weights[o + s]) : 1.0 / double(m);
      delta -= w * rig.welded_positions[j];
      if (fixed[j])
        b += w * x[j];
      else
        trip.emplace_back(row, unknown[j], -w);
    }
    rhs.push_back(delta + b);
  }
  Eigen::SparseMatrix<double> a(rhs.size(), nu);
  a.setFromTriplets(trip.begin(), trip.end());
  Eigen::MatrixXd bm(rhs.size(), 3);
  for (std::size_t r = 0; r < rhs.size(); ++r) bm.row(r) = rhs[r].transpose();
  Eigen::SparseMatrix<double> ata = a.transpose() * a;
  Eigen::SparseMatrix<double> reg(nu, nu);
  reg.setIdentity();
  ata += 1e-10 * reg;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(ata);
  BONELESS_ASSERT(ldlt.info() == Eigen::Success, "Laplacian factorisation failed");
  const Eigen::MatrixXd sol = ldlt.solve(Eigen::MatrixXd(a.transpose() * bm));
  for (std::uint32_t v = 0; v < n; ++v)
    if (!fixed[v]) x[v] = sol.row(unknown[v]).transpose();
  return x;
}

}  // namespace boneless::solver
