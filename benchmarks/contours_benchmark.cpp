// Contour fitting (dissertation chapter 8, issue 21): one full fit (registration, HMM rounds,
// deformation) of a ~10K-vertex template to the side-view contours of a pose with the same
// connectivity. The bar: at or under 10 s per fit at 10K vertices.
#include <benchmark/benchmark.h>

#include <cmath>

#include "assets/shapes.h"
#include "offline/contours/pose_case.h"

namespace boneless::contours {
namespace {

// The humanoid leaning forward from the hips (a smooth rotation about x), arms kept.
std::vector<Vec3d> leaning(const std::vector<Vec3d>& rest, double degrees) {
  const double a = degrees * 3.14159265358979323846 / 180.0;
  std::vector<Vec3d> out;
  for (const Vec3d& p : rest) {
    const double s = std::clamp((p.y() - 0.8) / 0.4, 0.0, 1.0);
    const double w = s * s * (3 - 2 * s);
    const Eigen::AngleAxisd r(w * a, Vec3d::UnitX());
    const Vec3d pivot(0, 0.9, 0);
    out.push_back(pivot + r * (p - pivot));
  }
  return out;
}

void BM_FitHumanoid10K(benchmark::State& state) {
  const Mesh m = make_humanoid(10000);
  std::vector<Vec3d> rest;
  for (const Vec3f& p : m.positions) rest.push_back(p.cast<double>());
  const std::vector<Vec3d> pose = leaning(rest, 30.0);
  PoseCaseOptions options;
  FitOptions fit;
  double px = 0, rounds = 0, before = 0, after = 0;
  for (auto _ : state) {
    const PoseCaseResult r = run_pose_case(rest, pose, m.triangles, options, fit);
    px = r.views[0].distance.mean_px;
    rounds = double(r.rounds);
    before = r.error_before;
    after = r.error_after;
    benchmark::DoNotOptimize(r.fitted.data());
  }
  state.counters["vertices"] = double(rest.size());
  state.counters["rounds"] = rounds;
  state.counters["mean_px"] = px;
  state.counters["err_before"] = before;
  state.counters["err_after"] = after;
}
BENCHMARK(BM_FitHumanoid10K)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

}  // namespace
}  // namespace boneless::contours
