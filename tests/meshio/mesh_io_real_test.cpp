// Every staged mesh with faces loads, and agrees with ../shared/data/MANIFEST.md sections 4-6
// (label `real`; each file skips with a message where it is absent). Plus the glTF skins and
// animations of section 3, and round trips of real meshes through every writer.
//
// How the MANIFEST's inspector counted (checked against an independent script): V and F are
// the file's vertex and polygon records; boundary loops are the connected components of the
// graph of boundary edges (edges on exactly one face); components are vertex-connected; all
// on the file's own vertex indices (no welding: elephant-with-holes, teapot and cow have
// coincident vertices that are distinct in the file). Where a mesh has non-manifold
// vertices, HalfedgeMesh's loop and component counts are finer (a pinched loop is two
// loops); the test states both.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <unistd.h>

#include "meshio/gltf_io.h"
#include "core/halfedge.h"
#include "meshio/mesh_io.h"
#include "meshio/obj_io.h"
#include "meshio/off_io.h"
#include "meshio/ply_io.h"
#include "support/test_data.h"

namespace boneless {
namespace {

constexpr long kNoChi = 1L << 40;

struct Expected {
  const char* path;
  std::size_t vertices, faces, triangles, boundary_edges, boundary_loops, components;
  int genus;  // -1: "n/a" in the MANIFEST (then chi is given)
  long chi;
  std::size_t unreferenced, non_manifold_edges;
  std::array<float, 3> bbox_min, bbox_max;
};

// Copied from MANIFEST.md sections 4, 5, 6: every staged file that has faces. `triangles` is
// the sum of (k - 2) x (number of k-gons) from the n-gon decomposition.
const Expected kManifest[] = {
    {"meshes/cgal/armadillo.off", 26002, 52000, 52000, 0, 0, 1, 0, kNoChi, 0, 0, {-63.5004,-54.2018,-57.7043}, {63.5176,97.1076,57.7187}},
    {"meshes/cgal/cactus.off", 620, 1236, 1236, 0, 0, 1, 0, kNoChi, 0, 0, {-0.3633,-0.7287,-0.1097}, {0.3783,0.5198,0.1101}},
    {"meshes/cgal/camel.off", 9770, 19536, 19536, 0, 0, 1, 0, kNoChi, 0, 0, {-0.1529,-0.4893,-0.5}, {0.1529,0.4893,0.5}},
    {"meshes/cgal/double-torus-example.off", 231, 220, 466, 0, 0, 1, 2, kNoChi, 0, 0, {-5.8483,-3.7842,-1.5863}, {3.4197,4.0699,3.2455}},
    {"meshes/common-3d-test-models/horse.ply", 48485, 96966, 96966, 0, 0, 1, 0, kNoChi, 0, 0, {-0.042,-0.0917,-0.0764}, {0.042,0.0917,0.0764}},
    {"meshes/common-3d-test-models/spot_triangulated.obj", 2930, 5856, 5856, 0, 0, 1, 0, kNoChi, 0, 0, {-0.4716,-0.7368,-0.6689}, {0.4716,0.9536,1.049}},
    {"meshes/common-3d-test-models/teapot.obj", 3644, 6320, 6320, 1036, 10, 4, -1, -34, 0, 0, {-3.0,0.0,-2.0}, {3.434,3.15,2.0}},
    {"meshes/libigl-tutorial-data/camelhead.off", 11381, 22704, 22704, 56, 1, 1, 0, kNoChi, 0, 0, {-0.2618,-0.3295,-0.5321}, {0.2618,0.2022,0.4679}},
    {"meshes/libigl-tutorial-data/decimated-knight.off", 502, 1000, 1000, 0, 0, 1, 0, kNoChi, 0, 0, {0.2284,0.0513,0.3604}, {0.7716,0.9502,0.6355}},
    {"meshes/libigl-tutorial-data/elephant.obj", 6034, 12064, 12064, 0, 0, 1, 0, kNoChi, 0, 0, {-56.2905,-2.8474,-26.2718}, {56.5965,124.8782,47.732}},
    {"meshes/libigl-tutorial-data/fertility.off", 4494, 9000, 9000, 0, 0, 1, 4, kNoChi, 0, 0, {-75.6563,-76.5288,-36.815}, {123.535,67.7828,36.4514}},
    {"meshes/pmp/fairing-cross.off", 4983, 9762, 9762, 208, 4, 1, 0, kNoChi, 0, 0, {-1.0,-1.0,-0.9824}, {4.0,4.0,0.9824}},
    {"meshes/sumner-deftransfer/cat-01.obj", 7207, 14410, 14410, 0, 0, 1, 0, kNoChi, 0, 0, {-0.0863,-0.0134,-0.4093}, {0.1214,0.2521,0.3207}},
    {"meshes/sumner-deftransfer/cat-reference.obj", 7207, 14410, 14410, 0, 0, 1, 0, kNoChi, 0, 0, {-0.0731,0.0009,-0.4622}, {0.0712,0.3822,0.3499}},
    {"meshes/sumner-deftransfer/horse-reference.obj", 8431, 16843, 16843, 19, 2, 1, 0, kNoChi, 0, 0, {-0.125,-0.005,-0.5474}, {0.1248,0.899,0.484}},
    {"meshes/sumner-deftransfer/lion-reference.obj", 5000, 9996, 9996, 0, 0, 1, 0, kNoChi, 0, 0, {-0.1299,0.0068,-0.5741}, {0.1299,0.4623,0.386}},
    {"meshes/cgal/bones.off", 2154, 4204, 4204, 0, 0, 26, -1, 52, 0, 0, {-5.6332,-1.8604,-2.125}, {5.6332,1.8604,2.1257}},
    {"meshes/cgal/bull.off", 6200, 12396, 12396, 0, 0, 1, 0, kNoChi, 0, 0, {-0.5,-0.3405,-0.4007}, {0.5,0.3405,0.4007}},
    {"meshes/cgal/lion.off", 7529, 14859, 14859, 205, 5, 1, 0, kNoChi, 0, 0, {-0.3712,-0.4755,-0.5}, {0.3712,0.4755,0.5}},
    {"meshes/common-3d-test-models/homer.obj", 6002, 12000, 12000, 0, 0, 1, 0, kNoChi, 0, 0, {0.2625,0.1562,0.3558}, {0.7358,0.9966,0.6289}},
    {"meshes/common-3d-test-models/spot_control_mesh.obj", 188, 180, 372, 0, 0, 1, 0, kNoChi, 0, 0, {-0.586,-0.7591,-0.6962}, {0.586,0.984,1.0778}},
    {"meshes/common-3d-test-models/woody.obj", 694, 1267, 1267, 119, 1, 1, 0, kNoChi, 0, 0, {0.5,-0.5,0.0}, {348.5,403.5,0.0}},
    {"meshes/libigl-tutorial-data/bump-domain.obj", 4172, 8058, 8058, 284, 1, 1, 0, kNoChi, 0, 0, {-1.1,-1.1,0.0}, {1.1,1.1,0.0}},
    {"meshes/libigl-tutorial-data/bumpy.off", 1250, 2496, 2496, 0, 0, 1, 0, kNoChi, 0, 0, {-4.3785,-4.3785,-4.3785}, {4.3785,4.3785,4.3785}},
    {"meshes/libigl-tutorial-data/bunny.off", 3485, 6966, 6966, 0, 0, 1, 0, kNoChi, 0, 0, {-0.0948,0.033,-0.062}, {0.061,0.1874,0.0588}},
    {"meshes/libigl-tutorial-data/cow.off", 2762, 5520, 5520, 0, 0, 1, 0, kNoChi, 0, 0, {-0.5222,-0.3198,-0.1701}, {0.5222,0.3198,0.1701}},
    {"meshes/sumner-deftransfer/lion-01.obj", 5000, 9996, 9996, 0, 0, 1, 0, kNoChi, 0, 0, {-0.1299,0.1538,-0.5047}, {0.1349,0.4888,0.3405}},
    {"meshes/cgal/elephant-with-holes.off", 2798, 4463, 4463, 1353, 106, 1, 3, kNoChi, 0, 0, {-0.3602,-0.5,-0.3015}, {0.3602,0.5,0.3015}},
    {"scans/stanford-bunny/bun000_meshlab.obj", 40256, 79312, 79312, 1186, 3, 1, -1, -4, 11, 0, {-0.0948,0.0357,-0.0587}, {0.061,0.1879,0.0587}},
    {"scans/stanford-bunny/reconstruction/bun_zipper.ply", 35947, 69451, 69451, 223, 5, 1, 0, kNoChi, 1113, 0, {-0.0947,0.033,-0.0619}, {0.061,0.1873,0.0588}},
    {"scans/stanford-bunny/reconstruction/bun_zipper_res4.ply", 453, 948, 948, 26, 4, 1, -1, 38, 0, 70, {-0.0931,0.0336,-0.0566}, {0.0582,0.1819,0.0578}},
    {"meshes/cgal/blobby_3cc.off", 1820, 3417, 3417, 219, 4, 3, -1, 2, 0, 0, {-0.4909,-0.225,-0.1986}, {0.3207,0.2349,0.2001}},
    {"meshes/cgal/head.off", 1487, 2918, 2918, 58, 3, 1, 0, kNoChi, 0, 0, {-7.2868,-0.054,-4.5587}, {6.7085,17.36,4.5703}},
    {"meshes/cgal/pig.off", 468, 891, 891, 55, 7, 1, 0, kNoChi, 0, 0, {-0.2854,-0.2381,-0.5017}, {0.2848,0.2388,0.5016}},
    {"scans/pmp/hemisphere.off", 1861, 3600, 3600, 120, 1, 1, 0, kNoChi, 0, 0, {-0.9952,-0.9952,0.098}, {0.9952,0.9952,1.0}},
    {"scans/pmp/hole_capsule.off", 89, 76, 152, 28, 3, 1, 0, kNoChi, 0, 0, {-0.9375,-0.9375,-1.0}, {0.9375,0.9375,0.8785}},
    {"human/makehuman_base.obj", 19158, 18486, 36972, 784, 28, 154, -1, 280, 0, 0, {-4.9732,-8.4488,-1.1034}, {4.9732,8.4967,3.2564}},
    {"meshes/cgal/man.off", 17495, 34986, 34986, 0, 0, 1, 0, kNoChi, 0, 0, {-0.2109,-0.1482,-0.5}, {0.2109,0.1482,0.5}},
};

Mesh read_with_stats(const std::filesystem::path& path, MeshFileStats& stats) {
  const std::string ext = path.extension().string();
  if (ext == ".obj") return read_obj(path, &stats);
  if (ext == ".ply") return read_ply(path, &stats);
  return read_off(path, &stats);
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

// Connected components of the boundary-edge graph (edges on exactly one triangle).
std::size_t boundary_edge_graph_components(std::size_t nv, const std::vector<Tri>& tris) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_faces;
  for (const Tri& t : tris)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      ++edge_faces[{std::min(a, b), std::max(a, b)}];
    }
  UnionFind uf(nv);
  std::vector<char> on(nv, 0);
  for (const auto& [e, n] : edge_faces)
    if (n == 1) {
      uf.unite(e.first, e.second);
      on[e.first] = on[e.second] = 1;
    }
  std::size_t count = 0;
  for (std::uint32_t v = 0; v < nv; ++v) count += on[v] && uf.find(v) == v;
  return count;
}

std::size_t vertex_connected_components(std::size_t nv, const std::vector<Tri>& tris) {
  UnionFind uf(nv);
  std::vector<char> used(nv, 0);
  for (const Tri& t : tris) {
    uf.unite(t[0], t[1]);
    uf.unite(t[1], t[2]);
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  std::size_t count = 0;
  for (std::uint32_t v = 0; v < nv; ++v) count += used[v] && uf.find(v) == v;
  return count;
}

class ManifestMesh : public ::testing::TestWithParam<Expected> {};

TEST_P(ManifestMesh, LoadsAndAgreesWithManifest) {
  const Expected& e = GetParam();
  BONELESS_REQUIRE_DATA(e.path);
  MeshFileStats stats;
  const Mesh mesh = read_with_stats(test::data_file(e.path), stats);
  EXPECT_EQ(stats.file_vertices, e.vertices);
  EXPECT_EQ(stats.file_faces, e.faces);
  EXPECT_EQ(stats.degenerate_faces, 0u);
  EXPECT_EQ(mesh.triangle_count(), e.triangles);
  EXPECT_GE(mesh.vertex_count(), e.vertices);  // OBJ seams split vertices

  const BoundingBox box = bounding_box(mesh.positions);
  for (int k = 0; k < 3; ++k) {
    // The MANIFEST rounds to 4 decimals.
    EXPECT_NEAR(box.min[k], e.bbox_min[k], 6e-5 + 1e-6 * std::abs(e.bbox_min[k])) << "axis " << k;
    EXPECT_NEAR(box.max[k], e.bbox_max[k], 6e-5 + 1e-6 * std::abs(e.bbox_max[k])) << "axis " << k;
  }

  // Topology on the file's own vertex indices.
  std::vector<Tri> file_tris = mesh.triangles;
  for (Tri& t : file_tris)
    for (std::uint32_t& v : t) v = stats.file_vertex_of[v];
  const HalfedgeMesh he(stats.file_vertices, file_tris);
  const TopologyReport& r = he.report();
  EXPECT_EQ(r.vertices, e.vertices);
  EXPECT_EQ(r.unreferenced_vertices, e.unreferenced);
  EXPECT_EQ(r.boundary_edges, e.boundary_edges);
  EXPECT_EQ(r.non_manifold_edges, e.non_manifold_edges);
  EXPECT_EQ(boundary_edge_graph_components(stats.file_vertices, file_tris), e.boundary_loops);
  EXPECT_EQ(vertex_connected_components(stats.file_vertices, file_tris), e.components);
  if (e.genus >= 0) {
    ASSERT_TRUE(r.genus.has_value());
    EXPECT_EQ(*r.genus, e.genus);
  } else {
    EXPECT_FALSE(r.genus.has_value());
    EXPECT_EQ(r.euler_characteristic, e.chi);
  }
  if (r.is_manifold()) {
    // Without pinched vertices HalfedgeMesh's own counts are the MANIFEST's.
    EXPECT_EQ(r.boundary_loops, e.boundary_loops);
    EXPECT_EQ(r.components, e.components);
  } else {
    std::cout << "[ note ] " << e.path << ": " << r.non_manifold_vertices << " non-manifold vertices; HalfedgeMesh counts "
              << r.boundary_loops << " boundary loops and " << r.components
              << " edge-connected components where the MANIFEST counts " << e.boundary_loops << " and " << e.components
              << "\n";
  }
  // read_mesh gives the same mesh as the format reader.
  const Mesh again = read_mesh(test::data_file(e.path));
  EXPECT_EQ(again.triangles, mesh.triangles);
}

std::string test_name(const ::testing::TestParamInfo<Expected>& info) {
  std::string s = info.param.path;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Manifest, ManifestMesh, ::testing::ValuesIn(kManifest), test_name);

TEST(RealMeshIo, RangeGridPlyLoadsAsPointSet) {
  const std::pair<const char*, std::size_t> files[] = {{"scans/stanford-bunny/data/bun000.ply", 40256},
                                                       {"scans/stanford-bunny/data/bun045.ply", 40097},
                                                       {"scans/stanford-bunny/data/bun090.ply", 30379}};
  BONELESS_REQUIRE_DATA("scans/stanford-bunny/data");
  for (auto [path, nv] : files) {
    const Mesh m = read_mesh(test::data_file(path));
    EXPECT_EQ(m.vertex_count(), nv) << path;
    EXPECT_EQ(m.triangle_count(), 0u) << path;
  }
}

TEST(RealMeshIo, ObjWithUvSeamsKeepsFileOrder) {
  BONELESS_REQUIRE_DATA("meshes/common-3d-test-models/spot_triangulated.obj");
  MeshFileStats stats;
  const Mesh m = read_obj(test::data_file("meshes/common-3d-test-models/spot_triangulated.obj"), &stats);
  ASSERT_TRUE(m.has_uvs());
  // 3225 vt records; each Mesh vertex is a distinct (v, vt) pair, the first 2930 in v order.
  EXPECT_GT(m.vertex_count(), 2930u);
  for (std::uint32_t v = 0; v < 2930; ++v) ASSERT_EQ(stats.file_vertex_of[v], v);
  const WeldedMesh w = weld(m);
  EXPECT_EQ(w.positions.size(), 2930u);
  const HalfedgeMesh he(w.positions.size(), w.triangles);
  EXPECT_TRUE(he.report().is_closed());
  EXPECT_EQ(he.report().genus, 0);
}

TEST(RealMeshIo, MakeHumanGroupsBecomeLabels) {
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  const Mesh m = read_mesh(test::data_file("human/makehuman_base.obj"));
  ASSERT_EQ(m.face_labels.size(), m.triangle_count());
  auto body = std::find(m.label_names.begin(), m.label_names.end(), "body");
  ASSERT_NE(body, m.label_names.end());
  const std::uint32_t body_label = std::uint32_t(body - m.label_names.begin());
  // MANIFEST: group "body" = 13,378 quads, closed genus 0.
  std::vector<Tri> body_tris;
  for (std::size_t f = 0; f < m.triangle_count(); ++f)
    if (m.face_labels[f] == body_label) body_tris.push_back(m.triangles[f]);
  EXPECT_EQ(body_tris.size(), 2u * 13378u);
  Mesh body_mesh;
  body_mesh.positions = m.positions;
  body_mesh.triangles = body_tris;
  const WeldedMesh w = weld(body_mesh);
  const HalfedgeMesh he(w.positions.size(), w.triangles);
  EXPECT_EQ(he.report().vertices - he.report().unreferenced_vertices, 13380u);
  EXPECT_TRUE(he.report().is_closed());
  EXPECT_EQ(he.report().genus, 0);
}

void expect_skin_consistent(const GltfAsset& a, bool weights_sum_to_one = true) {
  ASSERT_GE(a.mesh_node, 0);
  const int skin = a.nodes[std::size_t(a.mesh_node)].skin;
  ASSERT_GE(skin, 0);
  const GltfSkin& s = a.skins[std::size_t(skin)];
  ASSERT_EQ(a.joints.size(), a.mesh.vertex_count());
  ASSERT_EQ(a.weights.size(), a.mesh.vertex_count());
  ASSERT_EQ(s.inverse_bind_matrices.size(), s.joints.size());
  for (std::size_t v = 0; v < a.joints.size(); ++v) {
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      sum += a.weights[v][std::size_t(k)];
      EXPECT_GE(a.weights[v][std::size_t(k)], 0.0f);
      if (a.weights[v][std::size_t(k)] > 0) {
        EXPECT_LT(a.joints[v][std::size_t(k)], s.joints.size());
      }
    }
    // Weights should sum to 1, but CesiumMan (COLLADA2GLTF, cut to 4 influences) has sums
    // down to 0.19: the reader keeps the file's values, callers renormalise.
    if (weights_sum_to_one) {
      EXPECT_NEAR(sum, 1.0f, 2e-3f) << "vertex " << v;
    } else {
      EXPECT_GT(sum, 0.0f) << "vertex " << v;
      EXPECT_LT(sum, 1.002f) << "vertex " << v;
    }
  }
  for (const Mat4d& m : s.inverse_bind_matrices) {
    EXPECT_NEAR(m(3, 3), 1.0, 1e-6);
    EXPECT_NEAR(m.row(3).head<3>().norm(), 0.0, 1e-6);
    EXPECT_GT(std::abs(m.topLeftCorner<3, 3>().determinant()), 1e-12);
  }
  for (const GltfAnimation& anim : a.animations) {
    EXPECT_GT(anim.duration(), 0.0f);
    for (const GltfChannel& c : anim.channels) {
      ASSERT_GE(c.node, 0);
      ASSERT_LT(std::size_t(c.node), a.nodes.size());
      const GltfSampler& sm = anim.samplers[std::size_t(c.sampler)];
      EXPECT_EQ(sm.components, c.path == GltfPath::kRotation ? 4 : 3);
      EXPECT_FALSE(sm.input.empty());
    }
  }
}

// In these files the rest pose is the bind pose: for every joint,
// inverse(world(mesh node)) * world(joint) * inverse_bind_matrix = identity. This checks node
// TRS / matrix decoding, the parent chain and the column-major inverse bind matrices.
// (SimpleSkin's bind pose differs from its rest pose, so it is not in the list.)
TEST(RealMeshIo, RestPoseIsBindPose) {
  BONELESS_REQUIRE_DATA("gltf");
  for (const char* f : {"gltf/Fox.glb", "gltf/CesiumMan.glb", "gltf/RiggedSimple.glb"}) {
    SCOPED_TRACE(f);
    if (!std::filesystem::exists(test::data_file(f))) {
      std::cout << "[ skip ] real data not found: " << test::data_file(f) << "\n";
      continue;
    }
    const GltfAsset a = read_gltf(test::data_file(f));
    ASSERT_GE(a.mesh_node, 0);
    const Mat4d to_mesh = a.world_matrix(a.mesh_node).inverse();
    const GltfSkin& s = a.skins.at(std::size_t(a.nodes[std::size_t(a.mesh_node)].skin));
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
      const Mat4d m = to_mesh * a.world_matrix(s.joints[j]) * s.inverse_bind_matrices[j];
      EXPECT_LT((m - Mat4d::Identity()).cwiseAbs().maxCoeff(), 1e-4) << "joint " << j;
    }
  }
}

