// The convexity error of chapter 7, eq. 7.1, measured from scratch for a set of triangles:
// the area-weighted mean, over the part's triangles t, of the distance from t to the part's
// convex hull C(P) along t's outward normal (from t's centroid). 0 for a convex part; in mesh
// units (divide by the diagonal for the segmentation's relative D_max).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "core/types.h"

namespace boneless::shuffler {

struct PartConvexity {
  double error = 0;        // eq. 7.1, mesh units
  double max_distance = 0; // largest dist(t, C(P)) of one triangle
  double hull_area = 0, hull_volume = 0;
};

// `faces` index `triangles`, which index `positions`. A part whose corners are all coplanar
// (within 1e-9 of its extent) is its own flat hull: error 0. An empty part gives zeros.
PartConvexity convexity_error(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                              std::span<const std::uint32_t> faces);

// eq. 7.1 for every part of a labelling (labels per triangle, 0..part_count-1). Runs the
// parts in parallel when `pool` is given.
std::vector<PartConvexity> convexity_errors(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                                            std::span<const std::uint32_t> labels, std::size_t part_count,
                                            ThreadPool* pool = nullptr);

}  // namespace boneless::shuffler
