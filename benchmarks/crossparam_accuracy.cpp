// Accuracy harness for the cross-parameterization (issue 16, dissertation chapter 3): every
// ordered pair of SHREC'07 four-legged animals with 21 landmarks, 11 landmarks as features (the
// even lines of the .vts files) and the other 10 held back as ground truth. Per pair: whether
// the layout embeds, flipped triangles, the round trip A -> B -> A, the held-back landmarks'
// error (geodesic distance on B, along edges, from where A's landmark lands to B's landmark,
// over sqrt(area of B)), and the same error for CGAL's Orbifold Tutte embedding with 4 of the
// features as cones, composed through the orbifold. Optionally the compatible meshes' two-sided
// Hausdorff distance and smallest angle.
//   crossparam_accuracy [--data DIR] [--remesh] [--no-orbifold] [--limit N]
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <queue>

#include "benchmarks/crossparam_orbifold.h"
#include "core/error.h"
#include "meshio/mesh_io.h"
#include "offline/crossparam/crossparam.h"
#include "offline/crossparam/mesh_distance.h"
#include "offline/crossparam/remesh.h"

using namespace boneless;
namespace cp = boneless::crossparam;

namespace {

double surface_area(const Mesh& m) {
  double area = 0;
  for (const Tri& t : m.triangles)
    area += 0.5 * (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]).norm();
  return area;
}

// Edge-graph distances from vertex `from` to every vertex.
std::vector<double> dijkstra(const Mesh& m, std::uint32_t from) {
  std::vector<std::vector<std::uint32_t>> adj(m.vertex_count());
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k) adj[t[k]].push_back(t[(k + 1) % 3]), adj[t[(k + 1) % 3]].push_back(t[k]);
  std::vector<double> d(m.vertex_count(), 1e300);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  d[from] = 0;
  q.push({0, from});
  while (!q.empty()) {
    auto [dv, v] = q.top();
    q.pop();
    if (dv > d[v]) continue;
    for (std::uint32_t w : adj[v]) {
      const double nd = dv + (m.positions[v] - m.positions[w]).norm();
      if (nd < d[w]) d[w] = nd, q.push({nd, w});
    }
  }
  return d;
}

// Distance on B from point p (on triangle t, or anywhere: then its nearest vertex's triangles)
// to the landmark whose distances `d` are given: through the nearest corner.
double geodesic_to(const Mesh& b, const std::vector<double>& d, const Vec3f& p) {
  double best = 1e300;
  for (std::uint32_t v = 0; v < b.vertex_count(); ++v) {
    const double e = (b.positions[v] - p).norm();
    if (e < 0.05 * bounding_box(b.positions).diagonal()) best = std::min(best, d[v] + e);
  }
  return best;
}

