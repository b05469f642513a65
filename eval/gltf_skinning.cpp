// glTF 2.0 animation sampling and linear blend skinning (specification sections 3.7.3 "Skins",
// 3.11 "Animations", Appendix C "Interpolation"). Ground truth for the accuracy harness of the
// chapter 6 method (dissertation chapter 6 compares against skinned characters in Table 6.3).
#include "eval/gltf_skinning.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace boneless::eval {

namespace {

int path_components(GltfPath p) {
  switch (p) {
    case GltfPath::kTranslation:
    case GltfPath::kScale: return 3;
    case GltfPath::kRotation: return 4;
    case GltfPath::kWeights: return -1;
  }
  return -1;
}

void normalise_quat(std::vector<double>& q) {
  double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0)
    for (double& x : q) x /= n;
  else
    q = {0, 0, 0, 1};
}

struct Trs {
  Vec3d t = Vec3d::Zero();
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  Vec3d s = Vec3d::Ones();
};

Trs node_trs(const GltfNode& n) {
  Trs trs;
  if (n.has_matrix) {
    Eigen::Affine3d a(n.matrix);
    Mat3d rot, scl;
    a.computeRotationScaling(&rot, &scl);
    trs.t = a.translation();
    trs.r = Eigen::Quaterniond(rot);
    trs.s = scl.diagonal();
  } else {
    trs.t = n.translation;
    trs.r = Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    trs.s = n.scale;
  }
  if (trs.r.norm() > 0) trs.r.normalize();
  return trs;
}

Mat4d trs_matrix(const Trs& trs) {
  Eigen::Affine3d a = Eigen::Translation3d(trs.t) * trs.r * Eigen::Scaling(trs.s);
  return a.matrix();
}

}  // namespace

std::vector<double> sample_sampler(const GltfSampler& s, double t, bool rotation) {
  const std::size_t keys = s.input.size();
  const std::size_t c = std::size_t(std::max(s.components, 0));
  if (keys == 0 || c == 0) return {};
  const bool cubic = s.interpolation == GltfInterpolation::kCubicSpline;
  const std::size_t per_key = cubic ? 3 * c : c;
  BONELESS_ASSERT(s.output.size() == keys * per_key, "sampler output size does not match its keys");
  // Value (not tangent) of key k.
  auto value = [&](std::size_t k) {
    const float* p = s.output.data() + k * per_key + (cubic ? c : 0);
    return std::vector<double>(p, p + c);
  };
  std::vector<double> out;
  if (t <= s.input.front() || keys == 1) {
    out = value(0);
  } else if (t >= s.input.back()) {
    out = value(keys - 1);
  } else {
    // Key interval [k, k+1) containing t.
    std::size_t k = std::size_t(std::upper_bound(s.input.begin(), s.input.end(), float(t)) - s.input.begin());
    k = std::min(std::max<std::size_t>(k, 1), keys - 1) - 1;
    const double t0 = s.input[k], t1 = s.input[k + 1];
    const double td = t1 - t0;
    const double u = td > 0 ? std::clamp((t - t0) / td, 0.0, 1.0) : 0.0;
    switch (s.interpolation) {
      case GltfInterpolation::kStep:
        out = value(k);
        break;
      case GltfInterpolation::kLinear: {
        std::vector<double> a = value(k), b = value(k + 1);
        if (rotation && c == 4) {
          Eigen::Quaterniond qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
          qa.normalize();
          qb.normalize();
          Eigen::Quaterniond q = qa.slerp(u, qb);  // shortest path, as the specification's slerp
          out = {q.x(), q.y(), q.z(), q.w()};
        } else {
          out.resize(c);
          for (std::size_t i = 0; i < c; ++i) out[i] = a[i] + u * (b[i] - a[i]);
        }
        break;
      }
      case GltfInterpolation::kCubicSpline: {
        // Appendix C: p(u) = h00 v_k + h10 td b_k + h01 v_{k+1} + h11 td a_{k+1}, with b_k the
        // out-tangent of key k and a_{k+1} the in-tangent of key k+1.
        const float* pk = s.output.data() + k * per_key;
        const float* pk1 = s.output.data() + (k + 1) * per_key;
        const double u2 = u * u, u3 = u2 * u;
        const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
        out.resize(c);
        for (std::size_t i = 0; i < c; ++i) {
          const double vk = pk[c + i], bk = pk[2 * c + i];
          const double vk1 = pk1[c + i], ak1 = pk1[i];
          out[i] = h00 * vk + h10 * td * bk + h01 * vk1 + h11 * td * ak1;
        }
        break;
      }
    }
  }
  if (rotation && c == 4) normalise_quat(out);
  return out;
}

