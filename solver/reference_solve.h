// Full-resolution Gauss-Newton to convergence (slow; reference quality for tests and benchmarks).
#pragma once

#include <span>
#include <vector>

#include "solver/internal/gauss_newton.h"
#include "solver/rig.h"

namespace boneless::solver {

struct ReferenceOptions {
  HessianMode mode = HessianMode::kFixed;
  int max_iterations = 400;
  double relative_tolerance = 1e-7;
  unsigned threads = 1;
};

struct ReferenceResult {
  std::vector<Vec3d> positions;  // welded vertices
  double energy = 0.0;           // normalised full-resolution G at the result
  double initial_energy = 0.0;   // normalised G at `start`
  GaussNewtonStats stats;
};

// Minimises the full-resolution G (every vertex's own mean-value encoding in the rest mesh)
// starting from `start` (welded positions, e.g. a decoder result), markers with valid[k] != 0
// (empty: all) held at targets[k]. Non-finite targets count as invalid.
ReferenceResult reference_solve(const Rig& rig, std::span<const Vec3f> targets, std::span<const std::uint8_t> valid,
                                std::span<const Vec3d> start, const ReferenceOptions& options = {});

}  // namespace boneless::solver
