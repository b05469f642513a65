// `boneless map MESH CLIP -o MAP.json [--frame K] [--png preview.png]`: automatic marker-to-vertex
// mapping (prep/marker_mapping.h). The clip (C3D or BVH) is read through mocap_io's
// MarkerStream; the chosen frame (default: the first frame where every marker is valid) is
// aligned to the mesh and every marker snapped to a vertex. Prints one line per marker with its
// distance to the surface and flags, writes the marker map, and optionally a preview picture of
// the mesh with the markers and their labels from the front and the side.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/text_reader.h"
#include "core/error.h"
#include "core/marker_map.h"
#include "core/mesh_io.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/retarget.h"
#include "prep/marker_mapping.h"
#include "prep/preview.h"

namespace boneless::cli {
namespace {

struct MapOptions {
  std::string mesh, clip, output, png, mesh_up = "+y", mesh_front, clip_up, group;
  std::int64_t frame = -1;
  int scan = 0;
  double too_far = 0.05;
  int headings = 12;
  bool no_icp = false, icp_scale = false;
};


Registration reg{{"map", "map mocap markers onto mesh vertices automatically (align + ICP + snap)", [](CLI::App& sub) {
                    auto o = std::make_shared<MapOptions>();
                    sub.add_option("mesh", o->mesh, "mesh file (OBJ, PLY, OFF, glTF)")->required();
                    sub.add_option("clip", o->clip, "C3D or BVH clip")->required();
                    sub.add_option("-o,--output", o->output, "marker map JSON to write")->required();
                    sub.add_option("--frame", o->frame, "frame to align (default: first with every marker valid)");
                    sub.add_option("--scan", o->scan,
                                   "try N evenly spaced frames (every marker valid) and keep the best fit (lowest RMS; "
                                   "meant for skin markers, not BVH joints)");
                    sub.add_option("--png", o->png, "preview picture (front and side, labelled markers)");
                    sub.add_option("--mesh-up", o->mesh_up, "the mesh's up axis (default +y)");
                    sub.add_option("--mesh-front", o->mesh_front,
                                   "the direction the mesh's character faces (default +z; used to check left/right labels)");
                    sub.add_option("--clip-up", o->clip_up, "the clip's up axis (default: detected)");
                    sub.add_option("--too-far", o->too_far, "flag distance as a fraction of height (default 0.05)");
                    sub.add_option("--headings", o->headings, "heading candidates tried (default 12)");
                    sub.add_flag("--no-icp", o->no_icp, "coarse alignment only");
                    sub.add_flag("--icp-scale", o->icp_scale,
                                 "let ICP refine the scale (default: scale from the heights, rigid ICP)");
                    sub.add_option("--group", o->group,
                                   "map onto this face group only (default: a group named 'body' when the mesh has "
                                   "one, else everything); the largest connected part is used");
                    return std::function<int()>([o] {
                      const Mesh mesh = read_mesh(o->mesh);
                      auto stream = mocap::open_marker_stream(o->clip);
                      const std::int64_t nframes = stream->frame_count();
                      if (nframes <= 0) throw InputError(o->clip, "", "the clip has no frames");
                      const auto mesh_up = mocap::parse_axis(o->mesh_up);
                      if (!mesh_up) throw InputError("", "--mesh-up", "expected x, y, z with an optional sign");
                      prep::MappingOptions opt;
                      opt.mesh_up = mesh_up->vector().cast<float>();
                      // Facing: glTF's +z by default. A z-up mesh has no convention we can trust
                      // (CesiumMan faces +x, Blender exports -y), so there the left/right check of
                      // the labels is off unless --mesh-front says, and the preview looks along -y.
                      Vec3f preview_front = opt.mesh_front;
                      if (!o->mesh_front.empty()) {
                        const auto mesh_front = mocap::parse_axis(o->mesh_front);
                        if (!mesh_front) throw InputError("", "--mesh-front", "expected x, y, z with an optional sign");
                        opt.mesh_front = preview_front = mesh_front->vector().cast<float>();
                        if (std::abs(opt.mesh_front.dot(opt.mesh_up)) > 0.5f)
                          throw InputError("", "--mesh-front", "'" + o->mesh_front + "' is parallel to the mesh's up axis '" +
                                                                   o->mesh_up + "'");
                      } else if (std::abs(opt.mesh_up.dot(opt.mesh_front)) > 0.5f) {
                        opt.use_side_labels = false;
                        preview_front = Vec3f(0.0f, -1.0f, 0.0f);
                        std::printf("the mesh's up axis is its default facing (+z): left/right labels not checked; give "
                                    "--mesh-front to check them\n");
                      }
                      if (!o->clip_up.empty()) {
                        const auto a = mocap::parse_axis(o->clip_up);
                        if (!a) throw InputError("", "--clip-up", "expected x, y, z with an optional sign");
                        opt.markers_up = a->vector().cast<float>();
                      } else {
                        opt.markers_up = mocap::detect_up_axis(*stream).vector().cast<float>();
                      }
                      opt.too_far_fraction = o->too_far;
                      opt.headings = o->headings;
                      opt.icp = !o->no_icp;
                      opt.scale = o->icp_scale;
                      const std::string ext = detail::to_lower(std::filesystem::path(o->clip).extension().string());
                      opt.interior_points = ext == ".bvh";  // BVH joints sit inside the body
                      if (auto* bvh = dynamic_cast<mocap::BvhMarkerStream*>(stream.get()))
                        opt.parents = bvh->marker_parents();  // limbs posed unlike the mesh's get swung
                      opt.target_label = o->group;
                      if (opt.target_label.empty())
                        if (const std::uint32_t body = find_face_label(mesh, "body"); body != kInvalidIndex)
                          opt.target_label = mesh.label_names[body];
                      if (!opt.target_label.empty()) std::printf("mapping onto face group '%s'\n", opt.target_label.c_str());

                      mocap::MarkerFrame frame;
                      std::int64_t k = o->frame;
                      std::int64_t default_frame = -1;  // the frame the player aligns on by default
                      if (k >= 0) {
                        if (k >= nframes)
                          throw InputError(o->clip, "--frame", "frame " + std::to_string(k) + " past the last (" +
                                                                   std::to_string(nframes - 1) + ")");
                        stream->read(k, frame);
                      } else {
                        std::int64_t best = -1;
                        std::size_t best_valid = 0;
                        for (std::int64_t f = 0; f < nframes; ++f) {
                          stream->read(f, frame);
                          std::size_t nv = 0;
                          for (auto v : frame.valid) nv += v != 0;
                          if (nv > best_valid) best_valid = nv, best = f;
                          if (nv == frame.valid.size()) break;
                        }
                        k = best < 0 ? 0 : best;
                        default_frame = k;
                        stream->read(k, frame);
                      }
                      std::vector<std::string> labels = stream->labels();
                      auto fit = [&](std::int64_t f, const mocap::MarkerFrame& fr) {
                        try {
                          return prep::map_markers(mesh, labels, fr.positions, fr.valid, opt);
                        } catch (const InputError& e) {
                          throw InputError(e.reason().find("face group") != std::string::npos ? o->mesh : o->clip,
                                           "frame " + std::to_string(f), e.reason());
                        }
                      };
                      prep::MappingResult r = fit(k, frame);
                      if (o->scan > 0 && o->frame < 0) {
                        const int n = std::max(1, o->scan);
                        ProgressBar bar("scan  ");
                        for (int i = 0; i < n; ++i) {
                          bar.update(double(i) / n);
                          const std::int64_t f = std::int64_t((double(i) + 0.5) * double(nframes) / n);
                          mocap::MarkerFrame fr;
                          stream->read(f, fr);
                          bool all = true;
                          for (auto v : fr.valid) all = all && v != 0;
                          if (!all) continue;
                          prep::MappingResult cand = fit(f, fr);
                          if (cand.rms / cand.height < r.rms / r.height) r = std::move(cand), k = f;
                        }
                        bar.done();
                      }
                      MarkerMap map;
                      for (const auto& m : r.markers)
                        if (m.used) map.markers.push_back({m.name, m.vertex});
                      write_marker_map(map, o->output);
                      std::printf("frame %lld of %s onto %s: scale %.6g, heading %.0f deg, %d ICP iterations, RMS %.4g (%.2f %% of height %.4g)\n",
                                  static_cast<long long>(k), o->clip.c_str(), o->mesh.c_str(), r.scale, r.heading_deg,
                                  r.iterations, r.rms, 100.0 * r.rms / r.height, r.height);
                      std::size_t flagged = 0;
                      for (const auto& m : r.markers) {
                        if (!m.used) {
                          std::printf("  %-16s (not valid in the frame)\n", m.name.c_str());
                          continue;
                        }
                        flagged += m.too_far || m.shared_vertex;
                        std::printf("  %-16s vertex %7u  distance %.4g (%.2f %%)%s%s\n", m.name.c_str(), m.vertex,
                                    double(m.distance), 100.0 * m.distance / r.height, m.too_far ? "  TOO FAR" : "",
                                    m.shared_vertex ? "  SHARED VERTEX (moved to the next free one)" : "");
                      }
                      std::printf("%zu markers mapped, %zu flagged -> %s\n", map.markers.size(), flagged, o->output.c_str());
                      // A fit can only be as good as the pose match: a subject standing arms down on an
                      // A-posed mesh puts the wrist markers on the thighs. Not for BVH joints: they sit
                      // inside the body, so the surface RMS that --scan ranks frames by says little
                      // (on walk.bvh it chose a frame that put LeftArm on the head).
                      if (flagged > 0 && o->scan <= 0 && o->frame < 0 && !opt.interior_points)
                        std::printf("hint: the clip's pose in frame %lld may differ from the mesh's; --scan 27 fits 27 frames "
                                    "and keeps the best\n",
                                    static_cast<long long>(k));
                      // The player fits its alignment on its own default frame; the markers then land
                      // on their vertices in that frame, not in the one the map was fitted on.
                      if (k != default_frame)
                        std::printf("play, render and export with --align-frame %lld: the frame this map was fitted on\n",
                                    static_cast<long long>(k));
                      if (!o->png.empty()) {
                        std::vector<prep::PreviewMarker> pm;
                        for (const auto& m : r.markers)
                          if (m.used)
                            pm.push_back({m.name, mesh.positions[m.vertex], m.too_far || m.shared_vertex});
                        prep::PreviewOptions po;
                        po.up = opt.mesh_up;
                        po.front = preview_front;
                        Mesh part;  // only the part mapped onto: helper geometry would hide it
                        part.positions = mesh.positions;
                        for (std::uint32_t f : r.target_triangles) part.triangles.push_back(mesh.triangles[f]);
                        prep::write_preview_png(part, pm, po, o->png);
                        std::printf("preview -> %s\n", o->png.c_str());
                      }
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
