// Export of decoded clips and of a glTF's own skinning animation (see export.h).
#include "pipeline/export.h"

#include <cmath>
#include <memory>

#include "core/error.h"
#include "eval/gltf_skinning.h"
#include "meshio/gltf_io.h"
#include "meshio/mesh_io.h"
#include "runtime/animation_writer.h"
#include "runtime/frame_output.h"

namespace boneless::pipeline {
namespace {

bool is_obj_sequence(const std::filesystem::path& out) {
  return out.extension() == ".obj" && out.string().find('%') != std::string::npos;
}

// The animated-mesh writer, or null for an OBJ sequence (checked here so a bad name fails first).
void check_output(const std::filesystem::path& out) {
  if (is_obj_sequence(out)) {
    runtime::expand_frame_pattern(out.string(), 0);
    return;
  }
  try {
    (void)runtime::animation_format_of(out);
  } catch (const InputError&) {
    throw InputError(out.string(), "", "expected .pc2, .mdd, .usda, .glb or an OBJ pattern like frames_%05d.obj");
  }
}

// Writes `count` frames produced by `frame(i, positions)` on `rest`.
template <typename Produce>
void write_frames(const std::filesystem::path& out, const Mesh& rest, double fps, std::size_t count, std::size_t keys,
                  bool step, const std::function<void(double)>& progress, ExportResult& result, Produce&& frame) {
  std::vector<Vec3f> positions;
  result.frames = count;
  result.vertices = rest.vertex_count();
  result.fps = fps;
  if (is_obj_sequence(out)) {
    Mesh m = rest;
    m.normals.clear();  // rest normals would be wrong on posed frames
    for (std::size_t i = 0; i < count; ++i) {
      frame(i, positions);
      m.positions = positions;
      write_mesh(m, runtime::expand_frame_pattern(out.string(), i));
      if (progress) progress(double(i + 1) / double(count));
    }
    return;
  }
  runtime::AnimationOptions o;
  o.fps = fps;
  o.frame_count = count;
  o.keys = keys;
  o.step = step;
  auto writer = runtime::open_animation_writer(out, rest, o);
  for (std::size_t i = 0; i < count; ++i) {
    frame(i, positions);
    writer->write_frame(positions);
    if (progress) progress(double(i + 1) / double(count));
  }
  writer->close();
  result.side_files = writer->side_files();
  const runtime::AnimationFormat format = runtime::animation_format_of(out);
  if (format == runtime::AnimationFormat::kPc2 || format == runtime::AnimationFormat::kMdd) {
    // A point cache deforms a mesh it does not hold: the rest mesh goes beside it.
    std::filesystem::path rest_path = out;
    rest_path.replace_extension(".obj");
    write_mesh(rest, rest_path);
    result.side_files.push_back(rest_path);
  }
}

}  // namespace

ExportResult export_clip(const ExportRequest& request) {
  check_output(request.output);
  const bool self_contained = !is_obj_sequence(request.output) &&
                              (runtime::animation_format_of(request.output) == runtime::AnimationFormat::kUsda ||
                               runtime::animation_format_of(request.output) == runtime::AnimationFormat::kGlb);
  PlaybackRequest playback = request.playback;
  playback.upright = self_contained;  // caches keep the mesh's own frame
  playback.print_warnings = false;    // they go into the result; the caller reports them
  std::unique_ptr<ClipSource> source = make_clip_source(playback);
  ExportResult result;
  result.warnings = source->warnings();
  Mesh rest = source->rig().mesh;
  for (Vec3f& p : rest.positions) p = source->output_rotation() * p;
  for (Vec3f& n : rest.normals) n = source->output_rotation() * n;
  runtime::SourceFrame frame;
  write_frames(request.output, rest, source->frame_rate(), source->frame_count(), request.keys, request.step,
               request.progress, result, [&](std::size_t i, std::vector<Vec3f>& positions) {
                 source->produce(i, frame);
                 if (source->records()[i].fell_back) ++result.fell_back;
                 positions.swap(frame.positions);
               });
  return result;
}

ExportResult export_skinned(const SkinnedExportRequest& request) {
  check_output(request.output);
  if (!(request.fps > 0) || !std::isfinite(request.fps)) throw InputError("--fps", "", "must be positive");
  const GltfAsset asset = read_gltf(request.gltf);
  const std::string file = request.gltf.string();
  if (asset.animations.empty()) throw InputError(file, "", "has no animation to sample");
  if (request.animation < 0 || std::size_t(request.animation) >= asset.animations.size())
    throw InputError(file, "", "animation " + std::to_string(request.animation) + " does not exist (the file has " +
                                   std::to_string(asset.animations.size()) + ")");
  const eval::SkinnedCharacter character(asset, file);
  const auto [t0, t1] = character.time_range(request.animation);
  const std::size_t count = std::size_t(std::floor((t1 - t0) * request.fps + 1e-9)) + 1;
  ExportResult result;
  result.warnings = asset.warnings;
  Mesh rest = asset.mesh;
  rest.positions = character.pose(-1, 0.0);
  write_frames(request.output, rest, request.fps, count, request.keys, request.step, request.progress, result,
               [&](std::size_t i, std::vector<Vec3f>& positions) {
                 positions = character.pose(request.animation, t0 + double(i) / request.fps);
               });
  return result;
}

}  // namespace boneless::pipeline
