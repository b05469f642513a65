// Accuracy harness: ground truth from glTF linear blend skinning, markers from the suggester,
// decode by the chapter 6 method (mean-value encoding, hierarchy, Gauss-Newton) and the linear
// Laplacian baseline of chapter 6, Table 6.3 ("Alexa [4]"). Errors as in chapter 6's evaluation:
// per-vertex distance to the true pose, here normalised by the character's height, and the
// energy G of equation (6.x) normalised by the squared bounding-box diagonal.
#include "eval/accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/error.h"
#include "eval/fold_count.h"
#include "eval/gltf_skinning.h"
#include "offline/markers/marker_suggest.h"
#include "solver/decoder.h"
#include "solver/laplacian_baseline.h"
#include "solver/rig.h"

namespace boneless::eval {

using markers::SuggestOptions;
using markers::suggest_markers;
using markers::suggested_marker_names;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Mean and max distance of welded positions to the truth (file order), % of height.
MethodFrame compare(std::span<const Vec3d> welded, std::span<const Vec3f> truth, std::span<const std::uint32_t> welded_to_file,
                    double height) {
  MethodFrame f;
  double sum = 0, mx = 0;
  for (std::size_t w = 0; w < welded.size(); ++w) {
    const double d = (welded[w] - truth[welded_to_file[w]].cast<double>()).norm();
    sum += d;
    mx = std::max(mx, d);
  }
  f.mean_pct = 100.0 * sum / double(std::max<std::size_t>(welded.size(), 1)) / height;
  f.max_pct = 100.0 * mx / height;
  return f;
}

void summarise(MethodSummary& s, const std::vector<FrameAccuracy>& frames, MethodFrame FrameAccuracy::*m, double total_ms) {
  if (frames.empty()) return;
  double sum = 0, esum = 0;
  for (const FrameAccuracy& f : frames) {
    const MethodFrame& x = f.*m;
    sum += x.mean_pct;
    esum += x.energy;
    s.max_error_pct = std::max(s.max_error_pct, x.max_pct);
    s.worst_frame_mean_pct = std::max(s.worst_frame_mean_pct, x.mean_pct);
    s.max_energy = std::max(s.max_energy, x.energy);
    s.max_folds = std::max(s.max_folds, x.folds);
    s.frames_with_folds += x.folds ? 1 : 0;
    s.max_stretch = std::max(s.max_stretch, x.stretch);
    s.max_squash = std::max(s.max_squash, x.squash);
  }
  s.mean_error_pct = sum / double(frames.size());  // every frame has the same vertex count
  s.mean_energy = esum / double(frames.size());
  s.ms_per_frame = total_ms / double(frames.size());
}

// Edge-connected parts of the welded mesh (union-find over triangle corners).
std::vector<std::uint32_t> welded_components(std::size_t n, std::span<const Tri> tris, std::size_t& count) {
  std::vector<std::uint32_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = std::uint32_t(i);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Tri& t : tris)
    for (int k = 1; k < 3; ++k) {
      const std::uint32_t a = find(t[0]), b = find(t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<std::uint32_t> id(n, kInvalidIndex), comp(n);
  count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = find(std::uint32_t(i));
    if (id[r] == kInvalidIndex) id[r] = std::uint32_t(count++);
    comp[i] = id[r];
  }
  return comp;
}

nlohmann::json method_json(const MethodSummary& s) {
  return {{"mean_error_pct", s.mean_error_pct}, {"max_error_pct", s.max_error_pct},
          {"worst_frame_mean_pct", s.worst_frame_mean_pct}, {"mean_energy", s.mean_energy},
          {"max_energy", s.max_energy}, {"ms_per_frame", s.ms_per_frame}, {"max_folds", s.max_folds},
          {"frames_with_folds", s.frames_with_folds}, {"max_stretch", s.max_stretch}, {"max_squash", s.max_squash}};
}

}  // namespace

EdgeStretch edge_stretch(std::span<const Vec3d> rest, std::span<const Vec3d> pose, std::span<const Tri> triangles) {
  BONELESS_ASSERT(rest.size() == pose.size(), "edge_stretch: pose and rest differ in size");
  EdgeStretch e;
  for (const Tri& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      const double l0 = (rest[a] - rest[b]).norm();
      if (!(l0 > 0)) continue;
      const double l = (pose[a] - pose[b]).norm();
      e.stretch = std::max(e.stretch, l / l0);
      e.squash = std::max(e.squash, l > 0 ? l0 / l : std::numeric_limits<double>::infinity());
    }
  return e;
}

