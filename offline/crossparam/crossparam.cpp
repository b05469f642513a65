// The chapter-3 pipeline (dissertation "Model repair and editing tools", chapter 3.1): base
// domain (3.1.1, layout.cpp), patch-wise mean-value parameterization and smoothing (3.1.2,
// patch_param.cpp, smoothing.cpp), the maps through the base domain (surface_map.cpp), and
// compatible remeshing (3.1.3, remesh.cpp). Mesh A and mesh B run on two threads where they
// are independent.
#include "offline/crossparam/crossparam.h"

#include <chrono>
#include <thread>

#include "core/error.h"
#include "offline/crossparam/layout.h"
#include "offline/crossparam/patch_param.h"
#include "offline/crossparam/remesh.h"
#include "offline/crossparam/smoothing.h"
#include "offline/crossparam/surface_map.h"

namespace boneless::crossparam {
namespace {

class Stopwatch {
 public:
  explicit Stopwatch(Report& r) : report_(r), start_(std::chrono::steady_clock::now()) {}
  void lap(const char* name) {
    const auto now = std::chrono::steady_clock::now();
    report_.seconds.push_back({name, std::chrono::duration<double>(now - start_).count()});
    start_ = now;
  }

 private:
  Report& report_;
  std::chrono::steady_clock::time_point start_;
};

ParamStats stats_of(const BaseMap& m) {
  return {m.flipped(), m.degenerate(), m.distortion_mean(), m.distortion_max()};
}

SurfacePoint to_surface_point(const MeshPoint& p) {
  return {p.tri, {float(p.w[0]), float(p.w[1]), float(p.w[2])}};
}

// Runs f(0) on a second thread and f(1) here.
template <class F>
void both(F&& f) {
  std::exception_ptr error;
  std::thread t([&] {
    try {
      f(0);
    } catch (...) {
      error = std::current_exception();
    }
  });
  f(1);
  t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

Vec3f evaluate(const Mesh& mesh, const SurfacePoint& p) {
  const Tri& t = mesh.triangles[p.triangle];
  return p.w[0] * mesh.positions[t[0]] + p.w[1] * mesh.positions[t[1]] + p.w[2] * mesh.positions[t[2]];
}

Result cross_parameterize(const Mesh& a, const Mesh& b, std::span<const FeaturePair> pairs, const Options& options,
                          const std::array<std::string, 2>& names) {
  validate_input(a, b, pairs, names);
  const auto progress = [&](double f, const char* what) {
    if (options.progress) options.progress(f, what);
  };
  Result result;
  Report& report = result.report;
  Stopwatch clock(report);
  const Mesh* mesh[2] = {&a, &b};

  // 3.1.1 Common base domain.
  progress(0.0, "layout");
  std::array<RefinableMesh, 2> refined{RefinableMesh(a.positions, a.triangles), RefinableMesh(b.positions, b.triangles)};
  std::array<std::vector<std::uint32_t>, 2> fv;
  for (const FeaturePair& p : pairs) {
    fv[0].push_back(p.a);
    fv[1].push_back(p.b);
  }
  LayoutOptions layout_options;
  layout_options.swirl_ratio = options.swirl_ratio;
  layout_options.mismatch_weight = options.mismatch_weight;
  const Layout layout = build_layout({&refined[0], &refined[1]}, {fv[0], fv[1]}, layout_options, names);
  BaseMesh base;
  base.tri = layout.triangles;
  base.build_adjacency();
  std::vector<Chart> charts;
  for (std::uint32_t t = 0; t < base.tri.size(); ++t) charts.emplace_back(base, t);
  report.features = pairs.size();
  report.patches = base.tri.size();
  report.paths = layout.edges.size();
  report.swirl_fallbacks = layout.swirl_fallbacks;
  for (int s = 0; s < 2; ++s) report.steiner_vertices[s] = refined[s].vertex_count() - mesh[s]->vertex_count();
  result.base_triangles = layout.triangles;
  clock.lap("layout");

  // 3.1.2 Parameterization onto the base triangles, then smoothing across patches.
  progress(0.3, "parameterization");
  std::array<std::vector<BaseLoc>, 2> loc;
  std::array<MeanValueWeights, 2> weights;
  both([&](int s) {
    weights[s] = mean_value_weights(refined[s]);
    loc[s] = parameterize_patches(refined[s], layout, base, weights[s], s, options.stretch_rounds);
    const BaseMap initial(refined[s], mesh[s]->triangles, loc[s], base, charts);
    report.initial[s] = stats_of(initial);
  });
  clock.lap("parameterization");
  progress(0.45, "smoothing");
  if (options.smoothing_sweeps > 0) {
    both([&](int s) {
      // Features stay; so do their rings up to options.smoothing_frozen_rings: next to a
      // point constraint the relaxation would pull the ring onto the feature.
      std::vector<std::uint8_t> fixed(refined[s].vertex_count(), 0);
      std::vector<std::uint32_t> front(fv[s].begin(), fv[s].end()), next, ring;
      for (std::uint32_t v : front) fixed[v] = 1;
      for (int r = 0; r < options.smoothing_frozen_rings; ++r) {
        next.clear();
        for (std::uint32_t v : front) {
          refined[s].one_ring(v, ring);
          for (std::uint32_t w : ring)
            if (!fixed[w]) fixed[w] = 1, next.push_back(w);
        }
        front.swap(next);
      }
      SmoothingOptions so;
      so.max_sweeps = options.smoothing_sweeps;
      const SmoothingStats st = smooth_on_base(refined[s], base, charts, weights[s], fixed, loc[s], so);
      report.smoothing_moves[s] = st.moves;
      report.smoothing_flips_undone[s] = st.rejected_flip;
    });
  }
  clock.lap("smoothing");

  // The maps: every vertex of one mesh located on the other through the base domain.
  progress(0.65, "maps");
  std::array<std::unique_ptr<BaseMap>, 2> maps;
  both([&](int s) { maps[s] = std::make_unique<BaseMap>(refined[s], mesh[s]->triangles, loc[s], base, charts); });
  for (int s = 0; s < 2; ++s) report.smoothed[s] = stats_of(*maps[s]);
  std::array<std::vector<MeshPoint>, 2> image;  // image[0]: A's vertices on B
  both([&](int s) {
    const int o = 1 - s;
    image[s].resize(mesh[s]->vertex_count());
    for (std::uint32_t v = 0; v < mesh[s]->vertex_count(); ++v) image[s][v] = maps[o]->from_base(loc[s][v]);
    (s == 0 ? result.a_patch : result.b_patch) = maps[s]->input_face_patches();
  });
  for (const MeshPoint& p : image[0]) result.a_to_b.push_back(to_surface_point(p));
  for (const MeshPoint& p : image[1]) result.b_to_a.push_back(to_surface_point(p));
  clock.lap("maps");

  // 3.1.3 Compatible remeshing.
  progress(0.8, "remeshing");
  if (options.remesh) {
    RemeshOptions ro;
    ro.tolerance = options.remesh_tolerance;
    ro.rounds = options.remesh_rounds;
    CompatibleMeshes c = compatible_remesh(a, b, *maps[0], *maps[1], image[0], image[1], ro);
    result.a_compatible = std::move(c.a);
    result.b_compatible = std::move(c.b);
    report.remesh_splits = c.splits;
    report.remesh_error[0] = 0;  // a_compatible refines A: its surface is A's
    report.remesh_error[1] = c.error;
    report.min_angle_degrees[0] = c.min_angle[0];
    report.min_angle_degrees[1] = c.min_angle[1];
    report.compatible_vertices = result.a_compatible.vertex_count();
    report.compatible_triangles = result.a_compatible.triangle_count();
  }
  clock.lap("remeshing");
  progress(1.0, "done");
  return result;
}

}  // namespace boneless::crossparam
