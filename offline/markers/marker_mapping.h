// Automatic marker-to-vertex mapping: one frame of motion-capture markers (the subject standing
// in a pose close to the mesh's) is aligned to the mesh and each marker is snapped to a vertex.
//   1. coarse: the markers' up axis onto the mesh's, scale from the heights, floors and
//      horizontal centres matched; the heading (rotation about up) is searched over
//      `headings` evenly spaced angles, each refined by step 2, the best kept;
//   2. ICP with scale against the surface: each aligned marker is paired with the closest point
//      on the triangles around its nearest vertex (not just the vertex), pairs farther than
//      3 x the median distance are trimmed, and the similarity is re-fitted (Umeyama), scale
//      kept within [0.8, 1.25] of the coarse scale;
//   2b. with a skeleton (MappingOptions::parents, interior points): each limb (the topmost
//      joint whose subtree of 2 or more joints holds at most a quarter of them, and that subtree)
//      is swung once, about whichever of its joints does best, without twist and by at most 60
//      degrees, to where its joints lie inside the surface and nearest to it (a joint inside
//      costs its depth, one outside 3 x its distance + 5 % of the height, a swing 1 % of the
//      height per radian per joint moved); kept when that cuts the limb's cost by a fifth;
//   3. each marker snaps to the nearest vertex (a left/right-named marker, once the heading put
//      the left markers on the mesh's left, to the nearest on its own half of the mesh); two
//      markers on one vertex: the farther one takes the nearest free vertex and is flagged;
//      markers farther than too_far_fraction x height are flagged.
// Only the mesh's largest connected part (optionally of one face group) is a target (helper
// geometry, eyes, hair cards are not).
// Works on plain arrays; the CLI reads the clip through mocap_io and passes one frame here.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace boneless::markers {

struct MappingOptions {
  Vec3f mesh_up = Vec3f::UnitY();             // the mesh's up direction (unit)
  // The direction the mesh's character faces (glTF convention +Z). With left/right marker
  // pairs in the names (LFHD/RFHD, LeftArm/RightArm, l_knee/r_knee, after any "Subject:"
  // prefix), headings that put the left markers on the mesh's right are rejected: a body is
  // close to symmetric front to back, and ICP alone cannot tell the two apart.
  Vec3f mesh_front = Vec3f::UnitZ();
  bool use_side_labels = true;
  std::optional<Vec3f> markers_up;            // the markers' up; default: detected (see below)
  bool scale = false;                         // ICP refits the scale too (default: scale from heights)
  bool icp = true;                            // false: coarse alignment only
  int headings = 12;                          // heading candidates (>= 1)
  int icp_iterations = 40;
  double too_far_fraction = 0.05;             // flag distance, fraction of the mesh height
  // Markers are points inside the body (BVH joint centres) rather than on the skin: the scale
  // is not re-fitted by ICP (the surface would pull the points outwards).
  bool interior_points = false;
  // With interior_points: each marker's parent marker (input order; -1 for a root), as a BVH
  // skeleton gives it. Empty: no skeleton. With one, limbs posed differently from the mesh's (a
  // T-posed clip on an A-posed mesh) are swung about their joint before the snap (step 2b below).
  std::vector<int> parents;
  // Only triangles of this face label (OBJ group, glTF primitive name) are targets; empty: all.
  // The largest connected part of those is used.
  std::string target_label;
};

// One limb turned by step 2b: every joint below `joint` rotated by `rotation` (mesh space) about
// that joint.
struct LimbSwing {
  std::size_t joint = 0;
  Mat3d rotation = Mat3d::Identity();
};

struct MappedMarker {
  std::string name;
  std::uint32_t vertex = kInvalidIndex;  // file vertex id; kInvalidIndex for an unused marker
  Vec3f aligned = Vec3f::Zero();         // the marker after alignment, mesh space
  float distance = 0;                    // from `aligned` to the vertex, mesh units
  bool used = false;                     // the marker was valid in the frame
  bool too_far = false;                  // distance > too_far_fraction * height
  bool shared_vertex = false;            // its nearest vertex went to another marker
};

struct MappingResult {
  std::vector<MappedMarker> markers;     // input order
  double scale = 1.0;                    // marker -> mesh: mesh = scale * R * p + t
  Mat3d rotation = Mat3d::Identity();
  Vec3d translation = Vec3d::Zero();
  double rms = 0;                        // RMS marker-to-surface distance after ICP (mesh units)
  double height = 0;                     // mesh height along mesh_up
  double heading_deg = 0;                // chosen heading candidate
  std::size_t side_pairs = 0;            // left/right marker pairs found in the names
  std::size_t side_pairs_correct = 0;    // of those, left marker on the mesh's left
  int iterations = 0;                    // ICP iterations of the chosen candidate
  std::vector<LimbSwing> swings;         // what step 2b turned, in order (joint: input index)
  std::vector<std::string> warnings;
  std::vector<std::uint32_t> target_triangles;  // file triangle ids of the part mapped onto
};

// Left/right pairs among marker names: (index of the left one, index of the right one).
std::vector<std::pair<std::size_t, std::size_t>> side_pairs(std::span<const std::string> names);

// Detected up direction of a standing subject's markers: the coordinate axis of largest extent,
// signed so that the markers' mean lies above the middle of that extent (more markers sit on
// the upper body). Needs >= 3 points.
Vec3f detect_markers_up(std::span<const Vec3f> points);

// Maps markers (names[k] at points[k], valid[k] != 0; valid empty = all valid) onto the mesh.
// Throws InputError("", "", reason) when fewer than 3 markers are valid or finite, the sizes
// differ, the mesh has no triangles (of the target label), or has fewer usable vertices than
// markers.
// Deterministic.
MappingResult map_markers(const Mesh& mesh, std::span<const std::string> names, std::span<const Vec3f> points,
                          std::span<const std::uint8_t> valid, const MappingOptions& options = {});

}  // namespace boneless::markers
