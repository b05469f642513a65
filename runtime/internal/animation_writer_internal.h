// The format writers behind open_animation_writer (animation_writer.h), and what they share.
// Internal to runtime/.
#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "runtime/animation_writer.h"

namespace boneless::runtime::detail {

std::unique_ptr<AnimationWriter> make_mdd_writer(const std::filesystem::path& path, const Mesh& rest,
                                                 const AnimationOptions& options);
std::unique_ptr<AnimationWriter> make_usda_writer(const std::filesystem::path& path, const Mesh& rest,
                                                  const AnimationOptions& options);
std::unique_ptr<AnimationWriter> make_glb_writer(const std::filesystem::path& path, const Mesh& rest,
                                                 const AnimationOptions& options);

// Smooth vertex normals of a posed frame, computed on the welded connectivity (so a UV seam does
// not show as a crease) and scattered back to the file's vertices.
class FrameNormals {
 public:
  explicit FrameNormals(const Mesh& rest);
  const std::vector<Vec3f>& compute(std::span<const Vec3f> positions);

 private:
  WeldedMesh welded_;
  std::vector<Vec3f> welded_positions_, out_;
};

// Shortest round-trip decimal text of a float ("0.1", "-3", "1e-07").
void append_number(std::string& out, float v);
void append_number(std::string& out, double v);

}  // namespace boneless::runtime::detail
