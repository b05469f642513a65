// The classic linear baseline of dissertation chapter 6 (Table 6.3, "Alexa [4]"): Laplacian
// (differential) coordinates kept in the global frame, with the same hard marker constraints.
#pragma once

#include <span>
#include <vector>

#include "solver/rig.h"

namespace boneless::solver {

// Minimises sum_i ||(I - W) V - delta||^2 over every row, held markers' included (the terms of
// G), with delta = (I - W) V_rest and W the full-resolution mean-value weights (1/m for boundary
// vertices), markers with valid[k] != 0 (empty: all) held at targets[k]. Returns welded positions. One sparse factorisation; for tests and benchmarks.
// Throws InputError when no marker is usable (the system would be singular).
std::vector<Vec3d> laplacian_deform(const Rig& rig, std::span<const Vec3f> targets,
                                    std::span<const std::uint8_t> valid = {});

}  // namespace boneless::solver
