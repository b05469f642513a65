// Morphing by interpolated pyramid coordinates: dissertation chapter 5.1, "Morphing" (the
// linear interpolation of alpha, beta and l, and the reconstruction from the previous frame).
#include "offline/pyramid/pyramid_morph.h"

#include <Eigen/SVD>

#include "core/error.h"

namespace boneless::pyramid {

std::vector<std::vector<Vec3d>> linear_morph(std::span<const Vec3d> a, std::span<const Vec3d> b, std::size_t frames) {
  BONELESS_ASSERT(a.size() == b.size() && frames >= 2, "same vertex count, two frames or more");
  std::vector<std::vector<Vec3d>> out(frames, std::vector<Vec3d>(a.size()));
  for (std::size_t k = 0; k < frames; ++k) {
    const double t = double(k) / double(frames - 1);
    for (std::size_t v = 0; v < a.size(); ++v) out[k][v] = (1 - t) * a[v] + t * b[v];
  }
  return out;
}

double signed_volume(std::span<const Vec3d> positions, std::span<const Tri> triangles) {
  double volume = 0;
  for (const Tri& t : triangles)
    volume += positions[t[0]].dot(positions[t[1]].cross(positions[t[2]]));
  return volume / 6.0;
}

void align_rigidly(std::vector<Vec3d>& x, std::span<const Vec3d> target) {
  BONELESS_ASSERT(x.size() == target.size(), "one target per vertex");
  if (x.empty()) return;
  Vec3d cx = Vec3d::Zero(), ct = Vec3d::Zero();
  for (std::size_t v = 0; v < x.size(); ++v) {
    cx += x[v];
    ct += target[v];
  }
  cx /= double(x.size());
  ct /= double(x.size());
  Mat3d h = Mat3d::Zero();
  for (std::size_t v = 0; v < x.size(); ++v) h += (x[v] - cx) * (target[v] - ct).transpose();
  const Eigen::JacobiSVD<Mat3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3d d = Mat3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) d(2, 2) = -1;
  const Mat3d r = svd.matrixV() * d * svd.matrixU().transpose();
  if (!r.allFinite()) return;
  for (Vec3d& p : x) p = r * (p - cx) + ct;
}

std::vector<std::vector<Vec3d>> morph(std::span<const Vec3d> a, std::span<const Vec3d> b,
                                      std::span<const Tri> triangles, const MorphOptions& options,
                                      std::vector<MorphFrameReport>* report) {
  BONELESS_ASSERT(a.size() == b.size() && options.frames >= 2, "same vertex count, two frames or more");
  const std::size_t n = a.size(), frames = options.frames;
  Solver solver(a, triangles, {}, options.threads);
  const MeshCoordinates ca = solver.coordinates();
  const MeshCoordinates cb = compute_mesh_coordinates(solver.rings(), b);
  SolveOptions solve = options.solve;
  solve.normalise_scale = true;
  solve.progress = nullptr;

  std::vector<std::vector<Vec3d>> out(frames);
  if (report) report->assign(frames, MorphFrameReport{});
  out.front().assign(a.begin(), a.end());
  out.back().assign(b.begin(), b.end());
  std::vector<Vec3d> previous(a.begin(), a.end()), linear(n);
  for (std::size_t k = 1; k + 1 < frames; ++k) {
    const double t = double(k) / double(frames - 1);
    for (std::size_t v = 0; v < n; ++v) linear[v] = (1 - t) * a[v] + t * b[v];
    solver.set_coordinates(interpolate(solver.rings(), ca, cb, t));
    SolveReport r;
    std::vector<Vec3d> x = solver.solve({}, previous, solve, &r);
    for (std::size_t v = 0; v < n; ++v)
      if (solver.rings().valence(std::uint32_t(v)) == 0) x[v] = linear[v];
    align_rigidly(x, linear);
    previous = x;
    out[k] = std::move(x);
    if (report) (*report)[k] = {t, r.iterations, r.residual.empty() ? 0.0 : r.residual.back()};
    if (options.progress) options.progress(double(k) / double(frames - 1));
  }
  if (report) report->back().t = 1.0;
  if (options.progress) options.progress(1.0);
  return out;
}

}  // namespace boneless::pyramid
