// `boneless map MESH CLIP -o MAP.json [--frame K] [--scan N] [--png preview.png]`: automatic
// marker-to-vertex mapping (pipeline/map_clip.h). Prints one line per marker with its distance to
// the surface and flags; the map records the frame it was fitted on and the mesh's up axis.
#include <cstdio>
#include <memory>
#include <optional>

#include "cli/command.h"
#include "cli/progress.h"
#include "pipeline/map_clip.h"

namespace boneless::cli {
namespace {

Registration reg{{"map", "map mocap markers onto mesh vertices automatically (align + ICP + snap)", [](CLI::App& sub) {
                    auto o = std::make_shared<pipeline::MapRequest>();
                    auto no_icp = std::make_shared<bool>(false);
                    sub.add_option("mesh", o->mesh, "mesh file (OBJ, PLY, OFF, glTF)")->required();
                    sub.add_option("clip", o->clip, "C3D or BVH clip")->required();
                    sub.add_option("-o,--output", o->output, "marker map JSON to write")->required();
                    sub.add_option("--frame", o->frame, "frame to align (default: first with every marker valid)");
                    sub.add_option("--scan", o->scan,
                                   "try N evenly spaced frames (every marker valid) and keep the best fit (lowest RMS; "
                                   "meant for skin markers, not BVH joints)");
                    sub.add_option("--png", o->png, "preview picture (front and side, labelled markers)");
                    sub.add_option("--mesh-up", o->mesh_up, "the mesh's up axis (default +y; stored in the map)");
                    sub.add_option("--mesh-front", o->mesh_front,
                                   "the direction the mesh's character faces (default +z; used to check left/right labels)");
                    sub.add_option("--clip-up", o->clip_up, "the clip's up axis (default: detected)");
                    sub.add_option("--too-far", o->too_far, "flag distance as a fraction of height (default 0.05)");
                    sub.add_option("--headings", o->headings, "heading candidates tried (default 12)");
                    sub.add_flag("--no-icp", *no_icp, "coarse alignment only");
                    sub.add_flag("--icp-scale", o->icp_scale,
                                 "let ICP refine the scale (default: scale from the heights, rigid ICP)");
                    sub.add_option("--group", o->group,
                                   "map onto this face group only (default: a group named 'body' when the mesh has "
                                   "one, else everything); the largest connected part is used");
                    return std::function<int()>([o, no_icp] {
                      o->icp = !*no_icp;
                      std::optional<ProgressBar> bar;
                      o->scan_progress = [&](double f) {
                        if (!bar) bar.emplace("scan  ");
                        if (f < 1.0) bar->update(f); else bar->done();
                      };
                      const pipeline::MapReport rep = pipeline::map_clip(*o);
                      for (const std::string& n : rep.notes) std::printf("%s\n", n.c_str());
                      if (!rep.group.empty()) std::printf("mapping onto face group '%s'\n", rep.group.c_str());
                      const markers::MappingResult& r = rep.result;
                      std::printf("frame %lld of %s onto %s: scale %.6g, heading %.0f deg, %d ICP iterations, RMS %.4g (%.2f %% of height %.4g)\n",
                                  static_cast<long long>(rep.frame), o->clip.c_str(), o->mesh.c_str(), r.scale, r.heading_deg,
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
                      std::printf("%zu markers mapped, %zu flagged -> %s\n", rep.map.markers.size(), flagged, o->output.c_str());
                      // A fit can only be as good as the pose match: a subject standing arms down on an
                      // A-posed mesh puts the wrist markers on the thighs. Not for BVH joints: they sit
                      // inside the body, so the surface RMS that --scan ranks frames by says little
                      // (on walk.bvh it chose a frame that put LeftArm on the head).
                      if (flagged > 0 && o->scan <= 0 && o->frame < 0 && !rep.markers_are_joints)
                        std::printf("hint: the clip's pose in frame %lld may differ from the mesh's; --scan 27 fits 27 frames "
                                    "and keeps the best\n",
                                    static_cast<long long>(rep.frame));
                      if (rep.frame != rep.default_frame)
                        std::printf("fitted on frame %lld: the map records it, and play, render and export align the clip "
                                    "on it (--align-frame overrides)\n",
                                    static_cast<long long>(rep.frame));
                      if (!o->png.empty()) std::printf("preview -> %s\n", o->png.c_str());
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
