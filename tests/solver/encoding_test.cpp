// Mean-value encoding: exact on its own ring, invariant under rigid motion, analytic Jacobian
// equal to finite differences, for interior and boundary rings.
#include "solver/internal/encoding.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace boneless::solver {
namespace {

struct RingCase {
  Vec3d vertex;
  std::vector<Vec3d> ring;
  bool boundary;
};

// A random, roughly star-shaped ring around the origin with a bumpy height.
RingCase random_ring(std::mt19937& rng, int m, bool boundary) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RingCase c;
  c.boundary = boundary;
  const double span = boundary ? 3.14159 : 2.0 * 3.14159265358979;
  for (int k = 0; k < m; ++k) {
    const double a = span * (k + 0.5 * (1.0 + 0.3 * u(rng))) / (boundary ? m - 1 : m) - (boundary ? 0.2 : 0.0);
    const double r = 1.0 + 0.3 * u(rng);
    c.ring.push_back(Vec3d(r * std::cos(a), r * std::sin(a), 0.4 * u(rng)));
  }
  c.vertex = Vec3d(0.2 * u(rng), 0.2 * u(rng) + (boundary ? 0.3 : 0.0), 0.5 + 0.3 * u(rng));
  return c;
}

Mat3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

TEST(Encoding, ExactOnOwnRingAndRigidInvariant) {
  std::mt19937 rng(7);
  for (bool boundary : {false, true}) {
    for (int trial = 0; trial < 200; ++trial) {
      const int m = 3 + trial % 9;
      RingCase c = random_ring(rng, m, boundary);
      const VertexEncoding enc = encode_vertex(c.vertex, c.ring, c.boundary);
      ASSERT_EQ(enc.kind, boundary ? EncodingKind::kBoundary : EncodingKind::kInterior) << "m=" << m;
      const Vec3d f = decode_vertex(enc.kind, enc.weights, enc.coef, c.ring);
      EXPECT_LT((f - c.vertex).norm(), 1e-6) << "m=" << m << " boundary=" << boundary;
      // Rigid motion of the ring moves the decoded vertex the same way.
      const Mat3d r = random_rotation(rng);
      const Vec3d t(100.0 * (trial % 3), -50.0, 7.0);
      std::vector<Vec3d> moved;
      for (const Vec3d& q : c.ring) moved.push_back(r * q + t);
      const Vec3d fm = decode_vertex(enc.kind, enc.weights, enc.coef, moved);
      EXPECT_LT((fm - (r * f + t)).norm(), 1e-9) << "m=" << m << " boundary=" << boundary;
    }
  }
}

