// Scores for the contour-fitting benchmark (issue 21): there is no public contour benchmark with
// 3D truth, so a pose with the template's own connectivity is the truth. These functions compare
// a fitted template with the pose it was fitted to.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"
#include "offline/contours/contours_io.h"
#include "offline/contours/correspondence.h"

namespace boneless::contours {

// Mean per-vertex distance between `a` and `b` (same vertex count, > 0) after the similarity
// transform (rotation, uniform scale, translation; Umeyama 1991) that best maps a onto b in the
// least-squares sense, divided by b's bounding-box diagonal.
double aligned_vertex_error(std::span<const Vec3d> a, std::span<const Vec3d> b);

struct CorrespondenceScore {
  std::size_t points = 0;        // resampled contour points with a truth
  std::size_t matched = 0;       // of those, with a match
  std::size_t within = 0;        // matched within the tolerance of their true point
  double fraction_within = 0.0;  // within / points (unmatched points count as misses)
  double mean_error = 0.0;       // over matched points, as a fraction of the diagonal
};

// How close each matched silhouette vertex lies to the true point of its contour sample,
// measured on the truth pose: the sample's true point interpolates the pose positions of the
// source vertices of its contour segment (contours written by `boneless contours` carry them);
// the error is |truth[matched vertex] - true point| / diagonal(truth). Samples of contours
// without source vertices are skipped.
CorrespondenceScore score_correspondence(const ContourSet& set, const std::vector<std::vector<ContourSample>>& samples,
                                         const std::vector<std::vector<std::uint32_t>>& matches,
                                         std::span<const Vec3d> truth, double tolerance_fraction = 0.02);

}  // namespace boneless::contours
