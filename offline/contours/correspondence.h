// Contour-to-silhouette correspondence (dissertation chapter 8, 8.1.2): for every contour point a
// template silhouette vertex, found by a hidden Markov model (states: silhouette vertices;
// observations: the points along one contour) solved with Viterbi, or, for comparison, by the
// nearest silhouette vertex in the image.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"
#include "offline/contours/camera.h"
#include "offline/contours/contours_io.h"

namespace boneless::contours {

// One point of a contour as the matcher uses it: contours are resampled at a uniform arc-length
// spacing so that consecutive points are about one template edge apart.
struct ContourSample {
  Vec2d pixel = Vec2d::Zero();
  Vec2d normal = Vec2d::Zero();  // unit, in the image (the tangent turned by 90 degrees)
  std::uint32_t contour = 0;     // index in the ContourSet
  std::uint32_t segment = 0;     // the source polyline segment points[segment] -> points[segment + 1]
  double t = 0.0;                // where on it, in [0, 1]
};

// Resamples every contour at arc-length spacing `spacing` (pixels, > 0), keeping both ends of an
// open contour; a closed contour includes its closing segment. Result[c] holds contour c's
// samples in order (at least 2 each).
std::vector<std::vector<ContourSample>> resample_contours(const ContourSet& set, double spacing);

// The 3D normal of the silhouette the contour normal describes: the normal of the plane through
// the eye that contains the contour's tangent line, turned to the side of `normal` (chapter 8
// lifts the normal with z = 0; this is its perspective form).
Vec3d lift_normal(const Camera& camera, const Vec2d& pixel, const Vec2d& normal);

// What the matcher sees of the current template.
struct TemplateView {
  const Camera* camera = nullptr;
  std::span<const Vec3d> positions;                // every vertex
  std::span<const Vec3d> normals;                  // unit vertex normals
  std::span<const std::uint32_t> silhouette;       // the candidate vertices (visible silhouette)
};

// Orients each contour's normals so that they agree with the template's: per contour, the sum
// over its samples of lift_normal . (normal of the nearest silhouette vertex) decides whether
// every normal of that contour is flipped. Traced contours then need no orientation convention.
void orient_normals(std::vector<std::vector<ContourSample>>& samples, const TemplateView& view);

struct HmmOptions {
  double sigma_p_fraction = 0.25;  // sigma_P = 0.25 D, D the larger image side (chapter 8)
  double sigma_n = 1.0;            // sigma_N (chapter 8)
  double sigma_c = 0.05;           // sigma_C (chapter 8)
  std::size_t max_candidates = 24;  // most likely candidates kept per observation
  // A silhouette vertex is a candidate when its proximity term is at least this log value
  // (-8: about 2 sqrt(sigma_P) pixels, 23 px at D = 512).
  double min_proximity_log = -8.0;
  std::size_t min_candidates = 4;  // the nearest vertices are candidates even outside that radius
  // "No match" state of an observation (a contour point the template cannot explain): its
  // emission log, and the transition log into or out of it (chapter 8: a point may have no match).
  // With sigma_C = 0.05 a step whose length is 20 % off already costs about -40, and vertex
  // steps are rarely closer than that, so "no match" must cost more than a poor step or it wins
  // (measured on the cat: at -8 two thirds of the points chose no match, at -300 under a tenth).
  double null_emission_log = -300.0;
  double null_transition_log = -50.0;
  // d_C from the vertices' projected distance instead of their 3D distance (see match_hmm).
  bool continuity_in_image = false;
};

// A contour point pinned to a template vertex (a user correspondence on the contour: "User-
// specified point-to-vertex correspondences force the HMM solution to pass through a given point
// in the trellis").
struct ForcedMatch {
  std::uint32_t contour = 0;
  std::uint32_t sample = 0;
  std::uint32_t vertex = 0;
};

// Log emission of vertex v for a sample: -1/2 (d_P / sigma_P)^2 - 1/2 ((d_N - 1) / sigma_N)^2 with
// d_P the squared pixel distance and d_N = lift_normal . n_v (chapter 8, as written there).
double emission_log(const TemplateView& view, const ContourSample& sample, const Vec3d& lifted_normal,
                    std::uint32_t v, const HmmOptions& options);

// The HMM correspondence: per contour, Viterbi over the candidates of each sample with the
// transition log -1/2 ((d_C - 1) / sigma_C)^2, d_C = |v_b - v_a|^2 / |p_t - p_{t-1}|^2 (3D distance
// in pixels at the vertices' depth, contour distance in pixels), then many-to-one matches
// resolved: each vertex keeps only its most likely sample (by emission). Returns per contour, per
// sample, the matched vertex or kInvalidIndex. `assigned`, when non-null, receives the Viterbi
// path's vertex for every sample before the many-to-one pass (kInvalidIndex for "no match").
// Deterministic.
std::vector<std::vector<std::uint32_t>> match_hmm(const std::vector<std::vector<ContourSample>>& samples,
                                                  const TemplateView& view, std::span<const ForcedMatch> forced,
                                                  const HmmOptions& options = {},
                                                  std::vector<std::vector<std::uint32_t>>* assigned = nullptr);

// Nearest-point matching (the comparison): each sample takes the nearest silhouette vertex in the
// image within the same candidate radius as the HMM's, many-to-one resolved by distance. Forced
// matches are kept as given. `assigned` as for match_hmm.
std::vector<std::vector<std::uint32_t>> match_nearest(const std::vector<std::vector<ContourSample>>& samples,
                                                      const TemplateView& view, std::span<const ForcedMatch> forced,
                                                      const HmmOptions& options = {},
                                                      std::vector<std::vector<std::uint32_t>>* assigned = nullptr);

}  // namespace boneless::contours
