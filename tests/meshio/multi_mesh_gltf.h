// A character split over several meshes, skins and materials, as DCC exporters write it, built
// with tinygltf for the tests (meshio multi-mesh reading, the CLI's inspect / accuracy / export):
// nodes 0 root (children 1, 5, 6, 7, 8); joints 1 (hip, y 0) -> 2 (waist, y 1) -> 3 (neck, y 2);
// 4 a hat under the neck (unskinned); 5 legs (skin 0: hip, waist; its node's transform is
// ignored, as glTF says); 6 torso (skin 1: waist, neck; two primitives, two textured materials);
// 7 and 8 the same prop mesh twice (unskinned, scaled and moved); 9 a mesh node outside the
// default scene. Animation 0: the waist turns 0.7 rad about z and the hip moves 0.3 in x over 1 s.
#pragma once

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "core/types.h"

namespace boneless::test {

// A cylinder of rings x segments vertices from height y0 to y1 (radius r), triangles outward.
struct Part {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;
  std::vector<Vec2f> uvs;
  std::vector<std::uint32_t> indices;
};

inline Part cylinder(float y0, float y1, float r, int rings = 7, int segments = 10) {
  Part p;
  for (int h = 0; h < rings; ++h)
    for (int s = 0; s < segments; ++s) {
      const float a = 2.0f * std::numbers::pi_v<float> * float(s) / float(segments);
      const float y = y0 + (y1 - y0) * float(h) / float(rings - 1);
      p.positions.emplace_back(r * std::cos(a), y, r * std::sin(a));
      p.normals.emplace_back(std::cos(a), 0.0f, std::sin(a));
      p.uvs.emplace_back(float(s) / float(segments), float(h) / float(rings - 1));
    }
  for (int h = 0; h + 1 < rings; ++h)
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = std::uint32_t(h * segments + s), b = std::uint32_t(h * segments + (s + 1) % segments);
      const std::uint32_t c = a + std::uint32_t(segments), d = b + std::uint32_t(segments);
      p.indices.insert(p.indices.end(), {a, c, b, b, c, d});
    }
  return p;
}

// Appends raw bytes as a buffer view + accessor to the model; returns the accessor index.
inline int add_accessor(tinygltf::Model& m, const void* data, std::size_t bytes, std::size_t count, int ctype, int type,
                 bool minmax_vec3 = false) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  buf.insert(buf.end(), static_cast<const unsigned char*>(data), static_cast<const unsigned char*>(data) + bytes);
  m.bufferViews.push_back(v);
  tinygltf::Accessor a;
  a.bufferView = int(m.bufferViews.size()) - 1;
  a.componentType = ctype;
  a.type = type;
  a.count = count;
  if (minmax_vec3) {
    const float* f = static_cast<const float*>(data);
    a.minValues = {1e30, 1e30, 1e30};
    a.maxValues = {-1e30, -1e30, -1e30};
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < 3; ++c) {
        a.minValues[std::size_t(c)] = std::min(a.minValues[std::size_t(c)], double(f[3 * i + std::size_t(c)]));
        a.maxValues[std::size_t(c)] = std::max(a.maxValues[std::size_t(c)], double(f[3 * i + std::size_t(c)]));
      }
  }
  m.accessors.push_back(a);
  return int(m.accessors.size()) - 1;
}

inline tinygltf::Primitive primitive(tinygltf::Model& m, const Part& p, int material,
                              const std::vector<std::array<std::uint16_t, 4>>* joints = nullptr,
                              const std::vector<std::array<float, 4>>* weights = nullptr) {
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material = material;
  prim.attributes["POSITION"] = add_accessor(m, p.positions.data(), p.positions.size() * 12, p.positions.size(),
                                             TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, true);
  prim.attributes["NORMAL"] = add_accessor(m, p.normals.data(), p.normals.size() * 12, p.normals.size(),
                                           TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3);
  prim.attributes["TEXCOORD_0"] =
      add_accessor(m, p.uvs.data(), p.uvs.size() * 8, p.uvs.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2);
  if (joints) {
    prim.attributes["JOINTS_0"] = add_accessor(m, joints->data(), joints->size() * 8, joints->size(),
                                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4);
    prim.attributes["WEIGHTS_0"] = add_accessor(m, weights->data(), weights->size() * 16, weights->size(),
                                                TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4);
  }
  prim.indices = add_accessor(m, p.indices.data(), p.indices.size() * 4, p.indices.size(),
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR);
  return prim;
}

