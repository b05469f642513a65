// `boneless morph A.obj B.obj --frames N -o morph_%03d.obj [--method pyramid|linear]
// [--pc2 OUT.pc2]`: N frames from A to B (both included), two meshes with one connectivity.
// pyramid interpolates the pyramid coordinates (angles and lengths, dissertation chapter 5)
// and reconstructs each frame; linear blends the positions. Frames are numbered from 0. Every
// frame is computed before any file is written, and each file is written atomically.
#include <cstdio>
#include <memory>
#include <regex>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/error.h"
#include "core/mesh.h"
#include "meshio/mesh_io.h"
#include "offline/pyramid/pyramid_morph.h"
#include "runtime/point_cache.h"

namespace boneless::cli {
namespace {

struct MorphArgs {
  std::string a, b, output, method = "pyramid", pc2;
  int frames = 10;
  unsigned threads = 1;
};

// The file name of frame k: the pattern's one printf integer conversion (%d, %03d, ...).
std::string frame_name(const std::string& pattern, int k) {
  char buf[4096];
  const int n = std::snprintf(buf, sizeof buf, pattern.c_str(), k);
  if (n < 0 || n >= int(sizeof buf)) throw InputError(pattern, "", "output name too long");
  return buf;
}

void check_pattern(const std::string& pattern) {
  // Exactly one %[0][width]d and no other conversion ("%%" allowed).
  static const std::regex conversion("%(%|0?[0-9]*d|[^%])");
  int integers = 0;
  for (auto it = std::sregex_iterator(pattern.begin(), pattern.end(), conversion); it != std::sregex_iterator(); ++it) {
    const std::string m = it->str();
    if (m == "%%") continue;
    if (m.back() != 'd') throw InputError(pattern, "", "the output pattern may only hold one %d (e.g. morph_%03d.obj)");
    ++integers;
  }
  if (integers != 1) throw InputError(pattern, "", "the output pattern needs one %d for the frame number (e.g. morph_%03d.obj)");
}

Registration reg{{"morph", "morph one mesh into another of the same connectivity (pyramid coordinates or linear)",
                  [](CLI::App& sub) {
  auto a = std::make_shared<MorphArgs>();
  sub.add_option("a", a->a, "source mesh")->required();
  sub.add_option("b", a->b, "target mesh, same vertices and triangles")->required();
  sub.add_option("--frames", a->frames, "frames written, both ends included (10)");
  sub.add_option("-o,--output", a->output, "frame file pattern with one %d, e.g. morph_%03d.obj")->required();
  sub.add_option("--method", a->method, "pyramid (default) or linear")->check(CLI::IsMember({"pyramid", "linear"}));
  sub.add_option("--pc2", a->pc2, "also write the frames as a PC2 point cache (file vertex order)");
  sub.add_option("--threads", a->threads, "threads (1)");
  return std::function<int()>([a] {
    if (a->frames < 2) throw InputError("", "--frames", "need at least 2 frames");
    check_pattern(a->output);
    const Mesh ma = read_mesh(a->a);
    const Mesh mb = read_mesh(a->b);
    if (ma.triangle_count() == 0) throw InputError(a->a, "", "the mesh has no triangles");
    if (ma.vertex_count() != mb.vertex_count())
      throw InputError(a->b, "", "has " + std::to_string(mb.vertex_count()) + " vertices, " + a->a + " has " +
                                     std::to_string(ma.vertex_count()));
    if (ma.triangles != mb.triangles) throw InputError(a->b, "", "its triangles differ from " + a->a + "'s");
    for (const Vec3f& p : mb.positions)
      if (!p.allFinite()) throw InputError(a->b, "", "a vertex position is not finite");
    const WeldedMesh welded = weld(ma);
    std::vector<Vec3d> pa(welded.positions.size()), pb(welded.positions.size());
    for (std::size_t w = 0; w < pa.size(); ++w) {
      pa[w] = ma.positions[welded.map.welded_to_file[w]].cast<double>();
      pb[w] = mb.positions[welded.map.welded_to_file[w]].cast<double>();
    }
    std::vector<std::vector<Vec3d>> frames;
    if (a->method == "linear") {
      frames = pyramid::linear_morph(pa, pb, std::size_t(a->frames));
    } else {
      ProgressBar bar("morph");
      pyramid::MorphOptions options;
      options.frames = std::size_t(a->frames);
      options.threads = std::max(1u, a->threads);
      options.progress = [&](double f) { bar.update(f); };
      frames = pyramid::morph(pa, pb, welded.triangles, options);
      bar.done();
    }
    // File-order positions of every frame: B's own positions where welding merged vertices
    // that B keeps apart would be lost, so each file vertex takes its welded vertex's offset
    // from A added to its own A position blend.
    std::vector<std::vector<Vec3f>> file_frames(frames.size());
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const double t = double(k) / double(frames.size() - 1);
      file_frames[k].resize(ma.vertex_count());
      for (std::size_t f = 0; f < ma.vertex_count(); ++f) {
        const std::uint32_t w = welded.map.file_to_welded[f];
        const Vec3d own = (1 - t) * ma.positions[f].cast<double>() + t * mb.positions[f].cast<double>();
        const Vec3d rep = (1 - t) * pa[w] + t * pb[w];
        file_frames[k][f] = (frames[k][w] + (own - rep)).cast<float>();
      }
    }
    Mesh out = ma;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      out.positions = file_frames[k];
      if (out.has_normals()) {
        std::vector<Vec3f> wf(frames[k].size());
        for (std::size_t w = 0; w < wf.size(); ++w) wf[w] = frames[k][w].cast<float>();
        const auto wn = vertex_normals(wf, welded.triangles);
        for (std::size_t i = 0; i < out.normals.size(); ++i) out.normals[i] = wn[welded.map.file_to_welded[i]];
      }
      write_mesh(out, frame_name(a->output, int(k)));
    }
    if (!a->pc2.empty()) {
      runtime::Pc2Writer writer(a->pc2, std::uint32_t(ma.vertex_count()));
      for (const auto& f : file_frames) writer.write_frame(f);
      writer.close();
    }
    std::printf("%d frames of %zu vertices (%s): %s\n", a->frames, ma.vertex_count(), a->method.c_str(),
                frame_name(a->output, 0).c_str());
    return kExitOk;
  });
}}};

}  // namespace
}  // namespace boneless::cli
