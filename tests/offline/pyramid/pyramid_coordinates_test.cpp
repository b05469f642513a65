// Pyramid coordinates (chapter 5.1): exact reconstruction on their own mesh, invariance under
// similarity transforms, boundary and non-manifold rings.
#include "offline/pyramid/pyramid_coordinates.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "offline/pyramid/pyramid_test_meshes.h"

namespace boneless::pyramid {
namespace {

using test::TestMesh;

std::vector<Vec3d> ring_positions(const Rings& rings, std::uint32_t v, const std::vector<Vec3d>& p) {
  std::vector<Vec3d> out;
  for (std::uint32_t j : rings.ring(v)) out.push_back(p[j]);
  return out;
}

// Every encoded vertex comes back from its ring; returns how many were encoded.
std::size_t expect_exact(const TestMesh& m, const ReconstructOptions& options = {}) {
  const Rings rings = build_rings(m.positions.size(), m.triangles);
  const MeshCoordinates c = compute_mesh_coordinates(rings, m.positions);
  std::size_t encoded = 0;
  for (std::uint32_t v = 0; v < m.positions.size(); ++v) {
    if (c.kind[v] == RingKind::kNone) continue;
    ++encoded;
    const Vec3d back = reconstruct_vertex(c, rings, v, m.positions, m.positions[v], options);
    EXPECT_LT((back - m.positions[v]).norm(), 1e-9) << "vertex " << v;
    const VertexCoordinates vc = vertex_coordinates(c, rings, v);
    const Vec3d back2 = reconstruct(vc, ring_positions(rings, v, m.positions), m.positions[v], options);
    EXPECT_LT((back2 - back).norm(), 1e-12) << "vertex " << v;
  }
  return encoded;
}

TEST(PyramidCoordinates, ReconstructionIsExactOnItsOwnMesh) {
  const TestMesh sphere = test::sphere_mesh(2);
  EXPECT_EQ(expect_exact(sphere), sphere.positions.size());
  // The stretch term and the scale-free heights change nothing on the mesh itself.
  expect_exact(sphere, {.stretch = true, .scale_free = true});
  const TestMesh capsule = test::capsule_mesh();
  EXPECT_EQ(expect_exact(capsule), capsule.positions.size());
}

TEST(PyramidCoordinates, BoundaryVerticesGetOpenFansAndReconstructExactly) {
  const TestMesh grid = test::grid_mesh(6);
  const Rings rings = build_rings(grid.positions.size(), grid.triangles);
  std::size_t open = 0, closed = 0;
  for (RingKind k : rings.kind) {
    open += k == RingKind::kOpen;
    closed += k == RingKind::kClosed;
  }
  EXPECT_EQ(open, 24u);    // the 4 * 6 boundary vertices of a 7 x 7 grid
  EXPECT_EQ(closed, 25u);  // the 5 x 5 inside
  // Corners (0, 0) and (6, 6) lie on two triangles (an open fan of 3); (6, 0) and (0, 6) on
  // one: a fan of 2 has no frame of its own (its normal would need the vertex), so those two
  // are not encoded (the solve gives them a Laplacian row).
  EXPECT_EQ(expect_exact(grid), grid.positions.size() - 2);
}

TEST(PyramidCoordinates, NonManifoldVerticesAreHandled) {
  const TestMesh book = test::book_mesh();
  const Rings rings = build_rings(book.positions.size(), book.triangles);
  EXPECT_EQ(rings.kind.back(), RingKind::kNone);  // the unreferenced vertex
  EXPECT_EQ(rings.valence(std::uint32_t(book.positions.size() - 1)), 0u);
  // Vertices 0 and 1 sit on the non-manifold edge: they get one (open) fan, whole.
  EXPECT_EQ(rings.kind[0], RingKind::kOpen);
  EXPECT_GE(rings.valence(0), 2u);
  const MeshCoordinates c = compute_mesh_coordinates(rings, book.positions);
  EXPECT_EQ(c.kind[0], RingKind::kOpen);
  EXPECT_GE(expect_exact(book), 4u);  // vertex 0 and each sheet's vertex q (fan p, 0, 1)
  for (std::uint32_t v = 0; v < book.positions.size(); ++v)
    EXPECT_TRUE(reconstruct_vertex(c, rings, v, book.positions, book.positions[v]).allFinite()) << v;
}

TEST(PyramidCoordinates, InvariantUnderRigidMotionAndUniformScale) {
  const TestMesh capsule = test::capsule_mesh();
  const Mat3d r = Eigen::AngleAxisd(1.1, Vec3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Vec3d t(2.0, -1.0, 0.5);
  const double s = 3.5;
  std::vector<Vec3d> moved;
  for (const Vec3d& p : capsule.positions) moved.push_back(s * (r * p) + t);
  const Rings rings = build_rings(capsule.positions.size(), capsule.triangles);
  const MeshCoordinates a = compute_mesh_coordinates(rings, capsule.positions);
  const MeshCoordinates b = compute_mesh_coordinates(rings, moved);
  ASSERT_EQ(a.kind, b.kind);
  for (std::size_t k = 0; k < a.alpha.size(); ++k) {
    EXPECT_NEAR(a.alpha[k], b.alpha[k], 1e-9);
    EXPECT_NEAR(a.beta[k], b.beta[k], 1e-9);
    EXPECT_NEAR(s * a.length[k], b.length[k], 1e-9 * s);
  }
  // The coordinates of the original, with lengths scaled by s, rebuild the moved copy from its
  // rings; the unscaled ones rebuild a rigidly moved copy (s = 1).
  MeshCoordinates scaled = a;
  for (double& l : scaled.length) l *= s;
  scaled.derive(rings);
  std::vector<Vec3d> rigid;
  for (const Vec3d& p : capsule.positions) rigid.push_back(r * p + t);
  for (std::uint32_t v = 0; v < moved.size(); ++v) {
    const Vec3d back = reconstruct_vertex(scaled, rings, v, moved, moved[v]);
    EXPECT_LT((back - moved[v]).norm(), 1e-8 * s) << v;
    const Vec3d back_rigid = reconstruct_vertex(a, rings, v, rigid, rigid[v]);
    EXPECT_LT((back_rigid - rigid[v]).norm(), 1e-8) << v;
    // Scale-free heights need no scaled lengths for the normal part; the tangential part is
    // scale-free anyway, so the unscaled coordinates rebuild the scaled copy as well.
    const Vec3d back_free = reconstruct_vertex(a, rings, v, moved, moved[v], {.stretch = false, .scale_free = true});
    EXPECT_LT((back_free - moved[v]).norm(), 1e-8 * s) << v;
  }
}

TEST(PyramidCoordinates, DegenerateRingsAreRejectedNotNaN) {
  // A flat ring with the vertex projecting onto a neighbour, and a collinear ring.
  const std::vector<Vec3d> ring = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  EXPECT_EQ(compute_coordinates(Vec3d(1, 0, 0.5), ring, RingKind::kClosed).kind, RingKind::kNone);
  const std::vector<Vec3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const VertexCoordinates c = compute_coordinates(Vec3d(1, 1, 0), line, RingKind::kClosed);
  EXPECT_EQ(c.kind, RingKind::kNone);
  const Vec3d back = reconstruct(c, line, Vec3d::Zero());
  EXPECT_TRUE(back.allFinite());
  // A healthy ring still encodes, and a collapsed copy of it reconstructs to finite values.
  const VertexCoordinates good = compute_coordinates(Vec3d(0.1, 0.2, 0.4), ring, RingKind::kClosed);
  ASSERT_EQ(good.kind, RingKind::kClosed);
  const std::vector<Vec3d> collapsed(4, Vec3d(1, 1, 1));
  EXPECT_TRUE(reconstruct(good, collapsed, Vec3d::Zero()).allFinite());
}

TEST(PyramidCoordinates, InterpolationHitsTheEnds) {
  const TestMesh capsule = test::capsule_mesh();
  std::vector<Vec3d> bent = capsule.positions;
  for (Vec3d& p : bent) p.x() += 0.3 * p.z() * p.z();
  const Rings rings = build_rings(capsule.positions.size(), capsule.triangles);
  const MeshCoordinates a = compute_mesh_coordinates(rings, capsule.positions);
  const MeshCoordinates b = compute_mesh_coordinates(rings, bent);
  const MeshCoordinates i0 = interpolate(rings, a, b, 0.0), i1 = interpolate(rings, a, b, 1.0);
  const MeshCoordinates half = interpolate(rings, a, b, 0.5);
  for (std::size_t k = 0; k < a.alpha.size(); ++k) {
    EXPECT_DOUBLE_EQ(i0.alpha[k], a.alpha[k]);
    EXPECT_DOUBLE_EQ(i1.beta[k], b.beta[k]);
    EXPECT_NEAR(half.length[k], 0.5 * (a.length[k] + b.length[k]), 1e-15);
  }
  for (std::uint32_t v = 0; v < bent.size(); ++v)
    EXPECT_LT((reconstruct_vertex(i1, rings, v, bent, bent[v]) - bent[v]).norm(), 1e-9);
}

}  // namespace
}  // namespace boneless::pyramid