AccuracyReport run_accuracy(const GltfAsset& asset, const AccuracyOptions& opt, const std::string& file) {
  if (asset.animations.empty()) throw InputError(file, "", "the file has no animation to measure against");
  if (opt.animation < 0 || std::size_t(opt.animation) >= asset.animations.size())
    throw InputError(file, "animation " + std::to_string(opt.animation),
                     "no such animation (the file has " + std::to_string(asset.animations.size()) + ")");
  if (!(opt.drop_fraction >= 0 && opt.drop_fraction < 1))
    throw InputError(file, "", "the dropped fraction of markers must be in [0, 1)");
  if (!(opt.fps > 0 && opt.fps <= 1000)) throw InputError(file, "", "frames per second must be in (0, 1000]");
  if (opt.markers < 3) throw InputError(file, "", "at least 3 markers are needed");

  const SkinnedCharacter character(asset, file);
  AccuracyReport rep;
  rep.file = file;
  rep.animation = opt.animation;
  rep.fps = opt.fps;

  // Rest pose (the nodes' own transforms) as the mesh to bake.
  Mesh rest;
  rest.positions = character.pose(-1, 0.0);
  rest.triangles = asset.mesh.triangles;
  const BoundingBox box = bounding_box(rest.positions);
  rep.height = double(box.extent().y());
  if (!(rep.height > 0)) rep.height = double(box.diagonal());
  if (!(rep.height > 0)) throw InputError(file, "", "the rest pose has zero extent");
  rep.vertices = rest.vertex_count();
  rep.triangles = rest.triangle_count();

  SuggestOptions sopt;
  sopt.count = opt.markers;
  sopt.extremity_weight = opt.extremity_weight;
  sopt.curvature_weight = opt.curvature_weight;
  try {
    rep.marker_vertices = suggest_markers(rest, sopt);
  } catch (const InputError& e) {
    throw InputError(file, "", e.reason());
  }
  rep.markers = rep.marker_vertices.size();
  const std::vector<std::string> names = suggested_marker_names(rep.markers);
  std::vector<MarkerBinding> bindings;
  for (std::size_t k = 0; k < rep.markers; ++k) bindings.push_back({names[k], rep.marker_vertices[k]});

  // Dropped subset: Fisher-Yates on a seeded generator, the first round(f K) indices.
  std::vector<std::uint8_t> valid(rep.markers, 1);
  const std::size_t drop = std::size_t(std::llround(opt.drop_fraction * double(rep.markers)));
  if (rep.markers - drop < 3) throw InputError(file, "", "dropping that many markers leaves fewer than 3");
  {
    std::vector<std::uint32_t> order(rep.markers);
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = std::uint32_t(k);
    std::mt19937_64 rng(opt.seed);
    for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng() % k]);
    rep.dropped.assign(order.begin(), order.begin() + std::ptrdiff_t(drop));
    std::sort(rep.dropped.begin(), rep.dropped.end());
    for (std::uint32_t k : rep.dropped) valid[k] = 0;
  }

  const auto t_bake = Clock::now();
  solver::BakeOptions bopt;
  bopt.threads = std::max(1u, opt.threads);
  auto rig = std::make_shared<solver::Rig>(solver::bake_rig(rest, bindings, bopt, file));
  rep.bake_seconds = ms_since(t_bake) / 1000.0;
  rep.welded_vertices = rig->welded_positions.size();

  solver::DecoderSettings dset;
  dset.threads = std::max(1u, opt.threads);
  dset.full_energy = true;
  if (opt.gn_iterations >= 0) dset.gauss_newton.max_iterations = opt.gn_iterations;
  if (opt.gn_iterations > 4) dset.gauss_newton.relative_tolerance = 1e-6;
  if (opt.relax_sweeps >= 0) dset.relax_sweeps = opt.relax_sweeps;
  if (opt.arap_iterations >= 0) dset.arap_iterations = opt.arap_iterations;
  if (opt.arap_full_iterations >= 0) dset.arap_full_iterations = opt.arap_full_iterations;
  if (opt.soft_misfit >= 0) dset.soft_misfit = opt.soft_misfit;
  if (opt.arap) dset.energy = solver::ShapeEnergy::kArap;
  if (opt.mean_value) dset.energy = solver::ShapeEnergy::kMeanValue;
  solver::Decoder decoder(rig, dset);

  const auto [t0, t1] = character.time_range(opt.animation);
  const std::size_t nframes = std::size_t(std::floor((t1 - t0) * opt.fps + 1e-9)) + 1;
  std::vector<Vec3f> targets(rep.markers);
  std::vector<Vec3d> truth_welded(rep.welded_vertices);
  double ms_boneless = 0, ms_laplacian = 0;
  rep.have_laplacian = opt.laplacian;
  BaselineSolve extra;
  double ms_extra = 0;
  if (opt.extra.make) {
    rep.extra_name = opt.extra.name.empty() ? "extra" : opt.extra.name;
    extra = opt.extra.make(*rig, valid);
  }
  std::vector<Vec3f> welded_rest(rep.welded_vertices), welded_now(rep.welded_vertices);
  for (std::size_t w = 0; w < welded_rest.size(); ++w) welded_rest[w] = rig->welded_positions[w].cast<float>();
  const FoldCounter folds(welded_rest, rig->welded_triangles);
  // Folds of a welded pose that the truth does not have itself (skinning can fold too).
  auto count_folds = [&](std::span<const Vec3d> x, const std::vector<std::uint32_t>& truth_folds) {
    for (std::size_t w = 0; w < x.size(); ++w) welded_now[w] = x[w].cast<float>();
    std::size_t n = 0;
    for (std::uint32_t f : folds.inverted(welded_now))
      n += std::binary_search(truth_folds.begin(), truth_folds.end(), f) ? 0 : 1;
    return n;
  };
  // Per welded vertex: largest boneless error, when, and the Laplacian error then (diagnostic).
  std::vector<double> vmax(rep.welded_vertices, -1.0), vtime(rep.welded_vertices, 0.0),
      vlap(rep.welded_vertices, 0.0);
  auto vertex_error = [&](std::span<const Vec3d> x, std::span<const Vec3f> truth, std::size_t w) {
    return 100.0 * (x[w] - truth[rig->welded_to_file[w]].cast<double>()).norm() / rep.height;
  };
  for (std::size_t f = 0; f < nframes; ++f) {
    FrameAccuracy fa;
    fa.time = std::min(t1, t0 + double(f) / opt.fps);
    const std::vector<Vec3f> truth = character.pose(opt.animation, fa.time);
    for (std::size_t k = 0; k < rep.markers; ++k) targets[k] = truth[rep.marker_vertices[k]];

    auto t = Clock::now();
    const solver::FrameReport& fr = decoder.decode(targets, valid);
    ms_boneless += ms_since(t);
    fa.fell_back = fr.fell_back;
    rep.frames_fell_back += fr.fell_back ? 1 : 0;
    fa.boneless = compare(decoder.welded_positions(), truth, rig->welded_to_file, rep.height);
    fa.boneless.energy = fr.energy >= 0 ? fr.energy : decoder.full_energy(decoder.welded_positions());

    for (std::size_t w = 0; w < truth_welded.size(); ++w) truth_welded[w] = truth[rig->welded_to_file[w]].cast<double>();
    fa.truth_energy = decoder.full_energy(truth_welded);
    std::vector<Vec3f> truth_now(rep.welded_vertices);
    for (std::size_t w = 0; w < truth_now.size(); ++w) truth_now[w] = truth_welded[w].cast<float>();
    const std::vector<std::uint32_t> truth_folds = folds.inverted(truth_now);
    fa.boneless.folds = count_folds(decoder.welded_positions(), truth_folds);
    const EdgeStretch bs = edge_stretch(rig->welded_positions, decoder.welded_positions(), rig->welded_triangles);
    fa.boneless.stretch = bs.stretch, fa.boneless.squash = bs.squash;

    if (opt.laplacian) {
      t = Clock::now();
      const std::vector<Vec3d> lap = solver::laplacian_deform(*rig, targets, valid);
      ms_laplacian += ms_since(t);
      fa.laplacian = compare(lap, truth, rig->welded_to_file, rep.height);
      fa.laplacian.energy = decoder.full_energy(lap);
      fa.laplacian.folds = count_folds(lap, truth_folds);
      const EdgeStretch ls = edge_stretch(rig->welded_positions, lap, rig->welded_triangles);
      fa.laplacian.stretch = ls.stretch, fa.laplacian.squash = ls.squash;
      if (fa.boneless.mean_pct < fa.laplacian.mean_pct) ++rep.frames_boneless_better;
      if (opt.worst)
        for (std::size_t w = 0; w < rep.welded_vertices; ++w) {
          const double e = vertex_error(decoder.welded_positions(), truth, w);
          if (e > vmax[w]) vmax[w] = e, vtime[w] = fa.time, vlap[w] = vertex_error(lap, truth, w);
        }
    } else if (opt.worst) {
      for (std::size_t w = 0; w < rep.welded_vertices; ++w) {
        const double e = vertex_error(decoder.welded_positions(), truth, w);
        if (e > vmax[w]) vmax[w] = e, vtime[w] = fa.time;
      }
    }
    if (extra) {
      t = Clock::now();
      const std::vector<Vec3d> x = extra(targets);
      ms_extra += ms_since(t);
      BONELESS_ASSERT(x.size() == rep.welded_vertices, "extra baseline must return welded positions");
      fa.extra = compare(x, truth, rig->welded_to_file, rep.height);
      fa.extra.energy = decoder.full_energy(x);
      fa.extra.folds = count_folds(x, truth_folds);
      const EdgeStretch es = edge_stretch(rig->welded_positions, x, rig->welded_triangles);
      fa.extra.stretch = es.stretch, fa.extra.squash = es.squash;
      if (fa.boneless.mean_pct < fa.extra.mean_pct) ++rep.frames_boneless_better_than_extra;
    }
    rep.frames.push_back(fa);
    if (opt.progress) opt.progress(double(f + 1) / double(nframes));
  }
  summarise(rep.boneless, rep.frames, &FrameAccuracy::boneless, ms_boneless);
  if (opt.laplacian) summarise(rep.laplacian, rep.frames, &FrameAccuracy::laplacian, ms_laplacian);
  if (extra) summarise(rep.extra, rep.frames, &FrameAccuracy::extra, ms_extra);

  // Components and which of them carry markers.
  const std::vector<std::uint32_t> comp =
      welded_components(rep.welded_vertices, rig->welded_triangles, rep.components);
  std::vector<std::uint32_t> comp_markers(rep.components, 0);
  for (std::size_t k = 0; k < rep.markers; ++k)
    if (valid[k]) ++comp_markers[comp[rig->file_to_welded[rep.marker_vertices[k]]]];
  for (std::uint32_t c : comp_markers) rep.components_without_markers += c == 0 ? 1 : 0;

  if (opt.worst) {
    std::vector<std::uint32_t> order(rep.welded_vertices);
    for (std::size_t w = 0; w < order.size(); ++w) order[w] = std::uint32_t(w);
    const std::size_t n = std::min(opt.worst, order.size());
    std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(n), order.end(),
                      [&](std::uint32_t a, std::uint32_t b) { return vmax[a] > vmax[b] || (vmax[a] == vmax[b] && a < b); });
    const GltfSkin& skin = character.joint_table();  // what asset.joints indexes (every skin combined)
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t w = order[i];
      WorstVertex wv;
      wv.vertex = rig->welded_to_file[w];
      wv.max_pct = vmax[w];
      wv.time = vtime[w];
      wv.laplacian_pct = vlap[w];
      const auto& wt = character.weights()[wv.vertex];
      const int big = int(std::max_element(wt.begin(), wt.end()) - wt.begin());
      const int node = skin.joints[asset.joints[wv.vertex][std::size_t(big)]];
      wv.joint = asset.nodes[std::size_t(node)].name;
      if (wv.joint.empty()) wv.joint = "node " + std::to_string(node);
      wv.height_fraction = double(rest.positions[wv.vertex].y() - box.min.y()) / rep.height;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < rep.markers; ++k) {
        if (!valid[k]) continue;
        const double d = double((rest.positions[rep.marker_vertices[k]] - rest.positions[wv.vertex]).norm());
        if (d < best) best = d, wv.nearest_marker = names[k];
      }
      wv.marker_distance_pct = 100.0 * best / rep.height;
      wv.component_markers = comp_markers[comp[w]];
      rep.worst.push_back(wv);
    }
  }
  return rep;
}