std::vector<Mat4d> animated_local_matrices(const GltfAsset& asset, int animation, double t,
                                           const std::string& file) {
  std::vector<Trs> trs;  // animated nodes only
  std::vector<char> touched(asset.nodes.size(), 0);
  std::vector<Mat4d> local(asset.nodes.size());
  for (std::size_t n = 0; n < asset.nodes.size(); ++n) local[n] = asset.nodes[n].local_matrix();
  if (animation < 0) return local;
  if (std::size_t(animation) >= asset.animations.size())
    throw InputError(file, "animation " + std::to_string(animation),
                     "no such animation (the file has " + std::to_string(asset.animations.size()) + ")");
  const GltfAnimation& anim = asset.animations[std::size_t(animation)];
  trs.resize(asset.nodes.size());
  const std::string where = "animation " + std::to_string(animation);
  for (std::size_t ci = 0; ci < anim.channels.size(); ++ci) {
    const GltfChannel& ch = anim.channels[ci];
    if (ch.node < 0 || ch.path == GltfPath::kWeights) continue;  // no target / morph weights
    if (std::size_t(ch.node) >= asset.nodes.size())
      throw InputError(file, where + " channel " + std::to_string(ci), "target node out of range");
    if (ch.sampler < 0 || std::size_t(ch.sampler) >= anim.samplers.size())
      throw InputError(file, where + " channel " + std::to_string(ci), "sampler out of range");
    const GltfSampler& s = anim.samplers[std::size_t(ch.sampler)];
    const int comps = path_components(ch.path);
    const std::size_t per_key =
        std::size_t(std::max(s.components, 0)) * (s.interpolation == GltfInterpolation::kCubicSpline ? 3 : 1);
    if (s.components != comps || s.output.size() != s.input.size() * per_key)
      throw InputError(file, where + " channel " + std::to_string(ci),
                       "sampler values do not match the channel's path");
    if (s.input.empty()) continue;
    const std::size_t n = std::size_t(ch.node);
    if (!touched[n]) {
      trs[n] = node_trs(asset.nodes[n]);
      touched[n] = 1;
    }
    std::vector<double> v = sample_sampler(s, t, ch.path == GltfPath::kRotation);
    switch (ch.path) {
      case GltfPath::kTranslation: trs[n].t = Vec3d(v[0], v[1], v[2]); break;
      case GltfPath::kScale: trs[n].s = Vec3d(v[0], v[1], v[2]); break;
      case GltfPath::kRotation: trs[n].r = Eigen::Quaterniond(v[3], v[0], v[1], v[2]); break;
      case GltfPath::kWeights: break;
    }
  }
  for (std::size_t n = 0; n < asset.nodes.size(); ++n)
    if (touched[n]) local[n] = trs_matrix(trs[n]);
  return local;
}

std::vector<Mat4d> world_matrices(const GltfAsset& asset, std::span<const Mat4d> local) {
  BONELESS_ASSERT(local.size() == asset.nodes.size(), "one local matrix per node");
  const std::size_t n = asset.nodes.size();
  std::vector<Mat4d> world(n);
  std::vector<char> done(n, 0);
  // The reader checked that parents form a forest; resolve each node by walking up to a done one.
  std::vector<std::size_t> chain;
  for (std::size_t i = 0; i < n; ++i) {
    chain.clear();
    std::size_t j = i;
    while (!done[j]) {
      chain.push_back(j);
      const int p = asset.nodes[j].parent;
      if (p < 0) break;
      j = std::size_t(p);
      BONELESS_ASSERT(chain.size() <= n, "node hierarchy has a cycle");
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int p = asset.nodes[*it].parent;
      world[*it] = p < 0 ? local[*it] : Mat4d(world[std::size_t(p)] * local[*it]);
      done[*it] = 1;
    }
  }
  return world;
}

