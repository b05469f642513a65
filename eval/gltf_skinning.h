// Ground truth from a skinned, animated glTF character: animation channels sampled with the
// interpolation each sampler asks for, node transforms composed along the hierarchy, and linear
// blend skinning as the glTF 2.0 specification defines it (section 3.7.3, "Skins", and 3.11,
// "Animations"):
//   - jointMatrix_j = world(joint_j) * inverseBindMatrix_j; a skinned vertex is
//     sum_k w_k * jointMatrix_{J_k} * v, weights normalised to sum to one (files such as
//     CesiumMan and RiggedFigure store sums slightly off one);
//   - the transform of the node that instantiates the skinned mesh is NOT applied;
//   - LINEAR interpolates translation/scale linearly and rotations by slerp, STEP holds the
//     previous key, CUBICSPLINE is a cubic Hermite spline with tangents scaled by the key
//     interval; times before the first key or after the last are clamped.
// Morph-target weights are not evaluated (the files we use have none; such channels are ignored).
#pragma once

#include <span>
#include <vector>

#include "meshio/gltf_io.h"
#include "core/types.h"

namespace boneless::eval {

// Value of `sampler` at time t (seconds), `sampler.components` numbers. `rotation` selects
// slerp for LINEAR and normalises the result of every interpolation (quaternions x, y, z, w).
// The caller guarantees a consistent sampler (output size = keys * components, x3 for
// CUBICSPLINE); BONELESS_ASSERT otherwise. An empty sampler returns an empty vector.
std::vector<double> sample_sampler(const GltfSampler& sampler, double t, bool rotation);

// Local matrix of every node at time t of animation `animation` (-1: no animation, the nodes'
// own transforms). Channels override the targeted node's translation, rotation or scale; a node
// given as a matrix is decomposed into TRS first when a channel targets it.
// Throws InputError(file, "animation N", ...) for an animation index out of range or a channel
// whose sampler or node is out of range or whose value size does not match its path.
std::vector<Mat4d> animated_local_matrices(const GltfAsset& asset, int animation, double t,
                                           const std::string& file = "");

// World matrices from local ones (parents before children not required). local.size() must equal
// asset.nodes.size() (BONELESS_ASSERT).
std::vector<Mat4d> world_matrices(const GltfAsset& asset, std::span<const Mat4d> local);

// A skinned character ready to be posed: every mesh instance of the scene (GltfAsset: skinned
// instances through their skins, unskinned ones riding rigidly on their nodes, all through the
// combined joint table GltfAsset::skin_joints), weights normalised.
class SkinnedCharacter {
 public:
  // Throws InputError(file, ...) when the asset has no skinned mesh instance (no JOINTS_0/WEIGHTS_0
  // or no skin on any mesh node), or a joint index with a non-zero weight is past the joints.
  explicit SkinnedCharacter(const GltfAsset& asset, const std::string& file = "");

  // Skinned positions (file vertex order) for the given world matrices of all nodes. Vertices
  // whose weights are all zero keep their instance node's world transform (spec: undefined; this
  // keeps them with the character).
  std::vector<Vec3f> skin(std::span<const Mat4d> world) const;

  // Skinned positions at time t of `animation` (-1: the nodes' rest transforms).
  std::vector<Vec3f> pose(int animation, double t) const;

  // First and last key time over all samplers of `animation` (0, 0 when it has none).
  std::pair<double, double> time_range(int animation) const;

  const GltfAsset& asset() const { return asset_; }
  int skin_index() const { return skin_; }  // the first skinned instance's skin
  // The joint table GltfAsset::joints indexes (every skin of the scene combined).
  // The combined joint table read_gltf builds; an asset put together without one (a single skin)
  // uses the mesh node's own skin.
  const GltfSkin& joint_table() const {
    return asset_.skin_joints.joints.empty() ? asset_.skins[std::size_t(skin_)] : asset_.skin_joints;
  }
  // Weights after normalisation, per vertex.
  const std::vector<std::array<float, 4>>& weights() const { return weights_; }

 private:
  const GltfAsset& asset_;
  std::string file_;
  int skin_ = -1;
  std::vector<std::array<float, 4>> weights_;
  std::vector<int> vertex_node_;  // per vertex: its instance's node
};

}  // namespace boneless::eval