// Weights along y between a lower and an upper joint (local indices 0 and 1).
inline void two_joint_weights(const Part& p, float y0, float y1, std::vector<std::array<std::uint16_t, 4>>& j,
                       std::vector<std::array<float, 4>>& w) {
  for (const Vec3f& v : p.positions) {
    const float t = std::clamp((v.y() - y0) / (y1 - y0), 0.0f, 1.0f);
    j.push_back({0, 1, 0, 0});
    w.push_back({1.0f - t, t, 0.0f, 0.0f});
  }
}

inline int add_image_material(tinygltf::Model& m, const std::string& name, unsigned char tag) {
  // A tiny "PNG" (signature + payload): the reader keeps the bytes, it never decodes them.
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', tag, tag, tag, tag};
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = png.size();
  buf.insert(buf.end(), png.begin(), png.end());
  m.bufferViews.push_back(v);
  tinygltf::Image image;
  image.bufferView = int(m.bufferViews.size()) - 1;
  image.mimeType = "image/png";
  m.images.push_back(image);
  tinygltf::Texture tex;
  tex.source = int(m.images.size()) - 1;
  m.textures.push_back(tex);
  tinygltf::Material mat;
  mat.name = name;
  mat.pbrMetallicRoughness.baseColorTexture.index = int(m.textures.size()) - 1;
  m.materials.push_back(mat);
  return int(m.materials.size()) - 1;
}

inline std::vector<unsigned char> ibm_bytes(const std::vector<Vec3d>& joint_world_translations) {
  std::vector<float> f;
  for (const Vec3d& t : joint_world_translations) {
    Mat4d inv = Mat4d::Identity();
    inv.block<3, 1>(0, 3) = -t;
    for (int k = 0; k < 16; ++k) f.push_back(float(inv(k % 4, k / 4)));
  }
  std::vector<unsigned char> b(f.size() * 4);
  std::memcpy(b.data(), f.data(), b.size());
  return b;
}

struct Character {
  tinygltf::Model model;
  Part legs, torso_front, torso_back, hat, prop;
};

