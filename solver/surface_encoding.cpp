// A public entry point onto the full-resolution mean-value encoding (dissertation chapter 6,
// eq. 6.1-6.3) for deformers outside the solver (chapter 8's contour fitting, issue 21): a thin
// wrapper over encode_mesh and decode_vertex_indexed.
#include "solver/surface_encoding.h"

#include "solver/internal/encoding.h"
#include "solver/internal/hierarchy.h"

namespace boneless::solver {

struct SurfaceEncoding::Impl {
  EncodedSet set;                  // entry k encodes vertex k
  std::vector<double> linear;      // per ring slot
};

SurfaceEncoding::SurfaceEncoding(std::span<const Vec3d> positions, std::span<const Tri> triangles)
    : impl_(std::make_unique<Impl>()) {
  impl_->set = encode_mesh(positions, triangles);
  const EncodedSet& s = impl_->set;
  impl_->linear.assign(s.ring.size(), 0.0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::uint32_t m = s.valence(k);
    for (std::uint32_t j = 0; j < m; ++j) {
      const std::size_t slot = s.offsets[k] + j;
      impl_->linear[slot] = s.kinds[k] == EncodingKind::kInterior ? double(s.weights[slot]) : 1.0 / double(m);
    }
  }
}

SurfaceEncoding::~SurfaceEncoding() = default;
SurfaceEncoding::SurfaceEncoding(SurfaceEncoding&&) noexcept = default;
SurfaceEncoding& SurfaceEncoding::operator=(SurfaceEncoding&&) noexcept = default;

std::size_t SurfaceEncoding::vertex_count() const { return impl_->set.size(); }

bool SurfaceEncoding::encoded(std::uint32_t v) const { return impl_->set.kinds[v] != EncodingKind::kNone; }

std::span<const std::uint32_t> SurfaceEncoding::ring(std::uint32_t v) const {
  const EncodedSet& s = impl_->set;
  if (s.kinds[v] == EncodingKind::kNone) return {};
  return {s.ring.data() + s.offsets[v], s.valence(v)};
}

std::span<const double> SurfaceEncoding::linear_weights(std::uint32_t v) const {
  const EncodedSet& s = impl_->set;
  if (s.kinds[v] == EncodingKind::kNone) return {};
  return {impl_->linear.data() + s.offsets[v], s.valence(v)};
}

Vec3d SurfaceEncoding::decode(std::uint32_t v, std::span<const Vec3d> positions) const {
  const EncodedSet& s = impl_->set;
  return decode_vertex_indexed(s.kinds[v], s.weights.data() + s.offsets[v], s.coef[v], s.ring.data() + s.offsets[v],
                               s.valence(v), positions.data());
}

double SurfaceEncoding::gradient(std::span<const Vec3d> positions, std::vector<Vec3d>& gradient) const {
  const EncodedSet& s = impl_->set;
  gradient.assign(positions.size(), Vec3d::Zero());
  double g = 0.0;
  std::vector<Vec3d> ring_grad;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s.kinds[k] == EncodingKind::kNone) continue;
    const std::uint32_t m = s.valence(k);
    ring_grad.resize(m);
    const std::uint32_t* ring = s.ring.data() + s.offsets[k];
    const Vec3d r = residual_and_ring_gradient_indexed(s.kinds[k], s.weights.data() + s.offsets[k], s.coef[k], ring, m,
                                                       positions.data(), positions[s.vertices[k]], ring_grad.data());
    g += 0.5 * r.squaredNorm();
    gradient[s.vertices[k]] += r;
    for (std::uint32_t j = 0; j < m; ++j) gradient[ring[j]] += ring_grad[j];
  }
  return g;
}

double SurfaceEncoding::energy(std::span<const Vec3d> positions) const { return solver::energy(impl_->set, positions); }

}  // namespace boneless::solver
