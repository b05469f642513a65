// `arap_playback MESH.obj CLIP.c3d [--map-frame K] [--align-frame K] [--every N] [--frames A:B]
//   [--methods boneless,mean-value,arap,sre] [--iterations I] [--transfer] [--soft-misfit F] [--json]`: shape quality of real
// capture played on a character (issue 15's measurement). The clip's markers are mapped onto the
// mesh's body group on frame K (as `boneless map --scan` picks it), the rig is baked, and every
// N-th frame of the clip goes through the retargeter (aligned on the same frame) and then through
// each method with identical targets: boneless (the ARAP energy, ShapeEnergy::kArap), boneless with
// eq. 6.3's G (mean-value), CGAL ARAP (spokes and rims, I warm-started iterations) and CGAL
// SRE_ARAP. Per method: frames with any inverted triangle (eval/fold_count.h's local-frame test),
// the most in one frame, frames with more than 2, and the largest edge stretch and squash.
// --transfer: the retargeter carries the subject's motion to the character's proportions
// (mocap_io/motion_transfer.h) instead of pinning the character to the subject's positions.
// Built only where CGAL is found (benchmarks/arap.cmake).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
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
#include "offline/preview/preview.h"
#include "solver/decoder.h"
#include "solver/rig.h"

namespace {
using namespace boneless;

struct Tally {
  std::string name;
  std::size_t frames = 0, frames_with_folds = 0, frames_over_two = 0, max_folds = 0, total_folds = 0;
  double max_stretch = 1, max_squash = 1, ms = 0;
  std::int64_t worst_frame = -1, stretch_frame = -1, squash_frame = -1;
  std::vector<std::pair<std::int64_t, std::size_t>> folded;  // (frame, folds) where any
  std::vector<std::size_t> per_frame;
  std::vector<std::size_t> soft_frames;  // boneless: per marker, frames it gave way
  std::vector<double> max_miss;          // boneless: per marker, largest miss
  std::map<std::string, std::size_t> fold_sites;  // folded triangles by their nearest marker (rest)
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
  bool json = false, transfer = false;
  std::int64_t png_frame = -1;
  int refine = -1, neighbours = 0;
  double rigid_floor = 0;
  app.add_option("--transfer-refine", refine, "motion transfer: refinement rounds");
  app.add_option("--transfer-neighbours", neighbours, "motion transfer: neighbours per marker");
  app.add_option("--transfer-floor", rigid_floor, "motion transfer: rigidity floor, fraction of the extent");
  std::string png;
  app.add_option("--png-frame", png_frame, "with --png: the frame whose first-method pose is drawn");
  app.add_option("--png", png, "preview PNG (front and side) of --png-frame, the targets drawn as markers");
  app.add_flag("--transfer", transfer, "motion transfer onto the character's proportions");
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
    ro.transfer_motion = transfer;
    if (refine >= 0) ro.transfer.refine_rounds = refine;
    if (neighbours > 0) ro.transfer.neighbours = neighbours;
    if (rigid_floor > 0) ro.transfer.rigid_floor = rigid_floor;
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
    const double rig_diagonal = rig->diagonal;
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
        const std::size_t slot = tallies.size();
        solves.push_back([dec, slot, rig_diagonal, &tallies](const mocap::RetargetFrame& fr) {
          const solver::FrameReport& rep = dec->decode(fr.targets, fr.valid);
          Tally& t = tallies[slot];
          t.soft_frames.resize(rep.marker_miss.size(), 0);
          t.max_miss.resize(rep.marker_miss.size(), 0.0);
          for (std::size_t k = 0; k < rep.marker_miss.size(); ++k) {
            t.max_miss[k] = std::max(t.max_miss[k], double(rep.marker_miss[k]));
            // A held marker more than 1 % of the diagonal off its target gave way.
            if (rep.marker_miss[k] > 0.01f * rig_diagonal) ++t.soft_frames[k];
          }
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
        const std::vector<std::uint32_t> inverted = folds.inverted(x);
        const std::size_t n = inverted.size();
        for (std::uint32_t tri : inverted) {
          const Vec3f c = body.positions[body.triangles[tri][0]];
          std::size_t best = 0;
          for (std::size_t k = 1; k < bindings.size(); ++k)
            if ((body.positions[bindings[k].file_vertex] - c).squaredNorm() < (body.positions[bindings[best].file_vertex] - c).squaredNorm())
              best = k;
          ++tallies[i].fold_sites[bindings[best].name];
        }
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
        if (es.squash > t.max_squash) t.squash_frame = f;
        if (n) t.folded.push_back({f, n});
        t.max_stretch = std::max(t.max_stretch, es.stretch);
        t.max_squash = std::max(t.max_squash, es.squash);
        t.per_frame.push_back(n);
        if (i == 0 && f == png_frame && !png.empty()) {
          Mesh posed = body;
          posed.positions = x;
          std::vector<preview::PreviewMarker> pm;
          for (std::size_t k = 0; k < bindings.size(); ++k)
            if (fr.valid[k]) pm.push_back({bindings[k].name, fr.targets[k], false});
          preview::write_preview_png(posed, pm, {}, png);
        }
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
                   {"stretch_frame", t.stretch_frame}, {"squash_frame", t.squash_frame}, {"folded_frames", t.folded}, {"fold_sites", t.fold_sites},
                   {"ms_per_frame", t.ms / double(std::max<std::size_t>(t.frames, 1))}};
      // Markers whose target was not met (more than 1 % of the diagonal off) on some frame.
      for (std::size_t k = 0; k < t.soft_frames.size(); ++k)
        if (t.soft_frames[k]) {
          j[t.name]["markers_missed"][bindings[k].name] = {{"frames", t.soft_frames[k]},
                                                             {"max_miss_percent_diagonal", 100.0 * t.max_miss[k] / rig_diagonal}};
          if (!json)
            std::printf("  %-10s marker %s missed its target on %zu frames (at most %.2f %% of the diagonal)\n", t.name.c_str(),
                        bindings[k].name.c_str(), t.soft_frames[k], 100.0 * t.max_miss[k] / rig_diagonal);
        }
      if (!json)
        std::printf("%-10s %zu frames: %zu with folds (%.1f %%), %zu with > 2, max %zu (frame %lld), mean %.2f; edge stretch "
                    "%.2fx (frame %lld), squash %.2fx; %.2f ms/frame\n",
                    t.name.c_str(), t.frames, t.frames_with_folds, 100.0 * double(t.frames_with_folds) / double(std::max<std::size_t>(t.frames, 1)),
                    t.frames_over_two, t.max_folds, static_cast<long long>(t.worst_frame),
                    double(t.total_folds) / double(std::max<std::size_t>(t.frames, 1)), t.max_stretch,
                    static_cast<long long>(t.stretch_frame), t.max_squash, t.ms / double(std::max<std::size_t>(t.frames, 1)));
    }
    if (!json)
      for (const Tally& t : tallies) {
        std::printf("  %-10s squash worst on frame %lld; folds on frames:", t.name.c_str(), static_cast<long long>(t.squash_frame));
        for (const auto& [f, n] : t.folded) std::printf(" %lld (%zu)", static_cast<long long>(f), n);
        std::printf("\n  %-10s folded triangles by nearest marker:", t.name.c_str());
        for (const auto& [name, count] : t.fold_sites) std::printf(" %s %zu", name.c_str(), count);
        std::printf("\n");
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
