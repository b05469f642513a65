// The match-and-deform loop of contour fitting (dissertation chapter 8):
// - 8.1.1 initial registration: "The template is simultaneously rotated and deformed by enforcing
//   the correspondences as hard positional constraints, using the deformation framework" (here:
//   each user point held on the ray through its pixel, its depth left to the surface);
// - 8.1.2 correspondences by the HMM (correspondence.h), the user's points pinning the trellis;
// - 8.1.3 "an iterative correspond-and-deform approach": soft pulls of the matched silhouette
//   vertices toward their contour points in the image plane and of their normals toward the
//   contour normals (deformer.h), then the silhouette re-extracted and re-matched, until the
//   matches stop changing.
#include "offline/contours/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/marker_binding.h"
#include "solver/decoder.h"
#include "solver/rig.h"

namespace boneless::contours {
namespace {

double point_segment_distance(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// The template's mean edge length in pixels at its mean depth from this camera.
double mean_edge_pixels(std::span<const Vec3d> positions, double edge, const Camera& camera) {
  double z = 0.0;
  std::size_t count = 0;
  for (const Vec3d& p : positions) {
    const double d = camera.depth(p);
    if (d > 0) {
      z += d;
      ++count;
    }
  }
  if (count == 0) return 1.0;
  return edge * camera.pixels_per_unit(z / double(count));
}

// 8.1.1 with the product's multiresolution decoder (chapter 6): the user's points are markers,
// each held at the foot of its template vertex on its ray (the depth the template gives it).
// A full-resolution solve of G alone concentrates a large deformation at the constraints and
// overstretches there (chapter 6, Figure 6.3; measured on cat-01: 3D error 0.070 -> 0.119 of
// the diagonal with 8 points); the hierarchy spreads it. The soft deformer's hard pulls then
// refine the depths. Falls back to the full-resolution deformer if the decoder gives up.
void register_features(std::vector<Vec3d>& x, std::span<const Tri> triangles, std::span<const RayPull> hard,
                       ContourDeformer& deformer, const FitOptions& options) {
  Mesh mesh;
  mesh.positions.reserve(x.size());
  for (const Vec3d& p : x) mesh.positions.push_back(p.cast<float>());
  mesh.triangles.assign(triangles.begin(), triangles.end());
  std::vector<MarkerBinding> bindings;
  std::vector<Vec3f> targets;
  for (const RayPull& r : hard) {
    bool seen = false;
    for (const MarkerBinding& b : bindings) seen = seen || b.file_vertex == r.vertex;
    if (seen) continue;
    bindings.push_back({"p" + std::to_string(bindings.size()), r.vertex});
    const double s = std::max(0.0, (x[r.vertex] - r.eye).dot(r.direction));
    targets.push_back((r.eye + s * r.direction).cast<float>());
  }
  solver::BakeOptions bake;
  bake.threads = 1;
  auto rig = std::make_shared<const solver::Rig>(solver::bake_rig(mesh, bindings, bake, options.template_name));
  solver::Decoder decoder(rig);
  const solver::FrameReport& report = decoder.decode(targets);
  if (report.fell_back || rig->welded_positions.size() != x.size()) {
    deformer.deform(x, hard, {}, options.registration);
    return;
  }
  const auto out = decoder.positions();
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = out[i].cast<double>();
}

}  // namespace

ContourDistance contour_distance(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                                 const HalfedgeMesh& mesh, const ContourSet& set, const SilhouetteOptions& options) {
  ContourDistance out;
  const Silhouette s = extract_silhouette(positions, triangles, mesh, set.camera, options);
  std::vector<std::pair<Vec2d, Vec2d>> segments;
  segments.reserve(s.edges.size());
  for (const auto& e : s.edges)
    segments.emplace_back(set.camera.project(positions[e[0]]), set.camera.project(positions[e[1]]));
  double sum = 0.0;
  for (const Contour& c : set.contours)
    for (const Vec2d& p : c.points) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& [a, b] : segments) best = std::min(best, point_segment_distance(p, a, b));
      sum += best;
      out.max_px = std::max(out.max_px, best);
      ++out.points;
    }
  out.mean_px = out.points ? sum / double(out.points) : 0.0;
  return out;
}

