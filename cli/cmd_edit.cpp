// `boneless edit MESH --handles H.json --method pyramid|mean-value|laplacian|arap -o OUT
// [--report R.json]`: moves the handle vertices to the given positions and places every other
// vertex by the chosen method: pyramid coordinates (dissertation chapter 5), the mean-value
// rig (chapter 6: bake with the handles as markers, one decode), the linear Laplacian
// baseline, or ARAP (Sorkine & Alexa 2007, eval/arap_baseline.h).
// H.json = {"handles": [{"vertex": 12, "position": [x, y, z]}, ...]}, file vertex ids;
// vertices not listed are free. The output keeps the input's vertex count and order.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/mesh.h"
#include "eval/arap_baseline.h"
#include "solver/laplacian_baseline.h"
#include "meshio/mesh_io.h"
#include "offline/pyramid/pyramid_solve.h"
#include "solver/decoder.h"
#include "solver/rig.h"

namespace boneless::cli {
namespace {

struct EditArgs {
  std::string mesh, handles, method = "pyramid", output, report;
  int iterations = 100;
  int rotation_rounds = 0;
  bool stretch = false;
  unsigned threads = 1;
};

struct Handle {
  std::uint32_t vertex;  // file vertex
  Vec3f position;
};

std::vector<Handle> read_handles(const std::string& path, const Mesh& mesh, const WeldMap& map) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open handles file");
  std::ostringstream ss;
  ss << in.rdbuf();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, at_byte(e.byte), "malformed JSON");
  }
  if (!doc.is_object() || !doc.contains("handles") || !doc["handles"].is_array())
    throw InputError(path, "", "expected an object with a \"handles\" array");
  const auto& list = doc["handles"];
  if (list.empty()) throw InputError(path, "", "no handles");
  std::vector<Handle> out;
  std::vector<std::uint32_t> owner(map.welded_count(), kInvalidIndex);  // welded vertex -> file vertex
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string where = "handle " + std::to_string(k);
    const auto& h = list[k];
    if (!h.is_object() || !h.contains("vertex") || !h.contains("position"))
      throw InputError(path, where, "expected {\"vertex\": id, \"position\": [x, y, z]}");
    const auto& v = h["vertex"];
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0)
      throw InputError(path, where, "vertex must be a non-negative integer");
    const std::int64_t id = v.get<std::int64_t>();
    if (id >= std::int64_t(mesh.vertex_count()))
      throw InputError(path, where,
                       "vertex " + std::to_string(id) + " out of range (the mesh has " +
                           std::to_string(mesh.vertex_count()) + " vertices)");
    const auto& p = h["position"];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      throw InputError(path, where, "position must be [x, y, z]");
    const Vec3d pd(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    const Vec3f pf = pd.cast<float>();
    if (!pd.allFinite() || !pf.allFinite()) throw InputError(path, where, "position is not finite");
    const std::uint32_t welded = map.file_to_welded[std::size_t(id)];
    if (owner[welded] != kInvalidIndex)
      throw InputError(path, where,
                       owner[welded] == std::uint32_t(id)
                           ? "duplicate handle vertex " + std::to_string(id)
                           : "vertex " + std::to_string(id) + " is the same welded vertex as handle vertex " +
                                 std::to_string(owner[welded]));
    owner[welded] = std::uint32_t(id);
    out.push_back({std::uint32_t(id), pf});
  }
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

solver::Rig bake_for(const Mesh& mesh, const std::vector<Handle>& handles, unsigned threads) {
  std::vector<MarkerBinding> markers;
  for (std::size_t k = 0; k < handles.size(); ++k) markers.push_back({"H" + std::to_string(k), handles[k].vertex});
  solver::BakeOptions options;
  options.threads = threads;
  return solver::bake_rig(mesh, markers, options);
}

struct EditResult {
  std::vector<Vec3d> welded;  // on the weld() vertices
  int iterations = 0;
  bool converged = true;
  double seconds = 0, seconds_setup = 0;
};

