// Correspondence between image contours and template silhouette vertices (dissertation chapter 8,
// section 8.1.2, "Match Criteria" and "HMM model"):
//   emission   P(p_j | v_i)     ~ exp(-1/2 (d_P / sigma_P)^2) exp(-1/2 ((d_N - 1) / sigma_N)^2)
//   transition P(v_i | v_{i-1}) ~ exp(-1/2 ((d_C - 1) / sigma_C)^2)
// with d_P = (p^x - v^x)^2 + (p^y - v^y)^2 (pixels), d_N = n^p . n^v, d_C = |v_i - v_{i-1}|^2 /
// |p_i - p_{i-1}|^2, sigma_P = 0.25 D, sigma_N = 1, sigma_C = 0.05; Viterbi for the optimal
// path; many-to-one matches kept only for the most likely contour point (Figure 8.3(e)).
// Perspective: the lifted contour normal is the normal of the plane through the eye and the
// contour's tangent line, and the 3D distance in d_C is converted to pixels at the vertices' depth.
#include "offline/contours/correspondence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/error.h"
#include "offline/contours/viterbi.h"

namespace boneless::contours {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

Vec2d perpendicular(const Vec2d& t) { return Vec2d(t.y(), -t.x()); }

struct Candidate {
  std::uint32_t vertex;  // kInvalidIndex: the "no match" state
  double emission;
};

// Keeps, for every vertex claimed by several samples, the sample with the highest score.
void resolve_many_to_one(std::vector<std::vector<std::uint32_t>>& match,
                         const std::vector<std::vector<double>>& score) {
  std::map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> best;  // vertex -> (contour, sample)
  for (std::uint32_t c = 0; c < match.size(); ++c)
    for (std::uint32_t k = 0; k < match[c].size(); ++k) {
      const std::uint32_t v = match[c][k];
      if (v == kInvalidIndex) continue;
      auto it = best.find(v);
      if (it == best.end()) {
        best[v] = {c, k};
        continue;
      }
      auto& [bc, bk] = it->second;
      if (score[c][k] > score[bc][bk]) {
        match[bc][bk] = kInvalidIndex;
        it->second = {c, k};
      } else {
        match[c][k] = kInvalidIndex;
      }
    }
}

}  // namespace

std::vector<std::vector<ContourSample>> resample_contours(const ContourSet& set, double spacing) {
  BONELESS_ASSERT(spacing > 0, "spacing must be positive");
  std::vector<std::vector<ContourSample>> out(set.contours.size());
  for (std::uint32_t c = 0; c < set.contours.size(); ++c) {
    const auto& pts = set.contours[c].points;
    const bool closed = set.contours[c].closed;
    const std::size_t segments = closed ? pts.size() : pts.size() - 1;
    double total = 0.0;
    for (std::size_t s = 0; s < segments; ++s) total += (pts[(s + 1) % pts.size()] - pts[s]).norm();
    const std::size_t count =
        std::max<std::size_t>(closed ? 3 : 2, std::size_t(std::llround(total / spacing)) + (closed ? 0 : 1));
    const double step = closed ? total / double(count) : total / double(count - 1);
    auto& samples = out[c];
    std::size_t seg = 0;
    double seg_start = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      const double target = std::min(total, double(k) * step);
      while (seg + 1 < segments && seg_start + (pts[(seg + 1) % pts.size()] - pts[seg]).norm() < target) {
        seg_start += (pts[(seg + 1) % pts.size()] - pts[seg]).norm();
        ++seg;
      }
      const Vec2d a = pts[seg], b = pts[(seg + 1) % pts.size()];
      const double len = (b - a).norm();
      const double t = len > 0 ? std::clamp((target - seg_start) / len, 0.0, 1.0) : 0.0;
      ContourSample s;
      s.pixel = a + t * (b - a);
      s.contour = c;
      s.segment = std::uint32_t(seg);
      s.t = t;
      samples.push_back(s);
    }
    // Normals from the neighbouring samples (central differences).
    const std::size_t m = samples.size();
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t prev = k > 0 ? k - 1 : (closed ? m - 1 : 0);
      const std::size_t next = k + 1 < m ? k + 1 : (closed ? 0 : m - 1);
      Vec2d tangent = samples[next].pixel - samples[prev].pixel;
      if (tangent.norm() == 0.0) tangent = pts[(samples[k].segment + 1) % pts.size()] - pts[samples[k].segment];
      samples[k].normal = tangent.norm() > 0 ? Vec2d(perpendicular(tangent).normalized()) : Vec2d(1, 0);
    }
  }
  return out;
}