TEST(RealMeshIo, FoxGlbSkinAnimationsAndSeams) {
  BONELESS_REQUIRE_DATA("gltf/Fox.glb");
  const GltfAsset a = read_gltf(test::data_file("gltf/Fox.glb"));
  EXPECT_EQ(a.nodes.size(), 26u);
  EXPECT_EQ(a.mesh.vertex_count(), 1728u);  // non-indexed: 3 vertices per triangle
  EXPECT_EQ(a.mesh.triangle_count(), 576u);
  EXPECT_TRUE(a.mesh.has_uvs());
  EXPECT_EQ(a.mesh.base_color_texture, "embedded:0");
  ASSERT_EQ(a.skins.size(), 1u);
  EXPECT_EQ(a.skins[0].joints.size(), 24u);
  ASSERT_EQ(a.animations.size(), 3u);
  EXPECT_EQ(a.animations[0].name, "Survey");
  EXPECT_EQ(a.animations[1].name, "Walk");
  EXPECT_EQ(a.animations[2].name, "Run");
  for (const GltfAnimation& anim : a.animations) EXPECT_EQ(anim.channels.size(), 21u);
  expect_skin_consistent(a);
  const WeldedMesh w = weld(a.mesh);
  EXPECT_EQ(w.positions.size(), 290u);
  const HalfedgeMesh he(w.positions.size(), w.triangles);
  EXPECT_TRUE(he.report().is_closed());
  EXPECT_EQ(he.report().components, 1u);
}

