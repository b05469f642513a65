// The pose-reconstruction and morph tables of issue 19 (BENCHMARKS.md, "Pyramid coordinates").
//
// Poses: for each Sumner pose (poses/sumner/{cat,lion}-poses), 10 and 16 handle vertices chosen
// by the marker suggester on the reference pose are moved to their true positions; pyramid
// coordinates, the mean-value rig (bake + one decode, the `boneless edit` settings), the linear
// Laplacian baseline and ARAP place the rest. Mean vertex error against the true pose, in % of
// the reference's bounding-box diagonal.
// Morph: the low-poly cat run's frame 1 to frame 19 in 19 frames, the in-betweens against the
// true frames 2-18 (mean vertex error, % of frame 1's diagonal) and their volumes against the
// ends' mean.
// Usage: pyramid_pose_table [data dir]   (default: BONELESS_DATA or ../shared/data)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "core/mesh.h"
#include "eval/arap_baseline.h"
#include "solver/laplacian_baseline.h"
#include "meshio/mesh_io.h"
#include "offline/markers/marker_suggest.h"
#include "offline/pyramid/pyramid_morph.h"
#include "offline/pyramid/pyramid_solve.h"
#include "solver/decoder.h"
#include "solver/rig.h"

namespace {

using namespace boneless;
namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Mean distance in % of diag between welded positions x and the truth.
double mean_error(std::span<const Vec3d> x, std::span<const Vec3d> truth, double diag) {
  double s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) s += (x[i] - truth[i]).norm();
  return 100.0 * s / double(x.size()) / diag;
}

std::vector<Vec3d> welded_of(const Mesh& m, const WeldMap& map) {
  std::vector<Vec3d> out(map.welded_count());
  for (std::size_t w = 0; w < out.size(); ++w) out[w] = m.positions[map.welded_to_file[w]].cast<double>();
  return out;
}

struct Totals {
  double pyramid = 0, mean_value = 0, laplacian = 0, arap = 0;
  int poses = 0, pyramid_above_laplacian = 0;
  double seconds_pyramid = 0, seconds_arap = 0;
};

void pose_table(const fs::path& dir, const std::string& animal, std::size_t handle_count, Totals& totals) {
  const Mesh ref = read_mesh(dir / (animal + "-reference.obj"));
  const WeldedMesh welded = weld(ref);
  std::vector<Vec3d> rest;
  for (const Vec3f& p : welded.positions) rest.push_back(p.cast<double>());
  const double diag = bounding_box(welded.positions).diagonal();
  markers::SuggestOptions options;
  options.count = handle_count;
  const std::vector<std::uint32_t> handles =
      markers::suggest_marker_vertices(welded.positions, welded.triangles, options);
  std::vector<MarkerBinding> bindings;
  for (std::size_t k = 0; k < handles.size(); ++k)
    bindings.push_back({"H" + std::to_string(k), welded.map.welded_to_file[handles[k]]});
  solver::BakeOptions bake;
  bake.threads = 1;
  const auto rig = std::make_shared<const solver::Rig>(solver::bake_rig(ref, bindings, bake));
  solver::DecoderSettings settings;
  settings.gauss_newton.max_iterations = 30;
  settings.gauss_newton.relative_tolerance = 1e-5;
  settings.relax_sweeps = 10;
  auto from_rig = [&](std::span<const Vec3d> rig_welded) {
    std::vector<Vec3d> out(rest.size());
    for (std::size_t w = 0; w < out.size(); ++w) out[w] = rig_welded[rig->file_to_welded[welded.map.welded_to_file[w]]];
    return out;
  };
  pyramid::Solver pyr(rest, welded.triangles, handles);
  for (int p = 1; p <= 9; ++p) {
    char name[64];
    std::snprintf(name, sizeof name, "%s-%02d.obj", animal.c_str(), p);
    const std::vector<Vec3d> truth = welded_of(read_mesh(dir / name), welded.map);
    std::vector<Vec3d> targets;
    std::vector<Vec3f> targets_f;
    for (std::uint32_t h : handles) {
      targets.push_back(truth[h]);
      targets_f.push_back(truth[h].cast<float>());
    }
    auto t0 = std::chrono::steady_clock::now();
    pyramid::SolveReport report;
    const std::vector<Vec3d> xp = pyr.solve(targets, {}, {}, &report);
    const double sp = seconds_since(t0) + report.seconds_factor;
    solver::Decoder decoder(rig, settings);
    decoder.decode(targets_f);
    const std::vector<Vec3d> xm = from_rig(decoder.welded_positions());
    const std::vector<Vec3d> xl = from_rig(solver::laplacian_deform(*rig, targets_f));
    t0 = std::chrono::steady_clock::now();
    eval::ArapDeformer arap(rest, welded.triangles, handles);
    eval::ArapReport ar;
    const std::vector<Vec3d> xa = arap.deform(targets, 100, 1e-4, &ar);
    const double sa = seconds_since(t0);
    const double ep = mean_error(xp, truth, diag), em = mean_error(xm, truth, diag),
                 el = mean_error(xl, truth, diag), ea = mean_error(xa, truth, diag);
    std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f | %s | %d | %.2f | %.2f |\n", name, handle_count, ep, em, el,
                ea, ep <= el ? "yes" : "**no**", report.iterations, sp, sa);
    std::fflush(stdout);
    totals.pyramid += ep;
    totals.mean_value += em;
    totals.laplacian += el;
    totals.arap += ea;
    totals.seconds_pyramid += sp;
    totals.seconds_arap += sa;
    ++totals.poses;
    totals.pyramid_above_laplacian += ep > el;
  }
}