// Welded positions of the rig's welded order, moved onto weld()'s order.
std::vector<Vec3d> from_rig_order(const solver::Rig& rig, const WeldMap& map, std::span<const Vec3d> rig_welded) {
  std::vector<Vec3d> out(map.welded_count());
  for (std::size_t w = 0; w < out.size(); ++w) out[w] = rig_welded[rig.file_to_welded[map.welded_to_file[w]]];
  return out;
}

EditResult run_method(const EditArgs& a, const Mesh& mesh, const WeldedMesh& welded,
                      const std::vector<Handle>& handles) {
  EditResult r;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Vec3d> rest(welded.positions.size());
  for (std::size_t i = 0; i < rest.size(); ++i) rest[i] = welded.positions[i].cast<double>();
  std::vector<std::uint32_t> ids;
  std::vector<Vec3d> targets;
  std::vector<Vec3f> targets_f;
  for (const Handle& h : handles) {
    ids.push_back(welded.map.file_to_welded[h.vertex]);
    targets.push_back(h.position.cast<double>());
    targets_f.push_back(h.position);
  }
  if (a.method == "pyramid") {
    pyramid::Solver solver(rest, welded.triangles, ids, a.threads);
    r.seconds_setup = seconds_since(t0);
    pyramid::SolveOptions options;
    options.max_iterations = a.iterations;
    options.stretch = a.stretch;
    options.rotation_rounds = a.rotation_rounds;
    ProgressBar bar("edit");
    options.progress = [&](int round, double) { bar.update(double(round + 1) / double(std::max(1, a.iterations))); };
    pyramid::SolveReport report;
    r.welded = solver.solve(targets, {}, options, &report);
    bar.done();
    r.iterations = report.iterations;
    r.converged = report.converged;
  } else if (a.method == "arap") {
    eval::ArapDeformer arap(rest, welded.triangles, ids);
    r.seconds_setup = seconds_since(t0);
    eval::ArapReport report;
    r.welded = arap.deform(targets, a.iterations, 1e-4, &report);
    r.iterations = report.iterations;
    r.converged = report.iterations < a.iterations;
  } else {
    const auto rig = std::make_shared<const solver::Rig>(bake_for(mesh, handles, a.threads));
    if (a.method == "laplacian") {
      r.seconds_setup = seconds_since(t0);
      r.welded = from_rig_order(*rig, welded.map, solver::laplacian_deform(*rig, targets_f));
    } else {
      solver::DecoderSettings settings;
      settings.threads = std::max(1u, a.threads);
      settings.gauss_newton.max_iterations = std::max(0, std::min(a.iterations, 30));
      settings.gauss_newton.relative_tolerance = 1e-5;
      settings.relax_sweeps = 10;
      solver::Decoder decoder(rig, settings);
      r.seconds_setup = seconds_since(t0);
      const solver::FrameReport& fr = decoder.decode(targets_f);
      if (fr.fell_back) throw std::runtime_error("mean-value decode failed: " + fr.reason);
      r.welded = from_rig_order(*rig, welded.map, decoder.welded_positions());
      r.iterations = fr.iterations;
    }
  }
  r.seconds = seconds_since(t0);
  return r;
}

double largest_edge_stretch(const WeldedMesh& welded, std::span<const Vec3d> x) {
  double worst = 0;
  for (const Tri& t : welded.triangles)
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t i = t[c], j = t[(c + 1) % 3];
      const double rest = (welded.positions[i] - welded.positions[j]).cast<double>().norm();
      if (rest > 0) worst = std::max(worst, (x[i] - x[j]).norm() / rest);
    }
  return worst;
}

