// Morphing by pyramid coordinates (dissertation chapter 5.1, "Morphing"): two meshes with one
// connectivity; each in-between frame interpolates the coordinates (angles and lengths), not
// the positions, and reconstructs the shape from them, starting from the previous frame.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "core/types.h"
#include "offline/pyramid/pyramid_solve.h"

namespace boneless::pyramid {

struct MorphOptions {
  std::size_t frames = 10;  // frames written, both ends included (>= 2)
  // Rounds per frame. normalise_scale is always on here: the coordinates fix a shape up to a
  // similarity, and the interpolated lengths fix its size.
  SolveOptions solve{.max_iterations = 60, .tolerance = 1e-5, .stretch = false, .scale_free = false, .rotation_rounds = 0,
                     .normalise_scale = true, .progress = nullptr};
  unsigned threads = 1;
  // Called after each frame with the fraction done (0..1), from the calling thread.
  std::function<void(double)> progress;
};

struct MorphFrameReport {
  double t = 0;          // interpolation parameter of the frame
  int iterations = 0;    // rounds run (0 for the two ends)
  double residual = 0;   // the reconstruction's RMS residual / diagonal (solve's last residual)
};

// Frames from a (t = 0) to b (t = 1), t_k = k / (frames - 1). The ends are a and b themselves;
// each in-between is reconstructed from coordinates (1 - t) c(a) + t c(b), scaled so that its
// projected edge lengths sum to the interpolated ones, and placed by the rigid motion that best
// aligns it with (1 - t) a + t b (no control trajectories: the chapter's morph "can also take
// into account" them; ours does not). a and b: one position per vertex each, triangles index
// below; BONELESS_ASSERT on sizes (the CLI checks its inputs first). Vertices on no triangle
// move linearly. Deterministic.
std::vector<std::vector<Vec3d>> morph(std::span<const Vec3d> a, std::span<const Vec3d> b,
                                      std::span<const Tri> triangles, const MorphOptions& options,
                                      std::vector<MorphFrameReport>* report = nullptr);

// The baseline: frames of (1 - t) a + t b.
std::vector<std::vector<Vec3d>> linear_morph(std::span<const Vec3d> a, std::span<const Vec3d> b, std::size_t frames);

// Signed volume enclosed by the triangles (sum of det(p0, p1, p2) / 6): the mesh's volume when
// it is closed and oriented outward; for a mesh with small holes, close to it.
double signed_volume(std::span<const Vec3d> positions, std::span<const Tri> triangles);

// `x` moved by the rotation and translation that best align it with `target` (least squares
// over all vertices, Kabsch; no reflection, no scale).
void align_rigidly(std::vector<Vec3d>& x, std::span<const Vec3d> target);

}  // namespace boneless::pyramid