TEST(RealMeshIo, FoxSeparateResolvesExternalBuffer) {
  BONELESS_REQUIRE_DATA("gltf/Fox_separate/Fox.gltf");
  BONELESS_REQUIRE_DATA("gltf/Fox.glb");
  const GltfAsset sep = read_gltf(test::data_file("gltf/Fox_separate/Fox.gltf"));
  const GltfAsset glb = read_gltf(test::data_file("gltf/Fox.glb"));
  EXPECT_EQ(sep.mesh.base_color_texture, "Texture.png");
  ASSERT_EQ(sep.mesh.vertex_count(), glb.mesh.vertex_count());
  EXPECT_EQ(sep.mesh.positions, glb.mesh.positions);
  EXPECT_EQ(sep.mesh.triangles, glb.mesh.triangles);
  EXPECT_EQ(sep.joints, glb.joints);
  ASSERT_EQ(sep.animations.size(), glb.animations.size());
  EXPECT_EQ(sep.animations[1].samplers[0].output, glb.animations[1].samplers[0].output);
}

TEST(RealMeshIo, CesiumManAndRiggedSimpleAndSimpleSkin) {
  struct Case {
    const char* path;
    std::size_t nodes, vertices, triangles, joints, channels;
    bool weights_sum_to_one;
  };
  BONELESS_REQUIRE_DATA("gltf");
  const Case cases[] = {{"gltf/CesiumMan.glb", 22, 3273, 4672, 19, 57, false},
                        {"gltf/RiggedSimple.glb", 5, 96, 188, 2, 6, true},
                        {"gltf/SimpleSkin_simple_skin.gltf", 3, 10, 8, 2, 1, true}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path);
    if (!std::filesystem::exists(test::data_file(c.path))) {
      std::cout << "[ skip ] real data not found: " << test::data_file(c.path) << "\n";
      continue;
    }
    const GltfAsset a = read_gltf(test::data_file(c.path));
    EXPECT_EQ(a.nodes.size(), c.nodes);
    EXPECT_EQ(a.mesh.vertex_count(), c.vertices);
    EXPECT_EQ(a.mesh.triangle_count(), c.triangles);
    ASSERT_EQ(a.skins.size(), 1u);
    EXPECT_EQ(a.skins[0].joints.size(), c.joints);
    ASSERT_EQ(a.animations.size(), 1u);
    EXPECT_EQ(a.animations[0].channels.size(), c.channels);
    expect_skin_consistent(a, c.weights_sum_to_one);
  }
}

