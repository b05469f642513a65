#include "cli/clip_options.h"

namespace boneless::cli {

void add_clip_options(CLI::App& sub, pipeline::PlaybackRequest& r) {
  sub.add_option("rig", r.rig, "rig file from `boneless bake`")->required();
  sub.add_option("clip", r.clip, "mocap clip (.c3d or .bvh); none with --live");
  sub.add_option("--live", r.live, "HOST[:PORT]: markers live from a Qualisys (QTM RT) server or `boneless serve`");
  sub.add_option("--frames", r.frames, "frames A:B of the clip (0-based, B exclusive)");
  sub.add_option("--scale", r.bvh_scale, "clip units to model units (default: from C3D POINT:UNITS; BVH 1)");
  sub.add_option("--up", r.up_axis, "the clip's up axis (x, y, z, -z, ...; default: detected)");
  sub.add_option("--align-frame", r.align_frame,
                 "clip frame whose markers are fitted onto their vertices (default: the frame the rig's marker "
                 "map was fitted on, else the first frame where every marker is valid)");
  sub.add_option("--threads", r.threads, "decoder threads (default: all cores)");
}

}  // namespace boneless::cli
