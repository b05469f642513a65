// `arap_playback MESH.obj CLIP.c3d [--map-frame K] [--align-frame K] [--every N] [--frames A:B]
//   [--methods boneless,mean-value,arap,sre] [--iterations I] [--json]`: shape quality of real
// capture played on a character (issue 15's measurement). The clip's markers are mapped onto the
// mesh's body group on frame K (as `boneless map --scan` picks it), the rig is baked, and every
// N-th frame of the clip goes through the retargeter (aligned on the same frame) and then through
// each method with identical targets: boneless (the ARAP energy, ShapeEnergy::kArap), boneless with
// eq. 6.3's G (mean-value), CGAL ARAP (spokes and rims, I warm-started iterations) and CGAL
// SRE_ARAP. Per method: frames with any inverted triangle (eval/fold_count.h's local-frame test),
// the most in one frame, frames with more than 2, and the largest edge stretch and squash.
// Built only where CGAL is found (benchmarks/arap.cmake).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "benchmarks/arap_deform.h"
#include "core/error.h"
#include "meshio/mesh_io.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/retarget.h"
#include "eval/accuracy.h"
#include "eval/fold_count.h"
#include "offline/markers/marker_mapping.h"
#include "solver/decoder.h"
#include "solver/rig.h"

namespace {
using namespace boneless;

struct Tally {
  std::string name;
  std::size_t frames = 0, frames_with_folds = 0, frames_over_two = 0, max_folds = 0, total_folds = 0;
  double max_stretch = 1, max_squash = 1, ms = 0;
  std::int64_t worst_frame = -1, stretch_frame = -1;
  std::vector<std::size_t> per_frame;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shape quality of a real clip played on a mesh: boneless against CGAL ARAP and SRE_ARAP"};
  std::string mesh_file, clip_file, methods = "boneless,mean-value,arap,sre", frames;
  std::int64_t map_frame = 75, align_frame = -1;
  int every = 5;
  unsigned iterations = 10;
  unsigned threads = 2;
  double soft_misfit = -1;
  bool json = false;
  app.add_option("mesh", mesh_file)->required();
  app.add_option("clip", clip_file)->required();
  app.add_option("--map-frame", map_frame, "frame the markers are mapped on (default 75, as map --scan 27 picks for 85_02)");
  app.add_option("--align-frame", align_frame, "retargeter alignment frame (default: the map frame)");
  app.add_option("--every", every, "every N-th frame");
  app.add_option("--frames", frames, "A:B, a range of clip frames");
  app.add_option("--methods", methods, "comma-separated: boneless, mean-value, arap, sre");
  app.add_option("--iterations", iterations, "CGAL iterations per frame (warm-started)");
  app.add_option("--threads", threads, "decoder threads");
  app.add_option("--soft-misfit", soft_misfit, "decoder robust markers, fraction of the diagonal (default: the decoder's)");
  app.add_flag("--json", json);
  CLI11_PARSE(app, argc, argv);
  if (align_frame < 0) align_frame = map_frame;
  try {
    const Mesh file_mesh = read_mesh(mesh_file);
    Mesh body;
    {
      const std::uint32_t label = find_face_label(file_mesh, "body");
      std::vector<std::uint32_t> part_to_file;
      body = label == kInvalidIndex ? file_mesh : face_label_part(file_mesh, label, part_to_file);
    }
    auto stream = mocap::open_marker_stream(clip_file);
    markers::MappingOptions mo;
    mo.markers_up = mocap::detect_up_axis(*stream).vector().cast<float>();
    const mocap::MarkerFrame mf = stream->read(map_frame);
    const markers::MappingResult map = markers::map_markers(body, stream->labels(), mf.positions, mf.valid, mo);
    std::vector<MarkerBinding> bindings;
    std::vector<mocap::MarkerAnchor> rb;
    for (const markers::MappedMarker& m : map.markers)
      if (m.used) bindings.push_back({m.name, m.vertex}), rb.push_back({m.name, body.positions[m.vertex]});
    solver::BakeOptions bo;
    bo.threads = threads;
    auto rig = std::make_shared<const solver::Rig>(solver::bake_rig(body, bindings, bo, mesh_file));
    mocap::RetargetOptions ro;
    ro.align_frame = align_frame;
    mocap::Retargeter retarget(*stream, rb, ro);
    std::int64_t f0 = 0, f1 = retarget.frame_count();
    if (!frames.empty()) {
      const auto c = frames.find(':');
      f0 = std::stoll(frames.substr(0, c));
      f1 = std::min<std::int64_t>(f1, std::stoll(frames.substr(c + 1)));
    }
    const eval::FoldCounter folds(body.positions, body.triangles);
    std::vector<Vec3d> rest_file(body.vertex_count());
    for (std::size_t i = 0; i < rest_file.size(); ++i) rest_file[i] = body.positions[i].cast<double>();

    std::vector<Tally> tallies;
    std::vector<std::function<std::vector<Vec3f>(const mocap::RetargetFrame&)>> solves;
    std::stringstream ms(methods);
    for (std::string m; std::getline(ms, m, ',');) {
      Tally t;
      t.name = m;
      if (m == "boneless" || m == "mean-value") {
        solver::DecoderSettings ds;
        ds.threads = threads;
        ds.energy = m == "mean-value" ? solver::ShapeEnergy::kMeanValue : solver::ShapeEnergy::kArap;
        if (soft_misfit >= 0) ds.soft_misfit = soft_misfit;
        auto dec = std::make_shared<solver::Decoder>(rig, ds);
        solves.push_back([dec](const mocap::RetargetFrame& fr) {
          dec->decode(fr.targets, fr.valid);
          return std::vector<Vec3f>(dec->positions().begin(), dec->positions().end());
        });
      } else if (m == "arap" || m == "sre") {
        // Controls: the markers valid in the alignment frame (CGAL's control set is fixed).
        auto arap = std::make_shared<bench::ArapDeformer>(rig->welded_positions, rig->welded_triangles,
                                                          rig->hierarchy.markers,
                                                          m == "sre" ? bench::ArapVariant::kSre : bench::ArapVariant::kPlain);
        auto last = std::make_shared<std::vector<Vec3f>>();
        solves.push_back([arap, rig, iterations, last](const mocap::RetargetFrame& fr) {
          std::vector<Vec3f> t(fr.targets.begin(), fr.targets.end());
          // An invalid marker keeps its last target (CGAL cannot free a control per frame).
          if (last->size() == t.size())
            for (std::size_t k = 0; k < t.size(); ++k)
              if (!fr.valid[k]) t[k] = (*last)[k];
          *last = t;
          const std::vector<Vec3d> w = arap->deform(t, iterations);
          std::vector<Vec3f> out(rig->file_to_welded.size());
          for (std::size_t i = 0; i < out.size(); ++i) out[i] = w[rig->file_to_welded[i]].cast<float>();
          return out;
        });
      } else {
        throw std::runtime_error("unknown method " + m);
      }
      tallies.push_back(t);
    }
    mocap::RetargetFrame fr;
    for (std::int64_t f = f0; f < f1; f += every) {
      retarget.read(f, fr);
      for (std::size_t i = 0; i < solves.size(); ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::vector<Vec3f> x = solves[i](fr);
        tallies[i].ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const std::size_t n = folds.inverted(x).size();
        std::vector<Vec3d> xd(x.size());
        for (std::size_t v = 0; v < x.size(); ++v) xd[v] = x[v].cast<double>();
        const eval::EdgeStretch es = eval::edge_stretch(rest_file, xd, body.triangles);
        Tally& t = tallies[i];
        ++t.frames;
        t.frames_with_folds += n ? 1 : 0;
        t.frames_over_two += n > 2 ? 1 : 0;
        t.total_folds += n;
        if (n > t.max_folds) t.max_folds = n, t.worst_frame = f;
        if (es.stretch > t.max_stretch) t.stretch_frame = f;
        t.max_stretch = std::max(t.max_stretch, es.stretch);
        t.max_squash = std::max(t.max_squash, es.squash);
        t.per_frame.push_back(n);
      }
    }
    nlohmann::json j;
    j["mesh"] = mesh_file;
    j["clip"] = clip_file;
    j["map_frame"] = map_frame;
    j["align_frame"] = align_frame;
    j["every"] = every;
    j["triangles"] = body.triangle_count();
    j["markers"] = bindings.size();
    for (const Tally& t : tallies) {
      j[t.name] = {{"frames", t.frames}, {"frames_with_folds", t.frames_with_folds}, {"frames_over_two", t.frames_over_two},
                   {"max_folds", t.max_folds}, {"mean_folds", double(t.total_folds) / double(std::max<std::size_t>(t.frames, 1))},
                   {"worst_frame", t.worst_frame}, {"max_stretch", t.max_stretch}, {"max_squash", t.max_squash},
                   {"stretch_frame", t.stretch_frame}, {"ms_per_frame", t.ms / double(std::max<std::size_t>(t.frames, 1))}};
      if (!json)
        std::printf("%-10s %zu frames: %zu with folds (%.1f %%), %zu with > 2, max %zu (frame %lld), mean %.2f; edge stretch "
                    "%.2fx (frame %lld), squash %.2fx; %.2f ms/frame\n",
                    t.name.c_str(), t.frames, t.frames_with_folds, 100.0 * double(t.frames_with_folds) / double(std::max<std::size_t>(t.frames, 1)),
                    t.frames_over_two, t.max_folds, static_cast<long long>(t.worst_frame),
                    double(t.total_folds) / double(std::max<std::size_t>(t.frames, 1)), t.max_stretch,
                    static_cast<long long>(t.stretch_frame), t.max_squash, t.ms / double(std::max<std::size_t>(t.frames, 1)));
    }
    if (json) std::cout << j.dump(2) << "\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << "arap_playback: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "arap_playback: " << e.what() << "\n";
    return 1;
  }
}