Registration reg{{"edit", "move handle vertices and let the rest follow (pyramid, mean-value, laplacian, arap)",
                  [](CLI::App& sub) {
  auto a = std::make_shared<EditArgs>();
  sub.add_option("mesh", a->mesh, "mesh file (.obj .ply .off .gltf .glb)")->required();
  sub.add_option("--handles", a->handles, "JSON {\"handles\": [{\"vertex\": id, \"position\": [x, y, z]}, ...]}")
      ->required();
  sub.add_option("--method", a->method, "pyramid (default), mean-value, laplacian or arap")
      ->check(CLI::IsMember({"pyramid", "mean-value", "laplacian", "arap"}));
  sub.add_option("-o,--output", a->output, "edited mesh (.obj .ply .gltf .glb)")->required();
  sub.add_option("--report", a->report, "write seconds, iterations, G and the largest edge stretch as JSON");
  sub.add_option("--iterations", a->iterations, "most rounds / iterations (100; mean-value: Gauss-Newton steps, at most 30)");
  sub.add_option("--rotation-rounds", a->rotation_rounds, "pyramid: rotated-offset rounds first (0; helps large turns)");
  sub.add_flag("--stretch", a->stretch, "pyramid: the chapter's stretch term in the weights");
  sub.add_option("--threads", a->threads, "threads (1)");
  return std::function<int()>([a] {
    const Mesh mesh = read_mesh(a->mesh);
    if (mesh.triangle_count() == 0) throw InputError(a->mesh, "", "the mesh has no triangles");
    const WeldedMesh welded = weld(mesh);
    const std::vector<Handle> handles = read_handles(a->handles, mesh, welded.map);
    const EditResult r = run_method(*a, mesh, welded, handles);
    std::vector<Vec3f> wf(r.welded.size());
    for (std::size_t i = 0; i < wf.size(); ++i) wf[i] = r.welded[i].cast<float>();
    for (const Vec3f& p : wf)
      if (!p.allFinite()) {
        std::fprintf(stderr, "boneless: edit failed: the %s solve gave a non-finite position\n", a->method.c_str());
        return kExitFailure;
      }
    Mesh out = mesh;
    out.positions = unweld_positions(welded.map, wf);
    if (out.has_normals()) {
      const auto wn = vertex_normals(wf, welded.triangles);
      for (std::size_t i = 0; i < out.normals.size(); ++i) out.normals[i] = wn[welded.map.file_to_welded[i]];
    }
    const double stretch = largest_edge_stretch(welded, r.welded);
    double energy = -1;
    if (!a->report.empty()) {
      // G of the result (chapter 6, eq. 6.3, normalised by the squared diagonal), the figure the
      // product reports, on a rig baked with the handles as markers (not counted in seconds).
      const auto rig = std::make_shared<const solver::Rig>(bake_for(mesh, handles, a->threads));
      solver::Decoder decoder(rig, {});
      std::vector<Vec3d> rig_welded(rig->welded_positions.size());
      for (std::size_t f = 0; f < mesh.vertex_count(); ++f)
        rig_welded[rig->file_to_welded[f]] = r.welded[welded.map.file_to_welded[f]];
      energy = decoder.full_energy(rig_welded);
    }
    write_mesh(out, a->output);
    if (!a->report.empty()) {
      nlohmann::ordered_json j;
      j["method"] = a->method;
      j["vertices"] = mesh.vertex_count();
      j["handles"] = handles.size();
      j["seconds"] = r.seconds;
      j["seconds_setup"] = r.seconds_setup;
      j["iterations"] = r.iterations;
      j["converged"] = r.converged;
      j["energy"] = energy;
      j["largest_edge_stretch"] = stretch;
      write_file_atomically(a->report, j.dump(2) + "\n");
    }
    std::printf("%s: %zu vertices, %zu handles, %s, %d iterations, %.3f s, largest edge stretch %.3f\n",
                a->output.c_str(), out.vertex_count(), handles.size(), a->method.c_str(), r.iterations, r.seconds,
                stretch);
    return kExitOk;
  });
}}};

}  // namespace
}  // namespace boneless::cli
