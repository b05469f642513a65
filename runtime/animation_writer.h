// Animated-mesh outputs for DCC tools and engines, one class per format behind one interface:
//   .pc2   PC2 point cache (little-endian; see point_cache.h)
//   .mdd   MDD point cache (big-endian: Houdini, LightWave, Blender's Mesh Cache modifier):
//          int32 frame count, int32 point count, float32 time[frames] (seconds), then per frame
//          point count x float32 xyz
//   .usda  USD text layer: one UsdGeomMesh with points.timeSamples (and normals.timeSamples)
//          per frame, faceVertexCounts/Indices, UVs as primvars:st, the base-colour texture
//          through a UsdPreviewSurface, timeCodesPerSecond = the output rate, upAxis and
//          metersPerUnit in the layer metadata
//   .glb   glTF 2.0 binary: the rest mesh with one morph target per output frame (or per key
//          frame), a weights animation channel (STEP or LINEAR), the texture kept
// Every writer streams to a temporary file beside the target and renames it over the target in
// close(): a failed or abandoned export never leaves a partial or destroyed output.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "core/mesh.h"
#include "core/types.h"

namespace boneless::runtime {

enum class AnimationFormat { kPc2, kMdd, kUsda, kGlb };

// The format chosen by `path`'s extension (case-insensitive); throws InputError naming the path
// when the extension is none of .pc2 .mdd .usda .glb.
AnimationFormat animation_format_of(const std::filesystem::path& path);

struct AnimationOptions {
  double fps = 30.0;             // output frame rate (> 0): USD timeCodesPerSecond, MDD/glTF times
  std::size_t frame_count = 0;   // frames the caller will write (> 0); close() checks it
  // glTF: 0 = one morph target per frame; N >= 2 = N key frames spread evenly over the clip
  // (first and last included), the weights animation interpolating between them.
  std::size_t keys = 0;
  bool step = false;             // glTF weights interpolation STEP (default LINEAR)
  char up_axis = 'Y';            // USD upAxis of the positions written ('Y' or 'Z')
  double meters_per_unit = 1.0;  // USD metersPerUnit of the positions written
};

// glTF keeps at most this many morph targets (the weights output grows with its square): a
// longer clip needs --keys.
inline constexpr std::size_t kMaxGlbTargets = 4096;

class AnimationWriter {
 public:
  virtual ~AnimationWriter() = default;
  // Appends the next frame: one position per rest-mesh vertex, in its order. Throws
  // std::invalid_argument on a wrong point count or more frames than announced, InputError on I/O.
  virtual void write_frame(std::span<const Vec3f> positions) = 0;
  // Finishes the file and renames it over the target. Throws InputError when fewer frames were
  // written than announced, or on I/O. Without close(), the target is left untouched.
  virtual void close() = 0;
  // Files written besides the target (PC2's rest mesh, USD's texture image), for the report.
  virtual std::vector<std::filesystem::path> side_files() const { return {}; }
};

// Opens the writer for `path`'s format (see animation_format_of). `rest` is the mesh whose
// vertex order the frames follow: its triangles, UVs, normals and texture go into USD and glTF
// (point caches hold positions only: the caller writes the rest mesh beside them). Throws InputError naming the path for an unknown extension, an
// empty mesh, frame_count 0, fps <= 0, keys == 1 or more than frame_count, more glTF targets
// than kMaxGlbTargets, or a temporary file that cannot be created.
std::unique_ptr<AnimationWriter> open_animation_writer(const std::filesystem::path& path, const Mesh& rest,
                                                       const AnimationOptions& options);

// The frame indices that become glTF morph targets for `frame_count` frames and `keys` (0 = all).
std::vector<std::size_t> glb_key_frames(std::size_t frame_count, std::size_t keys);

}  // namespace boneless::runtime
