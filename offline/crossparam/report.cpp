// The JSON report of `boneless crossparam --report` (issue 16): seconds per stage, patch count,
// flipped or degenerate triangles of each parameterization, distortion, remeshing figures.
#include <nlohmann/json.hpp>

#include "offline/crossparam/crossparam.h"

namespace boneless::crossparam {
namespace {

nlohmann::json stats_json(const ParamStats& s) {
  return {{"flipped_triangles", s.flipped},
          {"degenerate_triangles", s.degenerate},
          {"distortion_mean", s.distortion_mean},
          {"distortion_max", s.distortion_max}};
}

}  // namespace

std::string report_json(const Report& r) {
  nlohmann::json j;
  j["features"] = r.features;
  j["patches"] = r.patches;
  j["paths"] = r.paths;
  j["steiner_vertices"] = {r.steiner_vertices[0], r.steiner_vertices[1]};
  j["swirl_fallbacks"] = r.swirl_fallbacks;
  j["initial_parameterization"] = {{"a", stats_json(r.initial[0])}, {"b", stats_json(r.initial[1])}};
  j["smoothed_parameterization"] = {{"a", stats_json(r.smoothed[0])}, {"b", stats_json(r.smoothed[1])}};
  j["smoothing_moves"] = {r.smoothing_moves[0], r.smoothing_moves[1]};
  j["smoothing_flips_undone"] = {r.smoothing_flips_undone[0], r.smoothing_flips_undone[1]};
  j["compatible"] = {{"vertices", r.compatible_vertices},
                     {"triangles", r.compatible_triangles},
                     {"splits", r.remesh_splits},
                     {"error_over_diagonal", {r.remesh_error[0], r.remesh_error[1]}},
                     {"min_angle_degrees", {r.min_angle_degrees[0], r.min_angle_degrees[1]}}};
  nlohmann::json stages = nlohmann::json::object();
  double total = 0;
  for (const auto& [name, s] : r.seconds) {
    stages[name] = s;
    total += s;
  }
  stages["total"] = total;
  j["seconds"] = stages;
  return j.dump(2) + "\n";
}

}  // namespace boneless::crossparam