std::string accuracy_json(const AccuracyReport& r, bool per_frame) {
  nlohmann::json j;
  j["file"] = r.file;
  j["animation"] = r.animation;
  j["vertices"] = r.vertices;
  j["welded_vertices"] = r.welded_vertices;
  j["triangles"] = r.triangles;
  j["markers"] = r.markers;
  j["markers_dropped"] = r.dropped.size();
  j["marker_vertices"] = r.marker_vertices;
  j["dropped"] = r.dropped;
  j["height"] = r.height;
  j["fps"] = r.fps;
  j["frames"] = r.frames.size();
  j["bake_seconds"] = r.bake_seconds;
  j["frames_fell_back"] = r.frames_fell_back;
  j["boneless"] = method_json(r.boneless);
  if (r.have_laplacian) {
    j["laplacian"] = method_json(r.laplacian);
    j["frames_boneless_better_than_laplacian"] = r.frames_boneless_better;
  }
  if (!r.extra_name.empty()) {
    j[r.extra_name] = method_json(r.extra);
    j["frames_boneless_better_than_" + r.extra_name] = r.frames_boneless_better_than_extra;
  }
  j["components"] = r.components;
  j["components_without_markers"] = r.components_without_markers;
  if (!r.worst.empty()) {
    nlohmann::json arr = nlohmann::json::array();
    for (const WorstVertex& w : r.worst)
      arr.push_back({{"vertex", w.vertex}, {"max_pct", w.max_pct}, {"time", w.time}, {"laplacian_pct", w.laplacian_pct},
                     {"joint", w.joint}, {"height_fraction", w.height_fraction},
                     {"marker_distance_pct", w.marker_distance_pct}, {"nearest_marker", w.nearest_marker},
                     {"component_markers", w.component_markers}});
    j["worst_vertices"] = arr;
  }
  double truth_max = 0;
  for (const FrameAccuracy& f : r.frames) truth_max = std::max(truth_max, f.truth_energy);
  j["truth_max_energy"] = truth_max;
  if (per_frame) {
    nlohmann::json arr = nlohmann::json::array();
    for (const FrameAccuracy& f : r.frames) {
      nlohmann::json x = {{"time", f.time},
                          {"boneless", {{"mean_pct", f.boneless.mean_pct}, {"max_pct", f.boneless.max_pct},
                                        {"energy", f.boneless.energy}, {"folds", f.boneless.folds},
                                        {"stretch", f.boneless.stretch}, {"squash", f.boneless.squash}}},
                          {"truth_energy", f.truth_energy},
                          {"fell_back", f.fell_back}};
      if (r.have_laplacian)
        x["laplacian"] = {{"mean_pct", f.laplacian.mean_pct}, {"max_pct", f.laplacian.max_pct},
                          {"energy", f.laplacian.energy}, {"folds", f.laplacian.folds}};
      if (!r.extra_name.empty())
        x[r.extra_name] = {{"mean_pct", f.extra.mean_pct}, {"max_pct", f.extra.max_pct}, {"energy", f.extra.energy},
                           {"folds", f.extra.folds}, {"stretch", f.extra.stretch}, {"squash", f.extra.squash}};
      arr.push_back(x);
    }
    j["per_frame"] = arr;
  }
  return j.dump(2) + "\n";
}

