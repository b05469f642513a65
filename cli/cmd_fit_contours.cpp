// `boneless fit-contours TEMPLATE --contours C.json [--features F.json] -o OUT [--png P.png]
// [--report R.json]`: deforms a template so its silhouette matches traced image contours
// (dissertation chapter 8: initial registration by the user's points, HMM correspondence,
// iterative match-and-deform). --contours and --features may be repeated for several views (the
// n-th features file belongs to the n-th contours file); all views are fitted together.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/mesh.h"
#include "meshio/mesh_io.h"
#include "offline/contours/fit.h"
#include "offline/contours/overlay.h"

namespace boneless::cli {
namespace {

struct FitArgs {
  std::string mesh, output, png, report, matcher = "hmm";
  std::vector<std::string> contours, features;
  int rounds = 12;
};

int run_fit(const FitArgs& a) {
  if (a.features.size() > a.contours.size())
    throw InputError(a.features.back(), "", "more --features files than --contours files");
  if (a.matcher != "hmm" && a.matcher != "nearest") throw InputError("", "--matcher", "expected hmm or nearest");
  const Mesh mesh = read_mesh(a.mesh);
  const WeldedMesh welded = weld(mesh);
  std::vector<Vec3d> rest(welded.positions.size());
  for (std::size_t i = 0; i < rest.size(); ++i) rest[i] = welded.positions[i].cast<double>();
  std::vector<contours::FitView> views;
  for (std::size_t v = 0; v < a.contours.size(); ++v) {
    contours::FitView view;
    view.contours = contours::read_contours(a.contours[v]);
    if (v < a.features.size()) {
      view.features = contours::read_features(a.features[v], mesh.vertex_count(), view.contours.camera);
      for (auto& f : view.features) f.vertex = welded.map.file_to_welded[f.vertex];
    }
    views.push_back(std::move(view));
  }
  contours::FitOptions options;
  options.matcher = a.matcher == "hmm" ? contours::Matcher::kHmm : contours::Matcher::kNearest;
  options.max_rounds = std::max(1, a.rounds);
  options.template_name = a.mesh;
  ProgressBar bar("fit-contours");
  options.progress = [&bar](double f) { bar.update(f); };
  const contours::FitResult r = contours::fit_contours(rest, welded.triangles, views, options);
  bar.done();

  Mesh out = mesh;
  std::vector<Vec3f> fitted(r.positions.size());
  for (std::size_t i = 0; i < fitted.size(); ++i) fitted[i] = r.positions[i].cast<float>();
  out.positions = unweld_positions(welded.map, fitted);
  if (out.has_normals()) {
    const auto wn = vertex_normals(fitted, welded.triangles);
    for (std::size_t i = 0; i < out.normals.size(); ++i) out.normals[i] = wn[welded.map.file_to_welded[i]];
  }
  write_mesh(out, a.output);
  if (!a.png.empty()) contours::write_overlay_png(r.positions, welded.triangles, views[0].contours, views[0].features, a.png);
  if (!a.report.empty()) {
    nlohmann::ordered_json j;
    j["iterations"] = r.rounds.size();
    j["seconds"] = r.seconds;
    j["energy"] = r.energy;
    j["views"] = nlohmann::ordered_json::array();
    for (std::size_t v = 0; v < views.size(); ++v) {
      std::size_t samples = 0, matched = 0;
      for (const auto& c : r.matches[v])
        for (std::uint32_t m : c) {
          ++samples;
          matched += m != kInvalidIndex;
        }
      j["views"].push_back({{"contours", a.contours[v]},
                            {"mean_contour_distance_px", r.distance[v].mean_px},
                            {"max_contour_distance_px", r.distance[v].max_px},
                            {"contour_points", r.distance[v].points},
                            {"samples", samples},
                            {"matched", matched}});
    }
    j["mean_contour_distance_px"] = r.distance[0].mean_px;
    j["max_contour_distance_px"] = r.distance[0].max_px;
    nlohmann::ordered_json rounds = nlohmann::ordered_json::array();
    for (const auto& rd : r.rounds)
      rounds.push_back({{"matched", rd.matched}, {"changed", rd.changed}, {"deform_iterations", rd.deform_iterations},
                        {"energy", rd.energy}});
    j["rounds"] = rounds;
    write_file_atomically(a.report, j.dump(2) + "\n");
  }
  std::printf("%s: %zu rounds, %.2f s, contour distance mean %.2f px, max %.2f px\n", a.output.c_str(),
              r.rounds.size(), r.seconds, r.distance[0].mean_px, r.distance[0].max_px);
  return kExitOk;
}

Registration reg{{"fit-contours", "deform a template so its silhouette matches traced image contours",
                  [](CLI::App& sub) {
                    auto a = std::make_shared<FitArgs>();
                    sub.add_option("template", a->mesh, "template mesh (.obj .ply .off .gltf .glb)")->required();
                    sub.add_option("--contours", a->contours, "contours JSON (repeat for more views)")->required();
                    sub.add_option("--features", a->features,
                                   "feature pairs JSON {\"pairs\": [[vertex, [x, y]], ...]} (one per --contours, in order)");
                    sub.add_option("-o,--output", a->output, "fitted mesh (.obj .ply .gltf .glb)")->required();
                    sub.add_option("--png", a->png, "picture: contours over the fitted mesh's silhouette (first view)");
                    sub.add_option("--report", a->report, "JSON: iterations, seconds, contour distances");
                    sub.add_option("--matcher", a->matcher, "hmm (default) or nearest");
                    sub.add_option("--rounds", a->rounds, "most match-and-deform rounds (12)");
                    return std::function<int()>([a] { return run_fit(*a); });
                  }}};

}  // namespace
}  // namespace boneless::cli