SkinnedCharacter::SkinnedCharacter(const GltfAsset& asset, const std::string& file) : asset_(asset), file_(file) {
  const std::size_t nv = asset.mesh.vertex_count();
  if (asset.mesh_node < 0 || asset.nodes[std::size_t(asset.mesh_node)].skin < 0)
    throw InputError(file, "", "no mesh is instantiated by a skinned node (no skin to evaluate)");
  skin_ = asset.nodes[std::size_t(asset.mesh_node)].skin;
  if (std::size_t(skin_) >= asset.skins.size()) throw InputError(file, "", "the mesh node's skin is out of range");
  if (asset.joints.size() != nv || asset.weights.size() != nv)
    throw InputError(file, "", "the skinned mesh has no JOINTS_0 / WEIGHTS_0 for every vertex");
  const GltfSkin& sk = joint_table();
  if (sk.inverse_bind_matrices.size() != sk.joints.size())
    throw InputError(file, "skin " + std::to_string(skin_), "inverse bind matrices do not match the joints");
  for (int j : sk.joints)
    if (j < 0 || std::size_t(j) >= asset.nodes.size())
      throw InputError(file, "skin " + std::to_string(skin_), "joint node out of range");
  weights_.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      const float w = asset.weights[v][k];
      if (!(w >= 0) || !std::isfinite(w))
        throw InputError(file, "vertex " + std::to_string(v), "negative or non-finite skin weight");
      if (w > 0 && asset.joints[v][k] >= sk.joints.size())
        throw InputError(file, "vertex " + std::to_string(v),
                         "joint index " + std::to_string(asset.joints[v][k]) + " past the skin's " +
                             std::to_string(sk.joints.size()) + " joints");
      sum += w;
    }
    for (int k = 0; k < 4; ++k) weights_[v][k] = sum > 0 ? float(asset.weights[v][k] / sum) : 0.0f;
  }
  // The node whose transform a vertex without weights keeps: its instance's.
  vertex_node_.assign(nv, asset.mesh_node);
  for (const GltfMeshInstance& inst : asset.instances)
    for (std::uint32_t v = inst.first_vertex; v < inst.first_vertex + inst.vertex_count && v < nv; ++v)
      vertex_node_[v] = inst.node >= 0 ? inst.node : asset.mesh_node;
}

std::vector<Vec3f> SkinnedCharacter::skin(std::span<const Mat4d> world) const {
  BONELESS_ASSERT(world.size() == asset_.nodes.size(), "one world matrix per node");
  const GltfSkin& sk = joint_table();
  std::vector<Mat4d> joint(sk.joints.size());
  for (std::size_t j = 0; j < joint.size(); ++j)
    joint[j] = world[std::size_t(sk.joints[j])] * sk.inverse_bind_matrices[j];
  const std::size_t nv = asset_.mesh.vertex_count();
  std::vector<Vec3f> out(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Eigen::Vector4d p(asset_.mesh.positions[v].x(), asset_.mesh.positions[v].y(),
                            asset_.mesh.positions[v].z(), 1.0);
    Eigen::Vector4d acc = Eigen::Vector4d::Zero();
    double wsum = 0;
    for (int k = 0; k < 4; ++k) {
      const float w = weights_[v][k];
      if (w == 0) continue;
      acc += double(w) * (joint[asset_.joints[v][k]] * p);
      wsum += w;
    }
    if (wsum == 0) acc = world[std::size_t(vertex_node_[v])] * p;
    out[v] = acc.head<3>().cast<float>();
  }
  return out;
}

std::vector<Vec3f> SkinnedCharacter::pose(int animation, double t) const {
  std::vector<Mat4d> local = animated_local_matrices(asset_, animation, t, file_);
  return skin(world_matrices(asset_, local));
}

std::pair<double, double> SkinnedCharacter::time_range(int animation) const {
  if (animation < 0 || std::size_t(animation) >= asset_.animations.size()) return {0.0, 0.0};
  double lo = 0, hi = 0;
  bool any = false;
  for (const GltfSampler& s : asset_.animations[std::size_t(animation)].samplers) {
    if (s.input.empty()) continue;
    if (!any) lo = s.input.front(), hi = s.input.back(), any = true;
    lo = std::min<double>(lo, s.input.front());
    hi = std::max<double>(hi, s.input.back());
  }
  return {lo, hi};
}

}  // namespace boneless::eval
