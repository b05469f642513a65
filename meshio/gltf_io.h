// glTF 2.0 scenes (.gltf with embedded or external buffers, .glb): the mesh, its skin and the
// animations, as later stages need them for ground truth. Parsing goes through tinygltf;
// every accessor is bounds-checked here (count x stride inside its bufferView, inside its
// buffer) before it is read.
//
// Conventions: matrices are column vectors (p' = M p), stored as Eigen column-major like
// glTF. Quaternions are (x, y, z, w) as in glTF. UVs keep the glTF convention (v down).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/mesh.h"
#include "meshio/mesh_file_stats.h"
#include "core/types.h"

namespace boneless {

struct GltfNode {
  std::string name;
  int parent = -1;             // -1 for a root
  std::vector<int> children;
  // Local transform: `matrix` when has_matrix, else translation * rotation * scale.
  bool has_matrix = false;
  Mat4d matrix = Mat4d::Identity();
  Vec3d translation = Vec3d::Zero();
  Eigen::Vector4d rotation = Eigen::Vector4d(0, 0, 0, 1);  // x, y, z, w
  Vec3d scale = Vec3d::Ones();
  int mesh = -1;  // glTF mesh index instantiated here, or -1
  int skin = -1;  // skin index, or -1

  // The local transform as a matrix (either form).
  Mat4d local_matrix() const;
};

struct GltfSkin {
  std::string name;
  std::vector<int> joints;                    // node indices; JOINTS_0 values index this list
  std::vector<Mat4d> inverse_bind_matrices;   // one per joint (identity when the file has none)
  int skeleton = -1;                          // node index of the skeleton root, or -1
};

enum class GltfPath { kTranslation, kRotation, kScale, kWeights };
enum class GltfInterpolation { kLinear, kStep, kCubicSpline };

struct GltfSampler {
  std::vector<float> input;   // key times in seconds, one per key
  // Key values, `components` floats per value (3 translation/scale, 4 rotation x,y,z,w,
  // morph-target count for weights). CUBICSPLINE stores in-tangent, value, out-tangent per
  // key (3 values per key), as in the file.
  std::vector<float> output;
  int components = 0;
  GltfInterpolation interpolation = GltfInterpolation::kLinear;
};

struct GltfChannel {
  int sampler = -1;  // index into the animation's samplers
  int node = -1;     // target node (-1 when the file gives none: such channels do nothing)
  GltfPath path = GltfPath::kTranslation;
};

struct GltfAnimation {
  std::string name;
  std::vector<GltfChannel> channels;
  std::vector<GltfSampler> samplers;
  float duration() const;  // largest input time over all samplers (0 when none)
};

// One mesh instance of the default scene: the node, its mesh and skin, and where its vertices
// and triangles went in GltfAsset::mesh.
struct GltfPrimitiveRange {
  int primitive = -1;  // index in the glTF mesh's primitives
  int material = -1;   // glTF material index, or -1
  std::uint32_t first_vertex = 0, vertex_count = 0;
  std::uint32_t first_triangle = 0, triangle_count = 0;
  bool draco = false;  // decoded from KHR_draco_mesh_compression
};

struct GltfMeshInstance {
  int node = -1;  // -1 for a file whose meshes no node instantiates (mesh 0 is read then)
  int mesh = -1;
  int skin = -1;  // the node's skin, or -1 (positions then carry the node's world transform)
  std::uint32_t first_vertex = 0, vertex_count = 0;
  std::vector<GltfPrimitiveRange> primitives;  // triangle primitives read, file order
};

// Where a vertex of GltfAsset::mesh came from in the file.
struct GltfVertexSource {
  int mesh = -1, primitive = -1;
  std::uint32_t vertex = 0;  // index in that primitive's attributes
};

struct GltfMaterial {
  std::string name;
  // As Mesh: the image URI relative to the file, or "embedded:<image index>" with the bytes.
  std::string base_color_texture;
  std::vector<std::uint8_t> base_color_image;
};

struct GltfAsset {
  // Every mesh instance of the default scene (each node with a mesh, reachable from the scene's
  // roots, depth first in child order; all roots when the file has no scene) merged into one
  // Mesh: instance by instance, primitive by primitive, vertices in file order. An unskinned
  // instance's positions and normals carry its node's world transform (rest pose); a skinned
  // instance's are as stored (glTF ignores the transform of a skinned mesh's node). A mesh
  // instanced twice appears twice. face_labels / label_names give the primitive (its material
  // name, else "mesh M primitive P"). Non-indexed primitives use consecutive vertices. Triangle
  // strips and fans are converted; point and line primitives are skipped (with a warning).
  // Draco-compressed primitives (KHR_draco_mesh_compression) are decoded.
  // base_color_texture: the first primitive with a base-colour texture chooses it (URI relative
  // to the file, or "embedded:<image index>" with base_color_image the encoded bytes exactly as
  // stored); every material's texture is in `materials`.
  Mesh mesh;
  MeshFileStats stats;
  std::vector<GltfMeshInstance> instances;
  std::vector<GltfVertexSource> vertex_source;  // per Mesh vertex
  std::vector<GltfMaterial> materials;          // every material of the file
  std::vector<int> label_material;              // per mesh.label_names entry: material or -1
  int meshes_read = 0;      // distinct glTF meshes among the instances
  int primitives_read = 0;  // triangle primitives read over all instances
  int skins_read = 0;       // distinct skins among the instances
  int mesh_index = -1;  // the first instance's mesh (preferring a skinned instance)
  int mesh_node = -1;   // that instance's node, or -1
  // Per Mesh vertex, empty when no instance is skinned: four indices into `skin_joints` and the
  // weights. Skinned instances: the file's JOINTS_0 mapped to their skin's entries, weights as
  // in the file (normalised integer accessors mapped to [0, 1], not renormalised). Unskinned
  // instances of a skinned scene ride rigidly on their own node: one entry (node, inverse of its
  // rest world matrix) with weight 1.
  std::vector<std::array<std::uint16_t, 4>> joints;
  std::vector<std::array<float, 4>> weights;
  // The joints that `joints` indexes: every skin of the instances, joint by joint (a single-skin
  // file's list is its skin's own), then one entry per unskinned instance.
  GltfSkin skin_joints;
  std::vector<GltfNode> nodes;
  std::vector<int> scene_roots;  // root nodes of the default scene (all roots when no scene)
  std::vector<GltfSkin> skins;
  std::vector<GltfAnimation> animations;
  std::vector<std::string> warnings;  // tinygltf warnings and skipped content

