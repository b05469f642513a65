// Cross-parameterization and compatible remeshing of two closed genus-0 meshes with matching
// feature vertices (dissertation chapter 3, Kraevoy & Sheffer style):
//   1. a common base domain: the features triangulated by matching paths on both meshes;
//   2. each patch mapped onto its base triangle (mean value), then smoothed across patch
//      boundaries, giving a bijective, continuous map A <-> B that sends features to features;
//   3. compatible meshes: one connectivity with A's geometry and B's, refined where B needs it.
//
// Typical use (what `boneless crossparam` does):
//   const auto pairs = crossparam::read_features_json("F.json");
//   const auto result = crossparam::cross_parameterize(a, b, pairs, {}, {"A.off", "B.off"});
//   crossparam::write_outputs(result, "OUTDIR");
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace boneless::crossparam {

// One feature correspondence: vertex `a` of mesh A matches vertex `b` of mesh B (0-based ids in
// the files' own vertex order).
struct FeaturePair {
  std::uint32_t a = 0, b = 0;
};

struct Options {
  // Rounds of stretch reweighting of the patch parameterization (0: plain mean value).
  int stretch_rounds = 8;
  // Smoothing across patch boundaries (chapter 3.1.2); 0 sweeps keeps the patch-wise map. Off by
  // default: on the SHREC'07 pairs it made the round trip worse on every pair measured and the
  // landmark error worse on most (BENCHMARKS.md); --smoothing-sweeps 60 turns it on.
  int smoothing_sweeps = 0;
  // Rings around each feature that the smoothing leaves in place.
  int smoothing_frozen_rings = 2;
  // Compatible remeshing: split edges until the compatible mesh is within this fraction of the
  // target's bounding-box diagonal (the chapter's epsilon), at most `remesh_rounds` rounds.
  double remesh_tolerance = 0.004;
  int remesh_rounds = 20;
  bool remesh = true;
  // Layout: paths this much longer than the plain shortest distance count as swirls.
  double swirl_ratio = 3.0;
  // Layout: extra cost of a pair of paths whose lengths (relative to their meshes) differ.
  double mismatch_weight = 0.0;
  // Progress in [0, 1] with the stage name; may be empty.
  std::function<void(double, const char*)> progress;
};

// A point on the other mesh: its triangle (file order, after triangulation) and barycentric
// weights on that triangle's three corners (summing to 1).
struct SurfacePoint {
  std::uint32_t triangle = 0;
  std::array<float, 3> w{1, 0, 0};
};

struct ParamStats {
  std::size_t flipped = 0;     // triangles whose image on the base domain is inverted
  std::size_t degenerate = 0;  // triangles whose image has (almost) zero area
  double distortion_mean = 0;  // sigma_max / sigma_min of each triangle's map to the base
  double distortion_max = 0;
};

struct Report {
  std::size_t features = 0, patches = 0, paths = 0;
  std::size_t steiner_vertices[2] = {0, 0};  // vertices added by the layout, on A and on B
  std::size_t swirl_fallbacks = 0;           // paths taken although they failed the swirl test
  ParamStats initial[2], smoothed[2];        // per mesh, before and after smoothing
  std::size_t smoothing_moves[2] = {0, 0}, smoothing_flips_undone[2] = {0, 0};
  std::size_t compatible_vertices = 0, compatible_triangles = 0, remesh_splits = 0;
  double remesh_error[2] = {0, 0};  // largest estimated error of a_compatible / b_compatible,
                                    // as a fraction of A's / B's bounding-box diagonal
  double min_angle_degrees[2] = {0, 0};  // smallest angle of a_compatible / b_compatible
  std::vector<std::pair<std::string, double>> seconds;  // per stage, in order
};

struct Result {
  std::vector<SurfacePoint> a_to_b;  // for every vertex of A, where it lands on B
  std::vector<SurfacePoint> b_to_a;  // for every vertex of B, where it lands on A
  // Base triangles as feature indices (counter-clockwise on both meshes).
  std::vector<std::array<std::uint32_t, 3>> base_triangles;
  // Base triangle (patch) of each triangle of A and of B, from its centroid's image.
  std::vector<std::uint32_t> a_patch, b_patch;
  // Compatible meshes: the same triangles, A's and B's geometry. a_compatible refines A (its
  // surface is A's); b_compatible's vertices lie on B.
  Mesh a_compatible, b_compatible;
  Report report;
};

// Checks what cross_parameterize needs and throws InputError (one line, naming the mesh or
// the feature and where) when: a mesh is not closed (first boundary vertex), not manifold (first
// non-manifold vertex or edge), not consistently oriented, not one component, not genus 0, has a
// vertex on no triangle; a feature id is out of range; a vertex is used by two features; fewer
// than 4 pairs.
void validate_input(const Mesh& a, const Mesh& b, std::span<const FeaturePair> pairs,
                    const std::array<std::string, 2>& names);

// The whole chapter-3 pipeline. Meshes are used as given (their vertex order is kept; vertices
// on no triangle are not allowed). Validates first (validate_input). Throws InputError when the
// layout cannot be embedded, naming the features of the patch that could not be split.
Result cross_parameterize(const Mesh& a, const Mesh& b, std::span<const FeaturePair> pairs, const Options& options,
                          const std::array<std::string, 2>& names);

// Position on `mesh` of a surface point (its triangle must index `mesh.triangles`).
Vec3f evaluate(const Mesh& mesh, const SurfacePoint& p);

// Feature files. JSON: {"pairs": [[a_vertex, b_vertex], ...]}. VTS (SHREC'07 landmarks): one
// vertex id per line, optionally followed by x y z; `base` is subtracted (0 for SHREC, 1 for
// TOSCA). The two VTS files must have the same number of lines. InputError names file and line.
std::vector<FeaturePair> read_features_json(const std::filesystem::path& path);
std::vector<FeaturePair> read_features_vts(const std::filesystem::path& a_path, const std::filesystem::path& b_path,
                                           std::uint32_t base = 0);

// Writes OUTDIR/a_to_b.json, b_to_a.json ({"map": [[triangle, w0, w1, w2], ...]}),
// a_compatible.obj and b_compatible.obj, creating OUTDIR if needed; each file atomically.
void write_outputs(const Result& result, const std::filesystem::path& outdir);
// PNG of A and B side by side, each triangle in the colour of its patch, features numbered by
// their pair index (offline/preview). Throws InputError on I/O failure.
void write_patch_png(const Mesh& a, const Mesh& b, const Result& result, std::span<const FeaturePair> pairs,
                     const std::filesystem::path& path);
// PNG of `frames` (>= 2) steps of the linear morph a_compatible -> b_compatible, each triangle
// coloured by a checkerboard painted on A (the texture transfer): frame 0 is A, the last is B.
void write_morph_png(const Result& result, int frames, const std::filesystem::path& path);
// The report as JSON (stages' seconds, patch count, flips, distortion, remeshing).
std::string report_json(const Report& report);

}  // namespace boneless::crossparam
