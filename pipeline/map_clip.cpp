#include "pipeline/map_clip.h"

#include <cmath>

#include "core/error.h"
#include "meshio/mesh_io.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/retarget.h"
#include "offline/preview/preview.h"

namespace boneless::pipeline {
namespace {

SignedAxis axis_option(const std::string& text, const char* option) {
  const auto a = parse_axis(text);
  if (!a) throw InputError("", option, "expected x, y, z with an optional sign");
  return *a;
}

// The first frame where every marker is valid, else the one with most valid.
std::int64_t first_complete_frame(mocap::MarkerStream& stream) {
  mocap::MarkerFrame frame;
  std::int64_t best = -1;
  std::size_t best_valid = 0;
  for (std::int64_t f = 0; f < stream.frame_count(); ++f) {
    stream.read(f, frame);
    std::size_t nv = 0;
    for (auto v : frame.valid) nv += v != 0;
    if (nv > best_valid) best_valid = nv, best = f;
    if (nv == frame.valid.size()) break;
  }
  return best < 0 ? 0 : best;
}

}  // namespace

MapReport map_clip(const MapRequest& request) {
  const Mesh mesh = read_mesh(request.mesh);
  auto stream = mocap::open_marker_stream(request.clip);
  const std::int64_t nframes = stream->frame_count();
  if (nframes <= 0) throw InputError(request.clip.string(), "", "the clip has no frames");
  MapReport report;
  const SignedAxis mesh_up = axis_option(request.mesh_up, "--mesh-up");
  markers::MappingOptions opt;
  opt.mesh_up = mesh_up.vector().cast<float>();
  // Facing: glTF's +z by default. A z-up mesh has no convention we can trust (CesiumMan faces +x,
  // Blender exports -y), so there the left/right check of the labels is off unless --mesh-front
  // says, and the preview looks along -y.
  Vec3f preview_front = opt.mesh_front;
  if (!request.mesh_front.empty()) {
    opt.mesh_front = preview_front = axis_option(request.mesh_front, "--mesh-front").vector().cast<float>();
    if (std::abs(opt.mesh_front.dot(opt.mesh_up)) > 0.5f)
      throw InputError("", "--mesh-front", "'" + request.mesh_front + "' is parallel to the mesh's up axis '" +
                                               request.mesh_up + "'");
  } else if (std::abs(opt.mesh_up.dot(opt.mesh_front)) > 0.5f) {
    opt.use_side_labels = false;
    preview_front = Vec3f(0.0f, -1.0f, 0.0f);
    report.notes.push_back("the mesh's up axis is its default facing (+z): left/right labels not checked; give "
                           "--mesh-front to check them");
  }
  opt.markers_up = request.clip_up.empty() ? mocap::detect_up_axis(*stream).vector().cast<float>()
                                           : axis_option(request.clip_up, "--clip-up").vector().cast<float>();
  opt.too_far_fraction = request.too_far;
  opt.headings = request.headings;
  opt.icp = request.icp;
  opt.scale = request.icp_scale;
  // A BVH skeleton's "markers" are joints inside the body, and its limbs may be posed unlike the
  // mesh's (they get swung onto it along the skeleton's parents).
  if (auto* bvh = dynamic_cast<mocap::BvhMarkerStream*>(stream.get())) {
    report.markers_are_joints = true;
    opt.interior_points = true;
    opt.parents = bvh->marker_parents();
  }
  opt.target_label = request.group;
  if (opt.target_label.empty())
    if (const std::uint32_t body = find_face_label(mesh, "body"); body != kInvalidIndex)
      opt.target_label = mesh.label_names[body];
  report.group = opt.target_label;

  mocap::MarkerFrame frame;
  std::int64_t k = request.frame;
  if (k >= 0) {
    if (k >= nframes)
      throw InputError(request.clip.string(), "--frame",
                       "frame " + std::to_string(k) + " past the last (" + std::to_string(nframes - 1) + ")");
  } else {
    k = report.default_frame = first_complete_frame(*stream);
  }
  stream->read(k, frame);
  const std::vector<std::string> labels = stream->labels();
  auto fit = [&](std::int64_t f, const mocap::MarkerFrame& fr) {
    try {
      return markers::map_markers(mesh, labels, fr.positions, fr.valid, opt);
    } catch (const InputError& e) {
      throw InputError(e.reason().find("face group") != std::string::npos ? request.mesh.string() : request.clip.string(),
                       "frame " + std::to_string(f), e.reason());
    }
  };
  markers::MappingResult r = fit(k, frame);
  if (request.scan > 0 && request.frame < 0) {
    const int n = std::max(1, request.scan);
    for (int i = 0; i < n; ++i) {
      if (request.scan_progress) request.scan_progress(double(i) / n);
      const std::int64_t f = std::int64_t((double(i) + 0.5) * double(nframes) / n);
      mocap::MarkerFrame fr;
      stream->read(f, fr);
      bool all = true;
      for (auto v : fr.valid) all = all && v != 0;
      if (!all) continue;
      markers::MappingResult cand = fit(f, fr);
      if (cand.rms / cand.height < r.rms / r.height) r = std::move(cand), k = f;
    }
    if (request.scan_progress) request.scan_progress(1.0);
  }
  for (const auto& m : r.markers)
    if (m.used) report.map.markers.push_back({m.name, m.vertex});
  // The map carries the mesh's up and the frame it was fitted on: bake puts both into the rig,
  // and playback aligns the clip in that frame, where the markers sit on their vertices.
  if (mesh_up != SignedAxis{1, 1}) report.map.mesh_up = mesh_up;
  report.map.align_frame = k;
  write_marker_map(report.map, request.output);
  report.frame = k;

  if (!request.png.empty()) {
    std::vector<preview::PreviewMarker> pm;
    for (const auto& m : r.markers)
      if (m.used) pm.push_back({m.name, mesh.positions[m.vertex], m.too_far || m.shared_vertex});
    preview::PreviewOptions po;
    po.up = opt.mesh_up;
    po.front = preview_front;
    Mesh part;  // only the part mapped onto: helper geometry would hide it
    part.positions = mesh.positions;
    for (std::uint32_t f : r.target_triangles) part.triangles.push_back(mesh.triangles[f]);
    preview::write_preview_png(part, pm, po, request.png);
  }
  report.result = std::move(r);
  return report;
}

}  // namespace boneless::pipeline
