// CGAL's Surface_mesh_deformation (as-rigid-as-possible, Sorkine & Alexa 2007) behind plain
// arrays, for the benchmark-side comparisons (arap_comparison_benchmark, accuracy_arap). The
// whole mesh is the region of interest; the given vertices are the control (hard) constraints.
// Benchmark-only dependency (libcgal-dev); the library never includes this.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/types.h"

namespace boneless::bench {

// kPlain: Sorkine & Alexa's spokes-and-rims ARAP; kSre: CGAL's SRE_ARAP (Levi & Gotsman 2015,
// smoothed rotations: the bending term keeps point handles from making spikes), alpha = CGAL's
// default 0.02 unless given.
enum class ArapVariant { kPlain, kSre };

class ArapDeformer {
 public:
  // positions/triangles: the rest mesh (welded: one vertex per position); controls: vertex ids
  // held at targets. Preprocesses (factors the system) here; throws std::runtime_error when CGAL
  // refuses (e.g. a non-manifold mesh).
  ArapDeformer(std::span<const Vec3d> positions, std::span<const Tri> triangles, std::span<const std::uint32_t> controls,
               ArapVariant variant = ArapVariant::kPlain, double sre_alpha = 0.02);
  ~ArapDeformer();
  ArapDeformer(const ArapDeformer&) = delete;
  ArapDeformer& operator=(const ArapDeformer&) = delete;

  // Moves control k to targets[k] and runs `iterations` ARAP iterations starting from the current
  // pose (the previous call's result: warm start, as a player would). Returns every vertex.
  std::vector<Vec3d> deform(std::span<const Vec3f> targets, unsigned iterations);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace boneless::bench