Vec3d lift_normal(const Camera& camera, const Vec2d& pixel, const Vec2d& normal) {
  const Vec2d tangent(-normal.y(), normal.x());
  const Vec3d r0 = camera.ray(pixel), r1 = camera.ray(pixel + tangent);
  Vec3d n = r0.cross(r1);
  if (n.norm() == 0.0) return Vec3d::Zero();
  n.normalize();
  const Vec3d side = normal.x() * camera.right + normal.y() * camera.down;
  return n.dot(side) < 0 ? Vec3d(-n) : n;
}

void orient_normals(std::vector<std::vector<ContourSample>>& samples, const TemplateView& view) {
  std::vector<Vec2d> projected(view.silhouette.size());
  for (std::size_t i = 0; i < projected.size(); ++i) projected[i] = view.camera->project(view.positions[view.silhouette[i]]);
  for (auto& contour : samples) {
    double vote = 0.0;
    for (const ContourSample& s : contour) {
      double best = std::numeric_limits<double>::infinity();
      std::size_t arg = 0;
      for (std::size_t i = 0; i < projected.size(); ++i) {
        const double d = (projected[i] - s.pixel).squaredNorm();
        if (d < best) {
          best = d;
          arg = i;
        }
      }
      if (projected.empty()) break;
      vote += lift_normal(*view.camera, s.pixel, s.normal).dot(view.normals[view.silhouette[arg]]);
    }
    if (vote < 0)
      for (ContourSample& s : contour) s.normal = -s.normal;
  }
}

double emission_log(const TemplateView& view, const ContourSample& sample, const Vec3d& lifted_normal,
                    std::uint32_t v, const HmmOptions& options) {
  const Camera& cam = *view.camera;
  const double sigma_p = options.sigma_p_fraction * double(std::max(cam.width, cam.height));
  const double d_p = (cam.project(view.positions[v]) - sample.pixel).squaredNorm();
  const double d_n = lifted_normal.dot(view.normals[v]);
  return -0.5 * (d_p / sigma_p) * (d_p / sigma_p) - 0.5 * ((d_n - 1.0) / options.sigma_n) * ((d_n - 1.0) / options.sigma_n);
}