// The character described at the top of this file.
inline Character build() {
  Character c;
  tinygltf::Model& m = c.model;
  m.asset.version = "2.0";
  m.buffers.resize(1);
  c.legs = cylinder(0.0f, 1.0f, 0.3f);
  c.torso_front = cylinder(1.0f, 1.5f, 0.35f, 4);
  c.torso_back = cylinder(1.5f, 2.0f, 0.35f, 4);
  c.hat = cylinder(0.0f, 0.3f, 0.2f, 3, 8);   // local to its node (0.2 above the neck)
  c.prop = cylinder(0.0f, 0.5f, 0.1f, 3, 6);  // local
  const int skin_material = add_image_material(m, "skin", 1);
  const int cloth_material = add_image_material(m, "cloth", 2);
  tinygltf::Material plain;
  plain.name = "plain";
  m.materials.push_back(plain);
  const int plain_material = int(m.materials.size()) - 1;

  std::vector<std::array<std::uint16_t, 4>> j;
  std::vector<std::array<float, 4>> w;
  tinygltf::Mesh legs;
  legs.name = "legs";
  two_joint_weights(c.legs, 0.0f, 1.0f, j, w);
  legs.primitives.push_back(primitive(m, c.legs, skin_material, &j, &w));
  tinygltf::Mesh torso;
  torso.name = "torso";
  j.clear(), w.clear();
  two_joint_weights(c.torso_front, 1.0f, 2.0f, j, w);
  torso.primitives.push_back(primitive(m, c.torso_front, cloth_material, &j, &w));
  j.clear(), w.clear();
  two_joint_weights(c.torso_back, 1.0f, 2.0f, j, w);
  torso.primitives.push_back(primitive(m, c.torso_back, skin_material, &j, &w));
  tinygltf::Mesh hat;
  hat.name = "hat";
  hat.primitives.push_back(primitive(m, c.hat, plain_material));
  tinygltf::Mesh prop;
  prop.name = "prop";
  prop.primitives.push_back(primitive(m, c.prop, plain_material));
  m.meshes = {legs, torso, hat, prop};

  m.nodes.resize(10);
  m.nodes[0].name = "root";
  m.nodes[0].children = {1, 5, 6, 7, 8};
  m.nodes[1].name = "hip";
  m.nodes[1].children = {2};
  m.nodes[2].name = "waist";
  m.nodes[2].translation = {0, 1, 0};
  m.nodes[2].children = {3};
  m.nodes[3].name = "neck";
  m.nodes[3].translation = {0, 1, 0};
  m.nodes[3].children = {4};
  m.nodes[4].name = "hat";
  m.nodes[4].translation = {0, 0.2, 0};
  m.nodes[4].mesh = 2;
  m.nodes[5].name = "legs";
  m.nodes[5].mesh = 0;
  m.nodes[5].skin = 0;
  m.nodes[5].translation = {100, 0, 0};  // ignored: a skinned mesh's node transform is not applied
  m.nodes[6].name = "torso";
  m.nodes[6].mesh = 1;
  m.nodes[6].skin = 1;
  m.nodes[7].name = "prop A";
  m.nodes[7].mesh = 3;
  m.nodes[7].translation = {2, 0, 0};
  m.nodes[7].scale = {2, 2, 2};
  m.nodes[8].name = "prop B";
  m.nodes[8].mesh = 3;
  m.nodes[8].translation = {-2, 0, 1};
  m.nodes[9].name = "not in the scene";
  m.nodes[9].mesh = 3;
  m.scenes.resize(2);
  m.scenes[0].nodes = {0};
  m.scenes[1].nodes = {9};
  m.defaultScene = 0;

  for (auto [joints, translations] : {std::pair{std::vector<int>{1, 2}, std::vector<Vec3d>{{0, 0, 0}, {0, 1, 0}}},
                                      std::pair{std::vector<int>{2, 3}, std::vector<Vec3d>{{0, 1, 0}, {0, 2, 0}}}}) {
    const auto b = ibm_bytes(translations);
    tinygltf::Skin s;
    s.joints = joints;
    s.inverseBindMatrices = add_accessor(m, b.data(), b.size(), joints.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4);
    m.skins.push_back(s);
  }

  const std::vector<float> times = {0.0f, 1.0f};
  const float half = std::sin(0.35f), whole = std::cos(0.35f);  // 0.7 rad about z at t = 1
  const std::vector<float> rotations = {0, 0, 0, 1, 0, 0, half, whole};
  const std::vector<float> moves = {0, 0, 0, 0.3f, 0, 0};
  tinygltf::Animation anim;
  const int input = add_accessor(m, times.data(), 8, 2, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR);
  m.accessors[std::size_t(input)].minValues = {0.0};
  m.accessors[std::size_t(input)].maxValues = {1.0};
  tinygltf::AnimationSampler rot, move;
  rot.input = move.input = input;
  rot.output = add_accessor(m, rotations.data(), 32, 2, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4);
  move.output = add_accessor(m, moves.data(), 24, 2, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3);
  rot.interpolation = move.interpolation = "LINEAR";
  anim.samplers = {rot, move};
  tinygltf::AnimationChannel c0, c1;
  c0.sampler = 0;
  c0.target_node = 2;
  c0.target_path = "rotation";
  c1.sampler = 1;
  c1.target_node = 1;
  c1.target_path = "translation";
  anim.channels = {c0, c1};
  m.animations.push_back(anim);
  return c;
}

inline std::filesystem::path write_glb(const tinygltf::Model& model, const std::string& name) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".glb");
  tinygltf::TinyGLTF writer;
  EXPECT_TRUE(writer.WriteGltfSceneToFile(&model, path.string(), true, true, false, true));
  return path;
}

}  // namespace boneless::test