std::array<std::uint32_t, 4> spread_four(const Mesh& a, const std::vector<cp::FeaturePair>& f) {
  // Farthest-point choice of 4 of the features on A.
  std::vector<std::size_t> pick{0};
  while (pick.size() < 4) {
    std::size_t best = 0;
    double far = -1;
    for (std::size_t k = 0; k < f.size(); ++k) {
      double near = 1e300;
      for (std::size_t j : pick) near = std::min(near, double((a.positions[f[k].a] - a.positions[f[j].a]).norm()));
      if (near > far) far = near, best = k;
    }
    pick.push_back(best);
  }
  return {std::uint32_t(pick[0]), std::uint32_t(pick[1]), std::uint32_t(pick[2]), std::uint32_t(pick[3])};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cross-parameterization accuracy on SHREC'07 four-legged animals"};
  std::string data = BONELESS_DEFAULT_DATA_DIR;
  bool remesh = false, no_orbifold = false;
  int limit = 0;
  app.add_option("--data", data, "shared data folder");
  app.add_flag("--remesh", remesh, "also build and measure the compatible meshes");
  app.add_flag("--no-orbifold", no_orbifold, "skip the CGAL Orbifold Tutte baseline");
  app.add_option("--limit", limit, "stop after this many pairs");
  CLI11_PARSE(app, argc, argv);
  const std::filesystem::path dir = std::filesystem::path(data) / "maps/shrec07-fourleg";
  std::vector<std::string> ids;
  for (int id = 381; id <= 392; ++id)
    if (std::filesystem::exists(dir / (std::to_string(id) + ".vts"))) ids.push_back(std::to_string(id));
  std::vector<Mesh> meshes;
  for (const auto& id : ids) meshes.push_back(read_mesh(dir / (id + ".off")));

  std::printf("| A | B | layout | flips A/B | round trip <1%% | ours err | orbifold err | ours s |%s\n",
              remesh ? " Hausdorff A/B % | min angle A/B |" : "");
  std::printf("|---|---|---|---|---|---|---|---|%s\n", remesh ? "---|---|" : "");
  int pairs = 0, valid = 0, flipped_pairs = 0;
  double sum_ours = 0, sum_orb = 0, sum_rt = 0, sum_s = 0, worst_haus = 0, worst_angle = 180;
  int orb_count = 0, rt_ok = 0;
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t j = 0; j < ids.size(); ++j) {
      if (i == j || (limit > 0 && pairs >= limit)) continue;
      ++pairs;
      const Mesh& a = meshes[i];
      const Mesh& b = meshes[j];
      const auto lm = cp::read_features_vts(dir / (ids[i] + ".vts"), dir / (ids[j] + ".vts"));
      std::vector<cp::FeaturePair> features, held;
      for (std::size_t k = 0; k < lm.size(); ++k) (k % 2 == 0 ? features : held).push_back(lm[k]);
      const double norm = std::sqrt(surface_area(b));
      std::vector<std::vector<double>> dist;
      for (const auto& h : held) dist.push_back(dijkstra(b, h.b));
      cp::Options o;
      o.remesh = remesh;
      const auto t0 = std::chrono::steady_clock::now();
      std::string layout = "yes";
      cp::Result r;
      try {
        r = cp::cross_parameterize(a, b, features, o, {ids[i], ids[j]});
      } catch (const InputError& e) {
        layout = std::string("NO: ") + e.reason();
      }
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      double ours = NAN, rt = NAN, orb = NAN;
      std::size_t flips = 0;
      std::string extra;
      if (layout == "yes") {
        ++valid;
        flips = r.report.smoothed[0].flipped + r.report.smoothed[1].flipped;
        if (flips) ++flipped_pairs;
        ours = 0;
        for (std::size_t k = 0; k < held.size(); ++k) ours += geodesic_to(b, dist[k], cp::evaluate(b, r.a_to_b[held[k].a])) / norm;
        ours /= double(held.size());
        const float diag = bounding_box(a.positions).diagonal();
        std::size_t close = 0;
        for (std::size_t v = 0; v < a.vertex_count(); ++v) {
          const Tri& t = b.triangles[r.a_to_b[v].triangle];
          Vec3f q = Vec3f::Zero();
          for (int c = 0; c < 3; ++c) q += r.a_to_b[v].w[c] * cp::evaluate(a, r.b_to_a[t[c]]);
          if ((q - a.positions[v]).norm() < 0.01f * diag) ++close;
        }
        rt = double(close) / double(a.vertex_count());
        if (rt >= 0.99) ++rt_ok;
        sum_ours += ours;
        sum_rt += rt;
        sum_s += secs;
        if (remesh) {
          const double ha = cp::hausdorff(r.a_compatible, a) / bounding_box(a.positions).diagonal();
          const double hb = cp::hausdorff(r.b_compatible, b) / bounding_box(b.positions).diagonal();
          worst_haus = std::max({worst_haus, ha, hb});
          worst_angle = std::min({worst_angle, r.report.min_angle_degrees[0], r.report.min_angle_degrees[1]});
          char buf[96];
          std::snprintf(buf, sizeof buf, " %.3f / %.3f | %.2f / %.2f |", 100 * ha, 100 * hb, r.report.min_angle_degrees[0],
                        r.report.min_angle_degrees[1]);
          extra = buf;
        }
      }
      if (!no_orbifold) {
        try {
          const auto four = spread_four(a, features);
          std::array<std::uint32_t, 4> ca, cb;
          for (int k = 0; k < 4; ++k) ca[k] = features[four[k]].a, cb[k] = features[four[k]].b;
          std::vector<std::uint32_t> queries;
          for (const auto& h : held) queries.push_back(h.a);
          const auto at = bench::orbifold_tutte_map(a, b, ca, cb, queries);
          orb = 0;
          for (std::size_t k = 0; k < held.size(); ++k) orb += geodesic_to(b, dist[k], at[k]) / norm;
          orb /= double(held.size());
          sum_orb += orb;
          ++orb_count;
        } catch (const std::exception& e) {
          std::fprintf(stderr, "orbifold %s -> %s: %s\n", ids[i].c_str(), ids[j].c_str(), e.what());
        }
      }
      std::printf("| %s | %s | %s | %zu | %.1f%% | %.4f | %.4f | %.2f |%s\n", ids[i].c_str(), ids[j].c_str(),
                  layout.c_str(), flips, 100 * rt, ours, orb, secs, extra.c_str());
      std::fflush(stdout);
    }
  std::printf("\npairs %d, valid layouts %d (%.0f%%), pairs with flips %d, round trip >= 99%% in %d pairs, mean "
              "round trip %.2f%%\n",
              pairs, valid, 100.0 * valid / std::max(1, pairs), flipped_pairs, rt_ok, 100 * sum_rt / std::max(1, valid));
  std::printf("mean held-back landmark error: ours %.4f, Orbifold Tutte %.4f (%d pairs); mean time ours %.2f s\n",
              sum_ours / std::max(1, valid), sum_orb / std::max(1, orb_count), orb_count, sum_s / std::max(1, valid));
  if (remesh) std::printf("worst compatible Hausdorff %.3f%% of diagonal, smallest angle %.2f deg\n", 100 * worst_haus, worst_angle);
  return 0;
}