std::vector<std::vector<std::uint32_t>> match_hmm(const std::vector<std::vector<ContourSample>>& samples,
                                                  const TemplateView& view, std::span<const ForcedMatch> forced,
                                                  const HmmOptions& options,
                                                  std::vector<std::vector<std::uint32_t>>* assigned) {
  const Camera& cam = *view.camera;
  const double sigma_p = options.sigma_p_fraction * double(std::max(cam.width, cam.height));
  // Proximity log >= min_proximity_log  <=>  d_P <= sigma_P sqrt(-2 min_proximity_log).
  const double max_d_p = sigma_p * std::sqrt(-2.0 * options.min_proximity_log);
  std::vector<Vec2d> projected(view.silhouette.size());
  std::vector<double> per_unit(view.positions.size(), 0.0);
  for (std::size_t i = 0; i < projected.size(); ++i) projected[i] = cam.project(view.positions[view.silhouette[i]]);
  for (std::size_t v = 0; v < view.positions.size(); ++v) {
    const double z = cam.depth(view.positions[v]);
    per_unit[v] = z > 0 ? cam.pixels_per_unit(z) : 0.0;
  }

  std::vector<std::vector<std::uint32_t>> match(samples.size());
  std::vector<std::vector<double>> score(samples.size());
  std::vector<Candidate> all;
  std::vector<std::pair<double, std::uint32_t>> nearest;
  for (std::uint32_t c = 0; c < samples.size(); ++c) {
    const auto& contour = samples[c];
    const std::size_t n = contour.size();
    std::vector<std::vector<Candidate>> cands(n);
    std::vector<std::vector<double>> emission(n);
    for (std::size_t k = 0; k < n; ++k) {
      const ContourSample& s = contour[k];
      const Vec3d lifted = lift_normal(cam, s.pixel, s.normal);
      bool pinned = false;
      for (const ForcedMatch& f : forced)
        if (f.contour == c && f.sample == k) {
          cands[k].assign(1, {f.vertex, emission_log(view, s, lifted, f.vertex, options)});
          pinned = true;
        }
      if (!pinned) {
        all.clear();
        // Every vertex within the candidate radius, and at least the few nearest ones (a contour
        // far from the template still gets candidates, however unlikely).
        nearest.clear();
        for (std::size_t i = 0; i < projected.size(); ++i) {
          const double d = (projected[i] - s.pixel).squaredNorm();
          if (d <= max_d_p) {
            all.push_back({view.silhouette[i], emission_log(view, s, lifted, view.silhouette[i], options)});
          } else {
            nearest.emplace_back(d, std::uint32_t(i));
          }
        }
        if (all.size() < options.min_candidates && !nearest.empty()) {
          const std::size_t extra = std::min(nearest.size(), options.min_candidates - all.size());
          std::partial_sort(nearest.begin(), nearest.begin() + std::ptrdiff_t(extra), nearest.end());
          for (std::size_t e = 0; e < extra; ++e) {
            const std::uint32_t v = view.silhouette[nearest[e].second];
            all.push_back({v, emission_log(view, s, lifted, v, options)});
          }
        }
        const std::size_t keep = std::min(all.size(), options.max_candidates);
        std::partial_sort(all.begin(), all.begin() + std::ptrdiff_t(keep), all.end(), [](const Candidate& a, const Candidate& b) {
          return a.emission > b.emission || (a.emission == b.emission && a.vertex < b.vertex);
        });
        cands[k].assign(all.begin(), all.begin() + std::ptrdiff_t(keep));
        cands[k].push_back({kInvalidIndex, options.null_emission_log});
      }
      for (const Candidate& cd : cands[k]) emission[k].push_back(cd.emission);
    }
    auto transition = [&](std::size_t t, std::uint32_t a, std::uint32_t b) {
      const std::uint32_t va = cands[t - 1][a].vertex, vb = cands[t][b].vertex;
      if (va == kInvalidIndex && vb == kInvalidIndex) return 0.0;
      if (va == kInvalidIndex || vb == kInvalidIndex) return options.null_transition_log;
      const double step2 = (contour[t].pixel - contour[t - 1].pixel).squaredNorm();
      if (!(step2 > 1e-12)) return va == vb ? 0.0 : kNegInf;
      double d_c;
      if (options.continuity_in_image) {
        d_c = (cam.project(view.positions[vb]) - cam.project(view.positions[va])).squaredNorm() / step2;
      } else {
        const double ppu = 0.5 * (per_unit[va] + per_unit[vb]);
        d_c = (view.positions[vb] - view.positions[va]).squaredNorm() * ppu * ppu / step2;
      }
      const double z = (d_c - 1.0) / options.sigma_c;
      return -0.5 * z * z;
    };
    const ViterbiResult path = viterbi(emission, transition);
    match[c].resize(n);
    score[c].resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      match[c][k] = cands[k][path.path[k]].vertex;
      score[c][k] = cands[k][path.path[k]].emission;
    }
  }
  if (assigned) *assigned = match;
  resolve_many_to_one(match, score);
  return match;
}

std::vector<std::vector<std::uint32_t>> match_nearest(const std::vector<std::vector<ContourSample>>& samples,
                                                      const TemplateView& view, std::span<const ForcedMatch> forced,
                                                      const HmmOptions& options,
                                                      std::vector<std::vector<std::uint32_t>>* assigned) {
  const Camera& cam = *view.camera;
  const double sigma_p = options.sigma_p_fraction * double(std::max(cam.width, cam.height));
  const double max_d_p = sigma_p * std::sqrt(-2.0 * options.min_proximity_log);
  std::vector<Vec2d> projected(view.silhouette.size());
  for (std::size_t i = 0; i < projected.size(); ++i) projected[i] = cam.project(view.positions[view.silhouette[i]]);
  std::vector<std::vector<std::uint32_t>> match(samples.size());
  std::vector<std::vector<double>> score(samples.size());
  for (std::uint32_t c = 0; c < samples.size(); ++c) {
    match[c].assign(samples[c].size(), kInvalidIndex);
    score[c].assign(samples[c].size(), kNegInf);
    for (std::uint32_t k = 0; k < samples[c].size(); ++k) {
      const ContourSample& s = samples[c][k];
      bool pinned = false;
      for (const ForcedMatch& f : forced)
        if (f.contour == c && f.sample == k) {
          match[c][k] = f.vertex;
          score[c][k] = std::numeric_limits<double>::infinity();
          pinned = true;
        }
      if (pinned) continue;
      for (std::size_t i = 0; i < projected.size(); ++i) {
        const double d = (projected[i] - s.pixel).squaredNorm();
        if (d > max_d_p) continue;
        if (-d > score[c][k]) {
          score[c][k] = -d;
          match[c][k] = view.silhouette[i];
        }
      }
    }
  }
  if (assigned) *assigned = match;
  resolve_many_to_one(match, score);
  return match;
}

}  // namespace boneless::contours
