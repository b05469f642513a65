// Reference solve: Gauss-Newton with line search on the full-resolution energy of dissertation
// chapter 6, eq. 6.3, run to convergence.
#include "solver/reference_solve.h"

#include <memory>

#include "core/error.h"
#include "core/thread_pool.h"

namespace boneless::solver {

ReferenceResult reference_solve(const Rig& rig, std::span<const Vec3f> targets, std::span<const std::uint8_t> valid,
                                std::span<const Vec3d> start, const ReferenceOptions& options) {
  const Hierarchy& h = rig.hierarchy;
  BONELESS_ASSERT(targets.size() == rig.marker_count(), "one target per marker");
  BONELESS_ASSERT(start.size() == h.vertex_count, "start has one position per welded vertex");
  const EncodedSet full = encode_mesh(rig.welded_positions, rig.welded_triangles);
  GaussNewtonSolver solver(full, h.markers, h.vertex_count);
  std::unique_ptr<ThreadPool> pool;
  if (options.threads != 1) pool = std::make_unique<ThreadPool>(options.threads);
  std::vector<std::uint8_t> fixed(rig.marker_count());
  ReferenceResult result;
  result.positions.assign(start.begin(), start.end());
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    fixed[k] = (valid.empty() || valid[k]) && targets[k].allFinite();
    if (fixed[k]) result.positions[h.markers[k]] = targets[k].cast<double>();
  }
  GaussNewtonOptions gopt;
  gopt.mode = options.mode;
  gopt.max_iterations = options.max_iterations;
  gopt.relative_tolerance = options.relative_tolerance;
  gopt.max_line_search = 30;
  result.stats = solver.solve(result.positions, fixed, gopt, pool.get());
  const double norm = 1.0 / (rig.diagonal * rig.diagonal);
  result.energy = result.stats.final_energy * norm;
  result.initial_energy = result.stats.initial_energy * norm;
  return result;
}

}  // namespace boneless::solver
