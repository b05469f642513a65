// The accuracy harness: a skinned, animated glTF character is the ground truth; K of its
// vertices (chosen by the marker suggester on the rest pose) are the markers; the rest pose is
// baked; every frame of the animation is decoded from the markers' true positions, and the
// decoded vertices are compared with the true ones. The same frames go through the linear
// Laplacian baseline with the same markers. Errors are percentages of the character's height
// (extent of the rest pose along +Y, glTF's up).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "meshio/gltf_io.h"
#include "core/types.h"

namespace boneless::solver {
struct Rig;
}

namespace boneless::eval {

// A further baseline run on the same frames with the same markers (the benchmarks' CGAL ARAP,
// which the library cannot depend on). `make` is called once per run, after the bake, with the rig
// and the per-marker valid flags (dropped markers 0); the solve it returns is called once per
// frame, in order, with every marker's target (rig order) and returns welded positions.
using BaselineSolve = std::function<std::vector<Vec3d>(std::span<const Vec3f> targets)>;
struct ExtraBaseline {
  std::string name;  // JSON key and text label, e.g. "arap"
  std::function<BaselineSolve(const solver::Rig& rig, std::span<const std::uint8_t> valid)> make;
};

struct AccuracyOptions {
  std::size_t markers = 40;
  double fps = 30.0;        // frames sampled per second of animation, first to last key inclusive
  int animation = 0;        // which glTF animation
  double drop_fraction = 0; // fraction of the markers lost for the whole run (random, seeded)
  std::uint64_t seed = 1;   // for the dropped subset
  unsigned threads = 1;     // decoder and bake threads
  bool laplacian = true;    // run the Laplacian baseline too
  double extremity_weight = 1.0, curvature_weight = 0.5;  // marker suggester bias (marker_suggest.h)
  // Decoder overrides for diagnosis (< 0: the decoder's defaults, which is what a player uses).
  int gn_iterations = -1, relax_sweeps = -1;
  int arap_iterations = -1, arap_full_iterations = -1;  // kArap's iteration counts (decoder.h)
  double soft_misfit = -1;  // robust markers (decoder.h); < 0: the decoder's default
  bool arap = false;  // decode with ShapeEnergy::kArap (issue 15; the decoder's default since)
  bool mean_value = false;  // decode with eq. 6.3's G (ShapeEnergy::kMeanValue), the default before
  ExtraBaseline extra;       // run when extra.make is set
  std::size_t worst = 0;    // report this many vertices with the largest boneless error (diagnostic)
  // Called after each frame with the fraction done (0..1), from the calling thread.
  std::function<void(double)> progress;
};

// The most any triangle edge of a pose is stretched and squashed against the rest mesh:
// max over edges of |e| / |e_rest| and of |e_rest| / |e| (1 for a rigid motion). Edges of zero
// rest length are skipped; an edge collapsed to zero length squashes by +infinity.
struct EdgeStretch {
  double stretch = 1.0;
  double squash = 1.0;
};
EdgeStretch edge_stretch(std::span<const Vec3d> rest, std::span<const Vec3d> pose, std::span<const Tri> triangles);

struct MethodFrame {
  double mean_pct = 0;  // mean vertex error, % of height
  double max_pct = 0;   // max vertex error, % of height
  double energy = 0;    // normalised full-resolution G of the result (dropped markers free)
  std::size_t folds = 0;  // triangles inverted in their local frame (eval/fold_count.h); truth's excluded
  double stretch = 1.0, squash = 1.0;  // edge_stretch of the welded result
};

struct FrameAccuracy {
  double time = 0;
  MethodFrame boneless, laplacian, extra;
  double truth_energy = 0;  // normalised G of the ground truth itself
  bool fell_back = false;   // the decoder kept the last good pose
};

struct MethodSummary {
  double mean_error_pct = 0;         // mean over all frames and vertices
  double max_error_pct = 0;          // max over all frames and vertices
  double worst_frame_mean_pct = 0;   // largest per-frame mean
  double mean_energy = 0, max_energy = 0;
  double ms_per_frame = 0;           // wall time per frame (decode or Laplacian solve)
  std::size_t max_folds = 0;         // most inverted triangles in one frame (not inverted in the truth)
  std::size_t frames_with_folds = 0;
  double max_stretch = 1.0, max_squash = 1.0;  // largest per-frame edge stretch and squash
};

// A vertex with a large error over the animation, for finding out where and why.
struct WorstVertex {
  std::uint32_t vertex = 0;        // file vertex id
  double max_pct = 0;              // its largest boneless error, % of height
  double time = 0;                 // when
  double laplacian_pct = 0;        // Laplacian error at that vertex in that frame
  std::string joint;               // node name of its largest skin weight
  double height_fraction = 0;      // rest height above the lowest point, fraction of height
  double marker_distance_pct = 0;  // rest distance to the nearest marker (Euclidean), % of height
  std::string nearest_marker;      // its name
  std::uint32_t component_markers = 0;  // markers on its edge-connected part of the welded mesh
};

struct AccuracyReport {
  std::string file;
  int animation = 0;
  std::size_t vertices = 0, welded_vertices = 0, triangles = 0;
  std::size_t markers = 0;
  std::vector<std::uint32_t> marker_vertices;  // file vertex ids, suggester order
  std::vector<std::uint32_t> dropped;          // indices into marker_vertices
  double height = 0;
  double fps = 0;
  double bake_seconds = 0;
  std::vector<FrameAccuracy> frames;
  MethodSummary boneless, laplacian, extra;
  bool have_laplacian = false;
  std::string extra_name;                  // empty: no extra baseline ran
  std::size_t frames_boneless_better_than_extra = 0;
  std::size_t frames_boneless_better = 0;  // frames whose boneless mean error < Laplacian's
  std::size_t frames_fell_back = 0;
  std::vector<WorstVertex> worst;          // largest boneless errors, descending (options.worst)
  std::size_t components = 0;              // edge-connected parts of the welded mesh
  std::size_t components_without_markers = 0;
};

// Runs the harness on a read asset (see the file comment). `file` names it in errors and in
// the report. Throws InputError when the asset has no skinned mesh, no such animation (an asset
// without animations is rejected too: there is nothing to measure), fewer usable vertices than
// markers, or drop_fraction outside [0, 1) or leaving fewer than 3 markers. Deterministic for
// given options (apart from the timings).
AccuracyReport run_accuracy(const GltfAsset& asset, const AccuracyOptions& options, const std::string& file = "");

// JSON text of a report: top level file, frames, markers, height, ..., "boneless" and
// "laplacian" objects with mean_error_pct, max_error_pct, worst_frame_mean_pct, mean_energy,
// max_energy, ms_per_frame; with per_frame, a "per_frame" array of {time, boneless: {mean_pct,
// max_pct, energy}, laplacian: {...}, truth_energy}.
std::string accuracy_json(const AccuracyReport& report, bool per_frame);

// A few human-readable lines (summary and the worst frames).
std::string accuracy_text(const AccuracyReport& report);

}  // namespace boneless::eval
