// `boneless deform RIG --targets T.json -o OUT [--report R.json] [--free-missing]`: one decode
// of the rig (dissertation chapter 6) with marker targets from JSON
// {"targets": {"LFHD": [x, y, z], ...}} in model space; the output keeps the input mesh's
// vertex count and order. A target of null marks that marker invalid (solved free).
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/command.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "meshio/mesh_io.h"
#include "solver/decoder.h"
#include "solver/rig_file.h"

namespace boneless::cli {
namespace {

struct DeformArgs {
  std::string rig, targets, output, report;
  bool free_missing = false;
  int iterations = 30;
  int relax = 10;
  unsigned threads = 1;
};

void read_targets(const std::string& path, const solver::Rig& rig, bool free_missing, std::vector<Vec3f>& targets,
                  std::vector<std::uint8_t>& valid) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open targets file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, at_byte(e.byte), "malformed JSON");
  }
  if (!doc.is_object() || !doc.contains("targets") || !doc["targets"].is_object())
    throw InputError(path, "", "expected an object with a \"targets\" object");
  const std::size_t n = rig.marker_count();
  targets.assign(n, Vec3f::Zero());
  valid.assign(n, free_missing ? 0 : 1);
  for (std::size_t k = 0; k < n; ++k) targets[k] = rig.mesh.positions[rig.markers[k].file_vertex];
  for (auto it = doc["targets"].begin(); it != doc["targets"].end(); ++it) {
    const auto found = std::find_if(rig.markers.begin(), rig.markers.end(),
                                    [&](const MarkerBinding& m) { return m.name == it.key(); });
    if (found == rig.markers.end()) throw InputError(path, "target '" + it.key() + "'", "no such marker in the rig");
    const std::size_t k = std::size_t(found - rig.markers.begin());
    if (it.value().is_null()) {
      valid[k] = 0;
      continue;
    }
    const auto& v = it.value();
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      throw InputError(path, "target '" + it.key() + "'", "expected [x, y, z] or null");
    targets[k] = Vec3f(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
    if (!targets[k].allFinite()) throw InputError(path, "target '" + it.key() + "'", "not a finite position");
    valid[k] = 1;
  }
}

Registration reg{{"deform", "deform a rig so its markers reach target positions (one frame)", [](CLI::App& sub) {
                    auto a = std::make_shared<DeformArgs>();
                    sub.add_option("rig", a->rig, "rig file from `boneless bake`")->required();
                    sub.add_option("--targets", a->targets, "JSON {\"targets\": {\"NAME\": [x, y, z], ...}}")->required();
                    sub.add_option("-o,--output", a->output, "deformed mesh (.obj .ply .gltf .glb)")->required();
                    sub.add_option("--report", a->report, "write the frame report as JSON");
                    sub.add_flag("--free-missing", a->free_missing,
                                 "markers without a target are solved free (default: they keep their rest position)");
                    sub.add_option("--iterations", a->iterations, "Gauss-Newton steps at the optimisation level (30)");
                    sub.add_option("--relax", a->relax, "full-resolution relaxation sweeps (10)");
                    sub.add_option("--threads", a->threads, "decode threads (1)");
                    return std::function<int()>([a] {
                      auto rig = std::make_shared<const solver::Rig>(solver::load_rig(a->rig));
                      std::vector<Vec3f> targets;
                      std::vector<std::uint8_t> valid;
                      read_targets(a->targets, *rig, a->free_missing, targets, valid);
                      solver::DecoderSettings settings;
                      settings.threads = std::max(1u, a->threads);
                      settings.gauss_newton.max_iterations = std::max(0, a->iterations);
                      settings.gauss_newton.relative_tolerance = 1e-5;
                      settings.relax_sweeps = std::max(0, a->relax);
                      settings.full_energy = true;
                      solver::Decoder decoder(rig, settings);
                      const solver::FrameReport& r = decoder.decode(targets, valid);
                      if (r.fell_back) {
                        std::fprintf(stderr, "boneless: deform failed: %s\n", r.reason.c_str());
                        return kExitFailure;
                      }
                      Mesh out = rig->mesh;
                      out.positions.assign(decoder.positions().begin(), decoder.positions().end());
                      if (out.has_normals()) {
                        // Smooth normals on the welded surface, copied to every file vertex.
                        std::vector<Vec3f> welded(decoder.welded_positions().size());
                        for (std::size_t i = 0; i < welded.size(); ++i) welded[i] = decoder.welded_positions()[i].cast<float>();
                        const auto wn = vertex_normals(welded, rig->welded_triangles);
                        for (std::size_t i = 0; i < out.normals.size(); ++i) out.normals[i] = wn[rig->file_to_welded[i]];
                      }
                      write_mesh(out, a->output);
                      if (!a->report.empty()) {
                        nlohmann::ordered_json j;
                        j["energy"] = r.energy;
                        j["energy_optimisation_level"] = r.energy_opt;
                        j["energy_optimisation_level_initial"] = r.energy_opt_initial;
                        j["iterations"] = r.iterations;
                        j["line_search_steps"] = r.line_search_steps;
                        j["markers_fixed"] = r.markers_fixed;
                        j["markers_free"] = r.markers_free;
                        j["fell_back"] = r.fell_back;
                        j["ms"] = {{"place", r.ms_place},       {"coarse", r.ms_coarse}, {"optimise", r.ms_optimise},
                                   {"fine", r.ms_fine},         {"energy", r.ms_energy}, {"total", r.ms_total}};
                        write_file_atomically(a->report, j.dump(2) + "\n");
                      }
                      std::printf("%s: %zu vertices, G = %.3g, %d Gauss-Newton steps, %.1f ms\n", a->output.c_str(),
                                  out.vertex_count(), r.energy, r.iterations, r.ms_total);
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