  // World (model-space) transform of node `n` in the rest pose (product of local matrices).
  Mat4d world_matrix(int n) const;
  // The instance holding Mesh vertex v (instances are contiguous), or -1 when out of range.
  int instance_of(std::uint32_t v) const;
};

// Reads a .gltf or .glb file (by extension, or by the "glTF" magic). External buffers and
// images resolve relative to the file's folder. Throws InputError naming the file and where
// (byte offset in a GLB, JSON line, or "accessor 3" / "mesh 0 primitive 1") and why: bad
// container, JSON syntax, accessor out of bounds, index past the vertex count, missing
// POSITION, attribute count mismatch, node hierarchy with cycles, a Draco stream that does not
// decode, an `extensionsRequired` entry that is not supported (named), ...
GltfAsset read_gltf(const std::filesystem::path& path);

// Same for bytes in memory: `name` is used in error messages, external buffers and images
// resolve against `folder`; `expect_glb` refuses bytes without the GLB magic.
GltfAsset parse_gltf(std::string_view bytes, const std::string& name, const std::filesystem::path& folder,
                     bool expect_glb = false);

// Writes one mesh as one node + one triangle primitive: POSITION (with min/max), NORMAL and
// TEXCOORD_0 when present, uint32 indices; a material with the base-colour texture: the image
// bytes in a buffer view when base_color_image is non-empty (read back as "embedded:0"), else
// the URI when base_color_texture is a path (not "embedded:..."). ".glb" writes a binary container,
// ".gltf" JSON with the buffer embedded as a base64 data URI. Face labels are not written.
// Written through write_file_atomically; throws InputError on I/O failure.
void write_gltf(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace boneless