void morph_table(const fs::path& dir) {
  auto frame = [&](int k) {
    char name[64];
    std::snprintf(name, sizeof name, "cat_%06d.obj", k);
    return read_mesh(dir / name);
  };
  const Mesh first = frame(1);
  const WeldedMesh welded = weld(first);
  const std::vector<Vec3d> a = welded_of(first, welded.map), b = welded_of(frame(19), welded.map);
  const double diag = bounding_box(welded.positions).diagonal();
  pyramid::MorphOptions options;
  options.frames = 19;
  const auto t0 = std::chrono::steady_clock::now();
  const auto pm = pyramid::morph(a, b, welded.triangles, options);
  const double seconds = seconds_since(t0);
  const auto lm = pyramid::linear_morph(a, b, 19);
  const double ends = 0.5 * (pyramid::signed_volume(a, welded.triangles) + pyramid::signed_volume(b, welded.triangles));
  std::printf("\n| frame | pyramid error %% | linear error %% | pyramid volume %% | linear volume %% | true volume %% |\n");
  std::printf("|---|---|---|---|---|---|\n");
  double sp = 0, sl = 0, worst_p = 0, worst_l = 0;
  for (int k = 2; k <= 18; ++k) {
    const std::vector<Vec3d> truth = welded_of(frame(k), welded.map);
    const std::size_t i = std::size_t(k - 1);
    const double ep = mean_error(pm[i], truth, diag), el = mean_error(lm[i], truth, diag);
    const double vp = 100 * (pyramid::signed_volume(pm[i], welded.triangles) / ends - 1);
    const double vl = 100 * (pyramid::signed_volume(lm[i], welded.triangles) / ends - 1);
    const double vt = 100 * (pyramid::signed_volume(truth, welded.triangles) / ends - 1);
    std::printf("| %d | %.3f | %.3f | %+.2f | %+.2f | %+.2f |\n", k, ep, el, vp, vl, vt);
    sp += ep;
    sl += el;
    worst_p = std::max(worst_p, std::abs(vp));
    worst_l = std::max(worst_l, std::abs(vl));
  }
  std::printf("\nmorph: mean error pyramid %.3f %%, linear %.3f %%; largest volume change pyramid %.1f %%, linear %.1f %%; "
              "ends' volumes %.5g and %.5g; %.2f s for 19 frames\n",
              sp / 17, sl / 17, worst_p, worst_l, pyramid::signed_volume(a, welded.triangles),
              pyramid::signed_volume(b, welded.triangles), seconds);
}

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("BONELESS_DATA");
  const fs::path data = argc > 1 ? fs::path(argv[1]) : fs::path(env && *env ? env : BONELESS_DEFAULT_DATA_DIR);
  if (!fs::exists(data / "poses/sumner")) {
    std::fprintf(stderr, "pyramid_pose_table: no %s\n", (data / "poses/sumner").c_str());
    return 2;
  }
  std::printf("| pose | handles | pyramid %% | mean-value %% | Laplacian %% | ARAP %% | pyramid <= Laplacian | rounds | pyramid s | ARAP s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  Totals totals;
  for (const std::string animal : {"cat", "lion"})
    for (std::size_t handles : {10, 16}) pose_table(data / "poses/sumner" / (animal + "-poses"), animal, handles, totals);
  std::printf("\nmean over %d pose solves: pyramid %.3f %%, mean-value %.3f %%, Laplacian %.3f %%, ARAP %.3f %%; "
              "pyramid above Laplacian on %d; mean seconds pyramid %.2f, ARAP %.2f\n",
              totals.poses, totals.pyramid / totals.poses, totals.mean_value / totals.poses,
              totals.laplacian / totals.poses, totals.arap / totals.poses, totals.pyramid_above_laplacian,
              totals.seconds_pyramid / totals.poses, totals.seconds_arap / totals.poses);
  morph_table(data / "poses/lowpoly-cat-run");
  return 0;
}