std::string accuracy_text(const AccuracyReport& r) {
  std::ostringstream o;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s: %zu vertices (%zu welded), height %.4g, %zu markers (%zu dropped), %zu frames at %.0f fps\n",
                r.file.c_str(), r.vertices, r.welded_vertices, r.height, r.markers, r.dropped.size(), r.frames.size(),
                r.fps);
  o << buf;
  auto line = [&](const char* name, const MethodSummary& s) {
    std::snprintf(buf, sizeof buf,
                  "  %-9s mean %.3f %%  max %.3f %%  worst frame mean %.3f %%  G mean %.2e max %.2e  %.2f ms/frame  folds "
                  "max %zu (%zu frames)  edge stretch %.2fx squash %.2fx\n",
                  name, s.mean_error_pct, s.max_error_pct, s.worst_frame_mean_pct, s.mean_energy, s.max_energy,
                  s.ms_per_frame, s.max_folds, s.frames_with_folds, s.max_stretch, s.max_squash);
    o << buf;
  };
  line("boneless", r.boneless);
  if (r.have_laplacian) {
    line("laplacian", r.laplacian);
    std::snprintf(buf, sizeof buf, "  boneless better than laplacian on %zu of %zu frames\n", r.frames_boneless_better,
                  r.frames.size());
    o << buf;
  }
  if (!r.extra_name.empty()) {
    line(r.extra_name.c_str(), r.extra);
    std::snprintf(buf, sizeof buf, "  boneless better than %s on %zu of %zu frames\n", r.extra_name.c_str(),
                  r.frames_boneless_better_than_extra, r.frames.size());
    o << buf;
  }
  if (r.frames_fell_back) o << "  decoder fell back on " << r.frames_fell_back << " frames\n";
  if (r.components_without_markers)
    o << "  " << r.components_without_markers << " of " << r.components << " mesh parts carry no marker\n";
  for (const WorstVertex& w : r.worst) {
    std::snprintf(buf, sizeof buf,
                  "  worst vertex %6u  %.3f %% at t=%.3f s (laplacian %.3f %%)  joint %-16s height %.2f  nearest marker "
                  "%s at %.2f %%  part markers %u\n",
                  w.vertex, w.max_pct, w.time, w.laplacian_pct, w.joint.c_str(), w.height_fraction,
                  w.nearest_marker.c_str(), w.marker_distance_pct, w.component_markers);
    o << buf;
  }
  return o.str();
}

}  // namespace boneless::eval
