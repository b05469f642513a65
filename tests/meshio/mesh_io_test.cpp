// Mesh IO: OBJ / PLY / OFF / glTF readers on small files written here, and round trips
// through every writer.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "meshio/gltf_io.h"
#include "core/halfedge.h"
#include "meshio/mesh_io.h"
#include "meshio/obj_io.h"
#include "meshio/off_io.h"
#include "meshio/ply_io.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;

class MeshIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("boneless_mesh_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, std::string_view bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return p;
  }
  fs::path dir_;
};

// The error's message names the file and where, and contains `reason`.
void expect_error(const fs::path& path, const std::string& where, const std::string& reason) {
  try {
    read_mesh(path);
    ADD_FAILURE() << path << " loaded but should fail with: " << reason;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(e.where().find(where), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
  }
}

double total_area(const Mesh& m) {
  double a = 0;
  for (float f : face_areas(m.positions, m.triangles)) a += f;
  return a;
}

TEST_F(MeshIoTest, ObjQuadsNgonsNegativeIndicesAndUnreferencedVertices) {
  // An L-shaped (concave) hexagon, a quad written with negative indices, one unused vertex.
  const fs::path p = write("l.obj",
                           "# L shape\n"
                           "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
                           "v 9 9 9\n"
                           "f 1 2 3 4 5 6\n"
                           "v 3 0 0\nv 4 0 0\nv 4 1 0\nv 3 1 0\n"
                           "f -4 -3 -2 -1\n");
  MeshFileStats stats;
  const Mesh m = read_obj(p, &stats);
  EXPECT_EQ(m.vertex_count(), 11u);
  EXPECT_EQ(stats.file_faces, 2u);
  EXPECT_EQ(stats.face_sizes.at(6), 1u);
  EXPECT_EQ(stats.face_sizes.at(4), 1u);
  ASSERT_EQ(m.triangle_count(), 4u + 2u);
  // Ear clipping keeps the concave polygon's area (3) and orientation (+z): a fan from
  // vertex 0 would cover area outside the L.
  for (const Vec3f& n : face_normals(m.positions, m.triangles)) EXPECT_GT(n.z(), 0.99f);
  EXPECT_NEAR(total_area(m), 3.0 + 1.0, 1e-6);
  EXPECT_EQ(m.positions[6], Vec3f(9, 9, 9));  // unreferenced vertex kept in file order
  EXPECT_TRUE(m.face_labels.empty());
}

TEST_F(MeshIoTest, ObjSplitsSeamsFlipsUvsAndKeepsGroups) {
  const fs::path p = write("seam.obj",
                           "mtllib m.mtl\n"
                           "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                           "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.25\n"
                           "vn 0 0 1\n"
                           "g front\nusemtl skin\n"
                           "f 1/1/1 2/2/1 3/3/1\n"
                           "g back side\n"
                           "f 1/5/1 3/3/1 4/4/1\n");
  write("m.mtl", "newmtl other\nmap_Kd other.png\nnewmtl skin\nKd 1 1 1\nmap_Kd -s 1 1 1 tex/skin.png\n");
  MeshFileStats stats;
  const Mesh m = read_obj(p, &stats);
  // v1 is used with vt1 and vt5: a seam, so it is split (appended after the 4 file vertices).
  ASSERT_EQ(m.vertex_count(), 5u);
  EXPECT_EQ(stats.file_vertices, 4u);
  EXPECT_EQ(stats.file_vertex_of, (std::vector<std::uint32_t>{0, 1, 2, 3, 0}));
  EXPECT_EQ(m.positions[4], m.positions[0]);
  EXPECT_EQ(m.uvs[0], Vec2f(0, 1));     // v flipped: 1 - 0
  EXPECT_EQ(m.uvs[4], Vec2f(0.5f, 0.75f));
  EXPECT_EQ(m.uvs[2], Vec2f(1, 0));
  EXPECT_EQ(m.normals[3], Vec3f(0, 0, 1));
  EXPECT_EQ(m.triangles[1], (Tri{4, 2, 3}));
  EXPECT_EQ(m.label_names, (std::vector<std::string>{"front", "back side"}));
  EXPECT_EQ(m.face_labels, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(m.base_color_texture, "tex/skin.png");
  const WeldedMesh w = weld(m);
  EXPECT_EQ(w.positions.size(), 4u);
}

TEST_F(MeshIoTest, ObjMissingMaterialIsAWarningNotAnError) {
  const fs::path p = write("nomtl.obj", "mtllib missing.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  MeshFileStats stats;
  const Mesh m = read_obj(p, &stats);
  EXPECT_TRUE(m.base_color_texture.empty());
  ASSERT_FALSE(stats.warnings.empty());
  EXPECT_NE(stats.warnings[0].find("missing.mtl"), std::string::npos);
}

TEST_F(MeshIoTest, ObjDegenerateFacesAreDroppedAndCounted) {
  const fs::path p = write("deg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 2 3\nf 1 1 2\nf 1 2 1 3\n");
  MeshFileStats stats;
  const Mesh m = read_obj(p, &stats);
  // "1 2 2 3" is the triangle 1 2 3; "1 1 2" collapses; "1 2 1 3" repeats non-consecutively.
  EXPECT_EQ(m.triangle_count(), 1u);
  EXPECT_EQ(stats.degenerate_faces, 2u);
}

TEST_F(MeshIoTest, ObjErrorsNameTheLine) {
  expect_error(write("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 99\n"), "line 5", "vertex 99");
  expect_error(write("b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"), "line 4", "at least 3");
  expect_error(write("c.obj", "v 0 0 0\nv 1 zero 0\n"), "line 2", "not a number");
  expect_error(write("d.obj", "v 0 0 0\nv 1 0\n"), "line 2", "z of the vertex");
  expect_error(write("e.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "line 4", "index 0");
  expect_error(write("f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n"), "line 4", "relative");
  expect_error(write("g.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n"), "line 4", "texture coordinate 1");
  expect_error(write("h.obj", "v 0 0 1e39\n"), "line 1", "not a number");
}

// The same two-triangle square (+ one unused vertex), in PLY with assorted types.
const char* kPlyHeaderTail =
    "element vertex 5\n"
    "property double x\nproperty float32 y\nproperty float z\n"
    "property uchar red\n"
    "property float nx\nproperty float ny\nproperty float nz\n"
    "property float s\nproperty float t\n"
    "element face 1\n"
    "property uchar flags\n"
    "property list uint8 int32 vertex_indices\n"
    "element edge 2\n"
    "property list ushort uint16 ends\n"
    "end_header\n";

template <class T>
std::string bytes_of(T v, bool big) {
  std::string s(reinterpret_cast<const char*>(&v), sizeof v);
  if (big) std::reverse(s.begin(), s.end());
  return s;
}

std::string binary_ply(bool big) {
  std::string out = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" +
                    kPlyHeaderTail;
  const float pos[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {5, 5, 5}};
  for (int v = 0; v < 5; ++v) {
    out += bytes_of(double(pos[v][0]), big);
    out += bytes_of(pos[v][1], big);
    out += bytes_of(pos[v][2], big);
    out += bytes_of(std::uint8_t(200), big);
    out += bytes_of(0.0f, big) + bytes_of(0.0f, big) + bytes_of(1.0f, big);
    out += bytes_of(pos[v][0], big) + bytes_of(pos[v][1], big);
  }
  out += bytes_of(std::uint8_t(7), big) + bytes_of(std::uint8_t(4), big);
  for (std::int32_t i : {0, 1, 2, 3}) out += bytes_of(i, big);
  for (int e = 0; e < 2; ++e) out += bytes_of(std::uint16_t(2), big) + bytes_of(std::uint16_t(e), big) + bytes_of(std::uint16_t(e + 1), big);
  return out;
}

std::string ascii_ply() {
  return std::string("ply\nformat ascii 1.0\ncomment test\n") + kPlyHeaderTail +
         "0 0 0 200 0 0 1 0 0\n1 0 0 200 0 0 1 1 0\n1 1 0 200 0 0 1 1 1\n0 1 0 200 0 0 1 0 1\n5 5 5 200 0 0 1 5 5\n"
         "7 4 0 1 2 3\n"
         "2 0 1\n2 1 2\n";
}

TEST_F(MeshIoTest, PlyAsciiAndBothBinaryByteOrdersAgree) {
  const Mesh a = read_mesh(write("a.ply", ascii_ply()));
  const Mesh l = read_mesh(write("l.ply", binary_ply(false)));
  const Mesh b = read_mesh(write("b.ply", binary_ply(true)));
  ASSERT_EQ(a.vertex_count(), 5u);
  ASSERT_EQ(a.triangle_count(), 2u);
  EXPECT_EQ(a.positions[4], Vec3f(5, 5, 5));
  EXPECT_EQ(a.normals[2], Vec3f(0, 0, 1));
  EXPECT_EQ(a.uvs[3], Vec2f(0, 0));  // t = 1 flipped
  for (const Mesh* m : {&l, &b}) {
    EXPECT_EQ(m->positions, a.positions);
    EXPECT_EQ(m->triangles, a.triangles);
    EXPECT_EQ(m->normals, a.normals);
    EXPECT_EQ(m->uvs, a.uvs);
  }
  EXPECT_NEAR(total_area(a), 1.0, 1e-6);
}

TEST_F(MeshIoTest, PlyWithoutFacesIsAPointSet) {
  const Mesh m = read_mesh(write("pts.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                            "property float z\nend_header\n1 2 3\n4 5 6\n"));
  EXPECT_EQ(m.vertex_count(), 2u);
  EXPECT_EQ(m.triangle_count(), 0u);
}

TEST_F(MeshIoTest, PlyErrors) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  expect_error(write("t.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n"), "line 4",
               "PLY property type 'float128' unknown");
  expect_error(write("big.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                                "property float y\nproperty float z\nend_header\n0000"),
               "line 3", "cannot fit");
  // (Trailing blank lines so that the declared counts could fit: the cut is found by reading.)
  expect_error(write("trunc.ply", head + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n" +
                                      std::string(20, '\n')),
               "line 32", "after 2 of 3 vertex elements");
  expect_error(write("small.ply", head + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n"), "line 3",
               "header declares 3 vertex elements, which cannot fit");
  expect_error(write("idx.ply", head + "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                       "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
               "line 13", "uses vertex 3 but the file declares 3 vertices");
  std::string bin = binary_ply(false);
  expect_error(write("bt.ply", bin.substr(0, bin.size() - 5)), "byte ", "file ends inside");
  expect_error(write("fmt.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"), "line 2", "format");
  expect_error(write("nov.ply", "ply\nformat ascii 1.0\nend_header\n"), "line 3", "no vertex element");
}

TEST_F(MeshIoTest, OffVariants) {
  // COFF with colours of 4 and 3 components, comments, an n-gon, face colours.
  const Mesh c = read_mesh(write("c.off",
                                 "COFF\n# comment\n5 2 0\n"
                                 "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255\n0 1 0 1 1 1 1\n2 2 2 0 0 0 0\n"
                                 "4 0 1 2 3  1 0 0\n3 1 4 2 # face comment\n"));
  EXPECT_EQ(c.vertex_count(), 5u);
  EXPECT_EQ(c.triangle_count(), 3u);
  const Mesh n = read_mesh(write("n.off", "NOFF 3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"));
  ASSERT_TRUE(n.has_normals());
  EXPECT_EQ(n.normals[1], Vec3f(0, 0, 1));
  const Mesh st = read_mesh(write("st.off", "STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n"));
  ASSERT_TRUE(st.has_uvs());
  EXPECT_EQ(st.uvs[2], Vec2f(0, 0));
  EXPECT_EQ(st.uvs[1], Vec2f(1, 1));
}

std::string binary_off(bool big, bool colour_word) {
  auto i32 = [&](std::int32_t v) { return bytes_of(v, big); };
  std::string out = "OFF BINARY\n" + i32(4) + i32(2) + i32(0);
  const float pos[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (auto& p : pos)
    for (float f : p) out += bytes_of(f, big);
  out += i32(3) + i32(0) + i32(1) + i32(2);
  if (colour_word) out += i32(0);
  out += i32(3) + i32(0) + i32(2) + i32(3);
  if (colour_word) out += i32(0);
  return out;
}

TEST_F(MeshIoTest, BinaryOffLayoutsAndByteOrders) {
  for (bool big : {false, true})
    for (bool colour : {false, true}) {
      SCOPED_TRACE(std::to_string(big) + std::to_string(colour));
      const Mesh m = read_mesh(write("b.off", binary_off(big, colour)));
      ASSERT_EQ(m.vertex_count(), 4u);
      ASSERT_EQ(m.triangle_count(), 2u);
      EXPECT_EQ(m.positions[2], Vec3f(1, 1, 0));
      EXPECT_EQ(m.triangles[1], (Tri{0, 2, 3}));
    }
}

TEST_F(MeshIoTest, OffErrors) {
  expect_error(write("h.off", "OFF\n4000000000 1 0\n0 0 0\n"), "line 2", "cannot fit");
  expect_error(write("t.off", "OFF\n6 1 0\n0 0 0\n1 0 0\n# a comment long enough for the declared counts to fit\n"), "line 6",
               "file ends after 2 of 6 vertices declared in the header");
  expect_error(write("s.off", "OFF\n6 1 0\n0 0 0\n1 0 0\n"), "line 2", "cannot fit");
  expect_error(write("i.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n"), "line 6",
               "face 0 uses vertex 9 but the file declares 3 vertices");
  expect_error(write("k.off", "4OFF\n"), "line 1", "not supported");
  expect_error(write("x.off", "PLY\n"), "line 1", "not an OFF file");
  std::string b = binary_off(false, false);
  expect_error(write("bt.off", b.substr(0, b.size() - 2)), "byte 11", "cannot fit");
  std::string bad = b;
  bad[11 + 12 + 48 + 8] = 9;  // index of face 0, corner 1 -> 9
  expect_error(write("bi.off", bad), "byte 79", "uses vertex 9");
}

Mesh test_mesh() {
  Mesh m;
  // A tetrahedron whose vertex 0 is split at a UV seam (vertex 4 shares its position).
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {4, 3, 2}, {1, 2, 3}};
  m.uvs = {{0, 0}, {1, 0}, {0, 1}, {0.5f, 0.5f}, {0.25f, 0.125f}};
  m.normals = vertex_normals(m.positions, m.triangles);
  m.face_labels = {0, 0, 1, 1};
  m.label_names = {"a", "b"};
  m.positions[3].x() = 0.1f;  // not a short decimal: checks exact float round trip
  return m;
}

TEST_F(MeshIoTest, RoundTripThroughEveryWriter) {
  const Mesh m = test_mesh();
  for (const char* ext : {".obj", ".ply", ".gltf", ".glb", ".OBJ"}) {
    SCOPED_TRACE(ext);
    const fs::path p = dir_ / (std::string("rt") + ext);
    write_mesh(m, p);
    const Mesh back = read_mesh(p);
    EXPECT_EQ(back.positions, m.positions);
    EXPECT_EQ(back.triangles, m.triangles);
    EXPECT_EQ(back.normals, m.normals);
    ASSERT_EQ(back.uvs.size(), m.uvs.size());
    for (std::size_t i = 0; i < m.uvs.size(); ++i) EXPECT_LT((back.uvs[i] - m.uvs[i]).norm(), 1e-6f);
    if (std::string(ext) == ".obj") {
      EXPECT_EQ(back.face_labels, m.face_labels);
      EXPECT_EQ(back.label_names, m.label_names);
    }
    const WeldedMesh w = weld(back);
    EXPECT_EQ(w.positions.size(), 4u);
    const HalfedgeMesh he(w.positions.size(), w.triangles);
    EXPECT_TRUE(he.report().is_closed());
    EXPECT_EQ(he.report().genus, 0);
  }
  // Without normals / UVs too.
  Mesh plain;
  plain.positions = m.positions;
  plain.triangles = m.triangles;
  for (const char* ext : {".obj", ".ply", ".glb"}) {
    const fs::path p = dir_ / (std::string("plain") + ext);
    write_mesh(plain, p);
    const Mesh back = read_mesh(p);
    EXPECT_EQ(back.positions, plain.positions);
    EXPECT_EQ(back.triangles, plain.triangles);
    EXPECT_FALSE(back.has_normals());
    EXPECT_FALSE(back.has_uvs());
  }
}

TEST_F(MeshIoTest, PointSetsRoundTrip) {
  Mesh pts;
  pts.positions = {{1, 2, 3}, {4, 5, 6}};
  for (const char* ext : {".obj", ".ply", ".gltf", ".glb"}) {
    SCOPED_TRACE(ext);
    const fs::path p = dir_ / (std::string("pts") + ext);
    write_mesh(pts, p);
    const Mesh back = read_mesh(p);
    EXPECT_EQ(back.positions, pts.positions);
    EXPECT_EQ(back.triangle_count(), 0u);
  }
}

TEST_F(MeshIoTest, GltfTextureReferenceSurvivesWriting) {
  Mesh m = test_mesh();
  m.base_color_texture = "skin.png";
  write_mesh(m, dir_ / "t.gltf");
  const GltfAsset a = read_gltf(dir_ / "t.gltf");
  EXPECT_EQ(a.mesh.base_color_texture, "skin.png");
  EXPECT_EQ(a.mesh_node, 0);
  EXPECT_TRUE(a.skins.empty());
  EXPECT_TRUE(a.joints.empty());
}

TEST_F(MeshIoTest, GltfMissingExternalBufferAndRequiredExtensions) {
  const std::string head = R"({"asset":{"version":"2.0"},"buffers":[{"uri":"missing.bin","byteLength":36}],)"
                           R"("bufferViews":[{"buffer":0,"byteLength":36}],)"
                           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],)"
                           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}])";
  expect_error(write("ext.gltf", head + "}"), "JSON", "missing.bin");
  write("present.bin", std::string(36, '\0'));
  std::string ok = head + "}";
  ok.replace(ok.find("missing.bin"), 11, "present.bin");
  const GltfAsset a = read_gltf(write("ok.gltf", ok));
  EXPECT_EQ(a.mesh.vertex_count(), 3u);
  EXPECT_EQ(a.mesh.triangle_count(), 1u);  // non-indexed: vertices 0 1 2
  EXPECT_EQ(a.mesh.positions[2], Vec3f::Zero());
  // Draco is decoded now (gltf_multi_mesh_test); an extension the reader does not support is
  // refused by name.
  std::string unknown = ok;
  unknown.insert(unknown.size() - 1, R"(,"extensionsRequired":["EXT_boneless_unknown"],"extensionsUsed":["EXT_boneless_unknown"])");
  expect_error(write("unknown_ext.gltf", unknown), "", "EXT_boneless_unknown");
}

TEST_F(MeshIoTest, UnsupportedExtensionsAndMissingFiles) {
  EXPECT_THROW(read_mesh(dir_ / "x.stl"), InputError);
  EXPECT_THROW(write_mesh(test_mesh(), dir_ / "x.off"), InputError);
  expect_error(dir_ / "missing.obj", "", "cannot open");
  // A writer failing leaves nothing behind.
  EXPECT_THROW(write_mesh(test_mesh(), dir_ / "no_such_folder" / "x.ply"), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "no_such_folder"));
}

TEST_F(MeshIoTest, ObjLargeGridParses) {
  // A 200 x 200 quad grid: counts and topology come out right.
  std::string s;
  const int n = 200;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) s += "v " + std::to_string(x) + " " + std::to_string(y) + " 0\n";
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int a = y * (n + 1) + x + 1;
      s += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + n + 2) + " " +
           std::to_string(a + n + 1) + "\n";
    }
  const Mesh m = read_mesh(write("grid.obj", s));
  EXPECT_EQ(m.vertex_count(), std::size_t((n + 1) * (n + 1)));
  EXPECT_EQ(m.triangle_count(), std::size_t(2 * n * n));
  const HalfedgeMesh he(m.vertex_count(), m.triangles);
  EXPECT_EQ(he.report().boundary_loops, 1u);
  EXPECT_EQ(he.report().genus, 0);
}

}  // namespace
}  // namespace boneless
