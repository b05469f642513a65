// Mean-value coordinates, Floater 2003 (reference [19] of the dissertation), as used for the
// patch parameterization and the smoothing of chapter 3.1.2.
#include "offline/crossparam/mean_value.h"

#include <cmath>

namespace boneless::crossparam {

MeanValueWeights mean_value_weights(const RefinableMesh& mesh) {
  MeanValueWeights out;
  const std::size_t n = mesh.vertex_count();
  out.offset.resize(n + 1, 0);
  std::vector<std::uint32_t> ring;
  std::vector<double> tan_half, len;
  for (std::uint32_t v = 0; v < n; ++v) {
    mesh.one_ring(v, ring);
    const std::size_t m = ring.size();
    const Vec3d& p = mesh.position(v);
    tan_half.assign(m, 0.0);
    len.assign(m, 0.0);
    bool degenerate = false;
    for (std::size_t k = 0; k < m; ++k) {
      const Vec3d a = mesh.position(ring[k]) - p, b = mesh.position(ring[(k + 1) % m]) - p;
      len[k] = a.norm();
      const double na = a.norm(), nb = b.norm();
      if (!(na > 0 && nb > 0)) {
        degenerate = true;
        continue;
      }
      const double cosine = std::clamp(a.dot(b) / (na * nb), -1.0, 1.0);
      const double sine = a.cross(b).norm() / (na * nb);
      // tan(x/2) = sin x / (1 + cos x)
      tan_half[k] = sine / (1.0 + cosine);
      if (!(1.0 + cosine > 1e-12)) degenerate = true;
    }
    double sum = 0;
    const std::size_t first = out.ring.size();
    for (std::size_t k = 0; k < m; ++k) {
      double w = degenerate ? 1.0 : (tan_half[(k + m - 1) % m] + tan_half[k]) / len[k];
      if (!(w > 0) || !std::isfinite(w)) w = 1e-12;
      out.ring.push_back(ring[k]);
      out.weight.push_back(w);
      sum += w;
    }
    for (std::size_t k = first; k < out.weight.size(); ++k) out.weight[k] /= sum;
    out.offset[v + 1] = static_cast<std::uint32_t>(out.ring.size());
  }
  return out;
}

}  // namespace boneless::crossparam
