// Baseline for the cross-parameterization harness: Orbifold Tutte embeddings (Aigerman and
// Lipman 2015, CGAL's Orbifold_Tutte_parameterizer_3, parallelogram orbifold) of A and B with the
// same four corresponding cones, composed through the shared orbifold. Benchmark-only (CGAL, GPL).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/mesh.h"

namespace boneless::bench {

// Where each vertex `queries_a` of A lands on B (a point on B's surface), mapping A's
// embedding onto B's: a point of the plane is looked up in B's embedding, also through the
// orbifold's symmetries (half turns about the cone images and the translations they compose).
// Throws std::runtime_error when CGAL reports an error.
std::vector<Vec3f> orbifold_tutte_map(const Mesh& a, const Mesh& b, const std::array<std::uint32_t, 4>& cones_a,
                                      const std::array<std::uint32_t, 4>& cones_b,
                                      std::span<const std::uint32_t> queries_a);

}  // namespace boneless::bench
