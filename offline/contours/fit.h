// The iterative match-and-deform loop of contour fitting (dissertation chapter 8, 8.1.1-8.1.3):
// initial registration by the user's point correspondences (held on their rays), then rounds of
// silhouette extraction, correspondence (HMM, or nearest point for comparison) and deformation,
// until the correspondences stop changing. Several views are fitted together: every round
// matches each view's contours against the template seen from that view's camera.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/types.h"
#include "offline/contours/contours_io.h"
#include "offline/contours/correspondence.h"
#include "offline/contours/deformer.h"
#include "offline/contours/silhouette.h"

namespace boneless::contours {

enum class Matcher { kHmm, kNearest };

// One image: its contours (and camera) and the user's correspondences on it.
struct FitView {
  ContourSet contours;
  std::vector<FeaturePair> features;
};

struct FitOptions {
  Matcher matcher = Matcher::kHmm;
  HmmOptions hmm;
  // Coarse to fine, as in ICP: sigma_P is the chapter's hmm.sigma_p_fraction (0.25 D) in the first
  // round and is multiplied by sigma_p_decay every round down to sigma_p_min_fraction D. The
  // chapter's proximity term is nearly flat within 10 px at 0.25 D, so without this the matches
  // slide along the contour by several pixels at convergence; but a contour farther than a few
  // sigma from the template then finds only "no match". decay = 1 (default) keeps the chapter's value.
  double sigma_p_decay = 1.0;
  double sigma_p_min_fraction = 8.0 / 512.0;
  SilhouetteOptions silhouette;
  DeformOptions deform;                  // per round
  DeformOptions registration{.max_iterations = 100, .tolerance = 1e-3};
  int max_rounds = 12;                   // match-and-deform rounds
  int min_rounds = 3;
  double stop_changed_fraction = 0.01;   // stop when fewer matches than this changed in a round
  double contour_weight = 1.0;           // soft pull of a matched vertex toward its contour ray
  // The pulls start at contour_weight_start of their weight and grow by contour_weight_growth per
  // round up to the full weight: the early, least reliable matches bend the template gently.
  double contour_weight_start = 0.1;
  double contour_weight_growth = 1.5;
  double normal_weight = 0.1;            // soft pull of its ring into the contour normal's plane
  // Contour resampling in pixels; 0: spacing_edges of the template's mean edge length in pixels
  // (sigma_C = 0.05 asks 3D steps to match contour steps within 5 %, which steps of one edge
  // cannot do; at two edges the cat's fit came to 0.7 px against 7.9 px at one).
  double spacing_px = 0.0;
  double spacing_edges = 2.0;
  double feature_snap_px = 3.0;          // a feature this close to a contour sample pins it
  std::string template_name;             // for error messages
  std::function<void(double)> progress;  // fraction of the rounds done
};

struct FitRound {
  std::size_t samples = 0;
  std::size_t matched = 0;
  double changed = 0.0;  // fraction of samples whose match changed from the previous round
  int deform_iterations = 0;
  double energy = 0.0;   // G / diagonal^2 after the round
};

struct ContourDistance {
  double mean_px = 0.0, max_px = 0.0;
  std::size_t points = 0;
};

struct FitResult {
  std::vector<Vec3d> positions;  // the fitted template (same vertex order as the input)
  // Per view, per contour, the resampled points and (last round) their matched vertex.
  std::vector<std::vector<std::vector<ContourSample>>> samples;
  std::vector<std::vector<std::vector<std::uint32_t>>> matches;
  std::vector<std::vector<std::vector<std::uint32_t>>> assigned;  // the same before the many-to-one pass
  std::vector<FitRound> rounds;
  std::vector<ContourDistance> distance;  // per view, after the fit
  double seconds = 0.0;
  double energy = 0.0;  // G / diagonal^2 of the result against the template's own encoding
};

// Fits the template (rest positions and triangles; a closed or open manifold mesh) to the views.
// Throws InputError(options.template_name, "", reason) when a view's camera sees no silhouette
// of the template after the initial registration, or a feature vertex ends behind the camera.
// Deterministic.
FitResult fit_contours(std::span<const Vec3d> rest, std::span<const Tri> triangles, std::span<const FitView> views,
                       const FitOptions& options = {});

// Distance in pixels from every contour point to the nearest visible silhouette edge of the mesh
// seen from the contour set's camera (infinite max when the mesh shows no silhouette).
ContourDistance contour_distance(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                                 const HalfedgeMesh& mesh, const ContourSet& set,
                                 const SilhouetteOptions& options = {});

}  // namespace boneless::contours