FitResult fit_contours(std::span<const Vec3d> rest, std::span<const Tri> triangles, std::span<const FitView> views,
                       const FitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  FitResult result;
  const std::size_t n = rest.size();
  const HalfedgeMesh mesh(n, triangles);
  ContourDeformer deformer(rest, triangles);
  result.positions.assign(rest.begin(), rest.end());
  std::vector<Vec3d>& x = result.positions;

  // 8.1.1: the user's correspondences, held on their rays.
  std::vector<RayPull> hard;
  for (const FitView& view : views)
    for (const FeaturePair& f : view.features) {
      BONELESS_ASSERT(f.vertex < n, "feature vertex out of range");
      RayPull r;
      r.vertex = f.vertex;
      r.eye = view.contours.camera.eye;
      r.direction = view.contours.camera.ray(f.pixel);
      r.hard = true;
      hard.push_back(r);
    }
  if (!hard.empty()) register_features(x, triangles, hard, deformer, options);
  for (std::size_t v = 0; v < views.size(); ++v)
    for (const FeaturePair& f : views[v].features)
      if (!(views[v].contours.camera.depth(x[f.vertex]) > 0))
        throw InputError(options.template_name, "view " + std::to_string(v),
                         "feature vertex " + std::to_string(f.vertex) + " lies behind the camera");

  // Contours resampled at about one template edge, and the user's points pinned on them.
  result.samples.resize(views.size());
  std::vector<std::vector<ForcedMatch>> forced(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) {
    const Camera& cam = views[v].contours.camera;
    const double spacing =
        options.spacing_px > 0 ? options.spacing_px
                               : std::max(1.0, options.spacing_edges * mean_edge_pixels(x, deformer.mean_edge_length(), cam));
    result.samples[v] = resample_contours(views[v].contours, spacing);
    for (const FeaturePair& f : views[v].features) {
      double best = options.feature_snap_px;
      ForcedMatch fm{0, 0, kInvalidIndex};
      for (std::uint32_t c = 0; c < result.samples[v].size(); ++c)
        for (std::uint32_t k = 0; k < result.samples[v][c].size(); ++k) {
          const double d = (result.samples[v][c][k].pixel - f.pixel).norm();
          if (d <= best) {
            best = d;
            fm = {c, k, f.vertex};
          }
        }
      if (fm.vertex != kInvalidIndex) forced[v].push_back(fm);
    }
  }

  result.matches.resize(views.size());
  result.assigned.resize(views.size());
  std::vector<std::vector<std::vector<std::uint32_t>>> previous(views.size());
  const int rounds = std::max(1, options.max_rounds);
  for (int round = 0; round < rounds; ++round) {
    const std::vector<Vec3d> normals = vertex_normals_d(x, triangles);
    std::vector<RayPull> pulls = hard;
    std::vector<NormalPull> normal_pulls;
    FitRound info;
    std::size_t changed = 0;
    const double ramp =
        std::min(1.0, options.contour_weight_start * std::pow(options.contour_weight_growth, double(round)));
    HmmOptions hmm = options.hmm;
    hmm.sigma_p_fraction = std::max(std::min(options.sigma_p_min_fraction, options.hmm.sigma_p_fraction),
                                    options.hmm.sigma_p_fraction * std::pow(options.sigma_p_decay, double(round)));
    for (std::size_t v = 0; v < views.size(); ++v) {
      const Camera& cam = views[v].contours.camera;
      const Silhouette sil = extract_silhouette(x, triangles, mesh, cam, options.silhouette);
      if (sil.vertices.empty())
        throw InputError(options.template_name, "view " + std::to_string(v),
                         "the camera sees nothing of the template");
      TemplateView tv{&cam, x, normals, sil.vertices};
      if (round == 0) orient_normals(result.samples[v], tv);
      result.matches[v] = options.matcher == Matcher::kHmm
                              ? match_hmm(result.samples[v], tv, forced[v], hmm, &result.assigned[v])
                              : match_nearest(result.samples[v], tv, forced[v], options.hmm, &result.assigned[v]);
      for (std::size_t c = 0; c < result.matches[v].size(); ++c)
        for (std::size_t k = 0; k < result.matches[v][c].size(); ++k) {
          const std::uint32_t m = result.matches[v][c][k];
          ++info.samples;
          if (previous[v].empty() || previous[v][c][k] != m) ++changed;
          if (m == kInvalidIndex) continue;
          ++info.matched;
          const ContourSample& s = result.samples[v][c][k];
          pulls.push_back({m, cam.eye, cam.ray(s.pixel), ramp * options.contour_weight, false});
          normal_pulls.push_back({m, lift_normal(cam, s.pixel, s.normal), ramp * options.normal_weight});
        }
    }
    info.changed = info.samples ? double(changed) / double(info.samples) : 0.0;
    previous = result.matches;
    if (round + 1 >= options.min_rounds && round > 0 && info.changed < options.stop_changed_fraction) {
      info.energy = deformer.energy(x);
      result.rounds.push_back(info);
      break;
    }
    const DeformStats ds = deformer.deform(x, pulls, normal_pulls, options.deform);
    info.deform_iterations = ds.iterations;
    info.energy = ds.energy;
    result.rounds.push_back(info);
    if (options.progress) options.progress(double(round + 1) / double(rounds));
  }
  if (options.progress) options.progress(1.0);

  for (const FitView& view : views) result.distance.push_back(contour_distance(x, triangles, mesh, view.contours, options.silhouette));
  result.energy = deformer.energy(x);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace boneless::contours
