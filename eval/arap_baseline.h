// A plain as-rigid-as-possible surface deformation (Sorkine & Alexa, "As-Rigid-As-Possible
// Surface Modeling", SGP 2007), written from the paper for `boneless edit --method arap` and the
// pose-reconstruction table: the library may not link CGAL (GPL; its ARAP stays in benchmarks/).
// Cells are the vertices' one-ring spokes, weights the cotangent weights clamped positive, the
// handles hard constraints; the global system is factored once and every solve starts from the
// previous result (warm start).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::eval {

struct ArapReport {
  int iterations = 0;           // local/global iterations run
  std::vector<double> energy;   // ARAP energy after each iteration (non-increasing)
  double seconds_factor = 0, seconds_solve = 0;
};

class ArapDeformer {
 public:
  // rest: positions; triangles index below rest.size() (any triangle soup: non-manifold and
  // boundary edges are fine); handles: distinct ids below rest.size() (BONELESS_ASSERT).
  // Vertices on no triangle keep their rest position. Factors the system here.
  ArapDeformer(std::span<const Vec3d> rest, std::span<const Tri> triangles, std::span<const std::uint32_t> handles);
  ~ArapDeformer();
  ArapDeformer(const ArapDeformer&) = delete;
  ArapDeformer& operator=(const ArapDeformer&) = delete;

  // Handle k at targets[k]; local/global iterations from the previous result (the first call:
  // one global step with identity rotations, the linear solution), at most `iterations`,
  // stopping when the energy drops by less than `tolerance` (relative) in an iteration.
  // Returns every vertex. Never throws for finite targets.
  std::vector<Vec3d> deform(std::span<const Vec3d> targets, int iterations = 50, double tolerance = 1e-4,
                            ArapReport* report = nullptr);

  // Forgets the previous result (the next deform starts from the rest pose again).
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace boneless::eval