// Every writer preserves geometry and connectivity of real meshes (normals: horse; UV seams:
// spot; glTF non-indexed with UVs: Fox).
TEST(RealMeshIo, RoundTripThroughEveryWriter) {
  const char* files[] = {"meshes/common-3d-test-models/horse.ply", "meshes/common-3d-test-models/spot_triangulated.obj",
                         "gltf/Fox.glb", "meshes/cgal/double-torus-example.off"};
  BONELESS_REQUIRE_DATA("meshes");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("boneless_real_rt_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* f : files) {
    if (!std::filesystem::exists(test::data_file(f))) continue;
    const Mesh m = read_mesh(test::data_file(f));
    for (const char* ext : {".obj", ".ply", ".gltf", ".glb"}) {
      SCOPED_TRACE(std::string(f) + " -> " + ext);
      const std::filesystem::path out = dir / (std::string("rt") + ext);
      write_mesh(m, out);
      const Mesh back = read_mesh(out);
      ASSERT_EQ(back.vertex_count(), m.vertex_count());
      EXPECT_EQ(back.positions, m.positions);
      EXPECT_EQ(back.triangles, m.triangles);
      EXPECT_EQ(back.normals, m.normals);
      ASSERT_EQ(back.uvs.size(), m.uvs.size());
      for (std::size_t i = 0; i < m.uvs.size(); ++i) ASSERT_LT((back.uvs[i] - m.uvs[i]).norm(), 1e-6f);
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace boneless
