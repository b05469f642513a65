// Segmentation of a triangle mesh into nearly convex, compact parts (dissertation chapter 7,
// section 7.1.1): potential parts from unassigned regions, seeds (a triangle close to the
// current hull plus the tetrahedron it makes with the hull's centre), growing by the insertion
// cost of eq. 7.2 while the convexity error of eq. 7.1 stays under D_max, repeated until the
// parts stop changing and cover the mesh; then adjacent parts whose union is still under the
// bound are merged, tiny parts absorbed, and the boundaries settled onto concave creases.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/thread_pool.h"
#include "core/types.h"

namespace boneless::shuffler {

struct SegmentOptions {
  double dmax = 0.008;            // D_max: largest convexity error of a part, / bounding-box diagonal
  double alpha = 0.3;             // eq. 7.2's trade-off between convexity and compactness
  std::size_t max_units = 1000;   // growing runs on about this many patches (units.h)
  int max_rounds = 40;            // stage 1 repetitions (new potential parts)
  int max_reseeds = 4;            // stage 2-3 repetitions per round (Lloyd iterations)
  std::size_t max_parts = 200;    // beyond this the rest is flooded into neighbouring parts
  double merge_dmax = -1;         // bound for merging two adjacent parts; < 0: same as dmax
  double min_part_area = 0.004;   // parts below this fraction of the surface are absorbed
  int refine_passes = 6;          // boundary settling passes (0: none)
  ThreadPool* pool = nullptr;     // optional, for the per-part measurements
  std::function<void(double)> progress;  // called with 0..1 (may be empty)
};

struct Segmentation {
  std::vector<std::uint32_t> labels;  // one per input triangle, 0..part_count-1, numbered by first triangle
  std::size_t part_count = 0;
  std::size_t grown_parts = 0;        // parts when the growing loop ended (before merging)
  int rounds = 0;                     // stage-1 rounds the loop ran
  double max_error = 0;               // largest eq. 7.1 error of a final part, / diagonal
};

// Segments the mesh. Triangles must index below positions.size(); triangles with a repeated
// corner or zero area take a neighbour's label. An empty mesh gives an empty segmentation.
Segmentation segment(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                     const SegmentOptions& options = {});

// The same growing loop alone (no merging, absorbing or settling): per-triangle part ids.
// For tests of the chapter's loop itself and for the D_max / part-count comparison.
std::vector<std::uint32_t> grow_convex_parts(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                                             const SegmentOptions& options, int* rounds = nullptr);

}  // namespace boneless::shuffler
