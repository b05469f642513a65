#include "core/mesh.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/halfedge.h"
#include "assets/shapes.h"

namespace boneless {
namespace {

TEST(Mesh, BoundingBoxAndAreas) {
  Mesh m = make_icosphere(3, 2.0f);
  BoundingBox box = bounding_box(m.positions);
  EXPECT_NEAR(box.max.x(), 2.0f, 1e-5f);
  EXPECT_NEAR(box.min.y(), -2.0f, 1e-5f);
  float area = 0;
  for (float a : face_areas(m.positions, m.triangles)) area += a;
  EXPECT_NEAR(area, 4 * 3.14159265f * 4.0f, 0.02f * 4 * 3.14159265f * 4.0f);  // inscribed: slightly less
  // Outward normals on a sphere point along the position.
  std::vector<Vec3f> n = vertex_normals(m.positions, m.triangles);
  for (std::size_t i = 0; i < m.vertex_count(); ++i) EXPECT_GT(n[i].dot(m.positions[i].normalized()), 0.99f);
  std::vector<Vec3f> fn = face_normals(m.positions, m.triangles);
  for (std::size_t f = 0; f < fn.size(); ++f) EXPECT_NEAR(fn[f].norm(), 1.0f, 1e-5f);
}

TEST(Mesh, WeldMergesSeamsAndKeepsFileOrder) {
  // A cube whose faces each have their own four vertices (as exporters write UV seams).
  Mesh cube;
  const Vec3f corners[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  for (const auto& q : quads) {
    std::uint32_t base = std::uint32_t(cube.positions.size());
    for (int k = 0; k < 4; ++k) cube.positions.push_back(corners[q[k]]);
    cube.triangles.push_back({base, base + 1, base + 2});
    cube.triangles.push_back({base, base + 2, base + 3});
  }
  ASSERT_EQ(cube.vertex_count(), 24u);
  HalfedgeMesh split(cube.vertex_count(), cube.triangles);
  EXPECT_EQ(split.report().components, 6u);  // seams cut it apart

  WeldedMesh w = weld(cube);
  EXPECT_EQ(w.positions.size(), 8u);
  EXPECT_EQ(w.triangles.size(), 12u);
  HalfedgeMesh welded(w.positions.size(), w.triangles);
  EXPECT_TRUE(welded.report().is_closed());
  EXPECT_EQ(welded.report().genus.value_or(-1), 0);
  // The map goes both ways and unweld restores the file's positions in the file's order.
  for (std::size_t i = 0; i < 24; ++i) EXPECT_EQ(w.positions[w.map.file_to_welded[i]], cube.positions[i]);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(w.map.file_to_welded[w.map.welded_to_file[k]], k);
  std::vector<Vec3f> moved(w.positions);
  for (Vec3f& p : moved) p += Vec3f(1, 2, 3);
  std::vector<Vec3f> back = unweld_positions(w.map, moved);
  for (std::size_t i = 0; i < 24; ++i) EXPECT_EQ(back[i], cube.positions[i] + Vec3f(1, 2, 3));
}

TEST(Mesh, WeldWithTolerance) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-6f, 0, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 2}};
  EXPECT_EQ(weld(m).positions.size(), 5u);
  WeldedMesh w = weld(m, 1e-4f);
  EXPECT_EQ(w.positions.size(), 4u);
  EXPECT_EQ(w.map.file_to_welded[3], 0u);
}

TEST(Mesh, WeldDropsCollapsedTriangles) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}};
  std::size_t dropped = 0;
  WeldedMesh w = weld(m, 0.0f, &dropped);
  EXPECT_EQ(dropped, 1u);
  EXPECT_EQ(w.triangles.size(), 1u);
}

TEST(Mesh, ValidateRejectsBadIndicesAndNaN) {
  Mesh m = make_icosphere(0);
  EXPECT_NO_THROW(validate_mesh(m, "ok.obj"));
  Mesh bad = m;
  bad.triangles[3][1] = 99;
  try {
    validate_mesh(bad, "bad.obj");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("vertex 99"), std::string::npos);
  }
  Mesh nan = m;
  nan.positions[2].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(validate_mesh(nan, "nan.obj"), InputError);
  Mesh repeated = m;
  repeated.triangles[0][2] = repeated.triangles[0][0];
  EXPECT_THROW(validate_mesh(repeated, "rep.obj"), InputError);
  Mesh uv = m;
  uv.uvs.resize(3);
  EXPECT_THROW(validate_mesh(uv, "uv.obj"), InputError);
}

}  // namespace
}  // namespace boneless