TEST(Encoding, InteriorWeightsAreMeanValueCoordinatesOfAPlanarRing) {
  // For a planar convex ring with the vertex in the plane, h = 0 and the weights are Floater's
  // mean-value coordinates: positive, summing to one, reproducing the vertex.
  std::vector<Vec3d> ring = {{1, 0, 0}, {0.3, 1, 0}, {-1, 0.5, 0}, {-0.7, -0.8, 0}, {0.5, -1, 0}};
  const Vec3d v(0.1, 0.05, 0.0);
  const VertexEncoding enc = encode_vertex(v, ring, false);
  ASSERT_EQ(enc.kind, EncodingKind::kInterior);
  double sum = 0.0;
  Vec3d p = Vec3d::Zero();
  for (std::size_t j = 0; j < ring.size(); ++j) {
    EXPECT_GT(enc.weights[j], 0.0f);
    sum += enc.weights[j];
    p += double(enc.weights[j]) * ring[j];
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_LT((p - v).norm(), 1e-6);
  EXPECT_NEAR(enc.coef.x(), 0.0f, 1e-7);
}

TEST(Encoding, NonConvexProjectionStillExact) {
  // A ring whose projected polygon is not star-shaped from the vertex: the signed-angle formula
  // or the least-norm affine fallback keeps the encoding exact.
  std::vector<Vec3d> ring = {{1, 0, 0}, {1, 1, 0.2}, {0.05, 0.1, 0.1}, {-1, 1, 0}, {-1, -1, 0.1}, {1, -1, 0}};
  const Vec3d v(0.3, 0.6, 0.3);
  const VertexEncoding enc = encode_vertex(v, ring, false);
  ASSERT_EQ(enc.kind, EncodingKind::kInterior);
  EXPECT_LT((decode_vertex(enc.kind, enc.weights, enc.coef, ring) - v).norm(), 1e-6);
}

TEST(Encoding, DegenerateRingsAreNotEncodedAndDecodeFinite) {
  std::vector<Vec3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(encode_vertex(Vec3d(0.5, 1, 0), two, true).kind, EncodingKind::kNone);
  std::vector<Vec3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_EQ(encode_vertex(Vec3d(0.5, 1, 0), line, false).kind, EncodingKind::kNone);
  // Decoding a valid encoding on a collapsed ring gives a finite point.
  std::mt19937 rng(3);
  RingCase c = random_ring(rng, 6, false);
  const VertexEncoding enc = encode_vertex(c.vertex, c.ring, false);
  std::vector<Vec3d> collapsed(6, Vec3d(1, 2, 3));
  EXPECT_TRUE(decode_vertex(enc.kind, enc.weights, enc.coef, collapsed).allFinite());
}

TEST(Encoding, JacobianMatchesFiniteDifferencesAndRingGradientIsMinusJTransposeR) {
  std::mt19937 rng(11);
  for (bool boundary : {false, true}) {
    for (int trial = 0; trial < 40; ++trial) {
      const int m = 3 + trial % 8;
      RingCase c = random_ring(rng, m, boundary);
      const VertexEncoding enc = encode_vertex(c.vertex, c.ring, boundary);
      ASSERT_NE(enc.kind, EncodingKind::kNone);
      // Evaluate at a deformed ring (not the rest ring) so that every term of the Jacobian matters.
      std::vector<Vec3d> q = c.ring;
      std::uniform_real_distribution<double> u(-0.3, 0.3);
      const Mat3d r = random_rotation(rng);
      for (Vec3d& p : q) p = r * p + Vec3d(u(rng), u(rng), u(rng));
      std::vector<Mat3d> jac(m);
      const Vec3d f0 = decode_vertex_jacobian(enc.kind, enc.weights, enc.coef, q, jac);
      EXPECT_LT((f0 - decode_vertex(enc.kind, enc.weights, enc.coef, q)).norm(), 1e-12);
      const double h = 1e-6;
      for (int j = 0; j < m; ++j)
        for (int a = 0; a < 3; ++a) {
          std::vector<Vec3d> qp = q, qm = q;
          qp[j][a] += h;
          qm[j][a] -= h;
          const Vec3d fd = (decode_vertex(enc.kind, enc.weights, enc.coef, qp) -
                            decode_vertex(enc.kind, enc.weights, enc.coef, qm)) /
                           (2.0 * h);
          EXPECT_LT((fd - jac[j].col(a)).norm(), 1e-6 * (1.0 + fd.norm()))
              << "boundary=" << boundary << " m=" << m << " j=" << j << " axis=" << a;
        }
      // The Gauss-Newton step's closed-form gradient is -J^T r, without forming J.
      const Vec3d x = c.vertex + Vec3d(u(rng), u(rng), u(rng));
      std::vector<std::uint32_t> ids(m);
      for (int k = 0; k < m; ++k) ids[k] = std::uint32_t(k);
      std::vector<Vec3d> grad(m);
      const std::vector<float> w = boundary ? std::vector<float>(m, 0.0f) : enc.weights;
      const Vec3d res = residual_and_ring_gradient_indexed(enc.kind, w.data(), enc.coef, ids.data(), std::uint32_t(m),
                                                           q.data(), x, grad.data());
      EXPECT_LT((res - (x - f0)).norm(), 1e-12);
      for (int k = 0; k < m; ++k) {
        const Vec3d expected = -(jac[k].transpose() * (x - f0));
        EXPECT_LT((grad[k] - expected).norm(), 1e-10 * (1.0 + expected.norm())) << "boundary=" << boundary << " k=" << k;
      }
    }
  }
}

}  // namespace
}  // namespace boneless::solver
