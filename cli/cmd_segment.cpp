// `boneless segment MESH -o OUT.seg [--dmax D] [--png preview.png]`: segments the mesh into
// nearly convex parts (dissertation chapter 7, offline/shuffler/segment.h) and writes one part
// label per face per line, faces in file order after triangulation (the Princeton
// Segmentation Benchmark's .seg format). Geometry runs on the welded vertices, so seams in the
// file do not cut parts.
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/command.h"
#include "cli/progress.h"
#include "core/error.h"
#include "core/mesh.h"
#include "core/thread_pool.h"
#include "meshio/mesh_io.h"
#include "offline/preview/preview.h"
#include "offline/shuffler/seg_file.h"
#include "offline/shuffler/segment.h"

namespace boneless::cli {
namespace {

struct SegmentArgs {
  std::string mesh, output, png;
  double dmax = shuffler::SegmentOptions{}.dmax;
  unsigned threads = 2;
};

Registration reg{{"segment", "segment a mesh into nearly convex parts, PSB .seg output (chapter 7)",
                  [](CLI::App& sub) {
                    auto a = std::make_shared<SegmentArgs>();
                    sub.add_option("mesh", a->mesh, "mesh (OBJ, PLY, OFF, glTF)")->required();
                    sub.add_option("-o,--output", a->output, "OUT.seg: one part label per face per line")->required();
                    sub.add_option("--dmax", a->dmax,
                                   "largest convexity error of a part (eq. 7.1), fraction of the bounding-box "
                                   "diagonal (default 0.008)");
                    sub.add_option("--png", a->png, "picture of the parts, front and side");
                    sub.add_option("--threads", a->threads, "threads (default 2)");
                    return std::function<int()>([a] {
                      if (!(a->dmax > 0) || a->dmax > 1) throw InputError("", "--dmax", "must be in (0, 1]");
                      const Mesh mesh = read_mesh(a->mesh);
                      if (mesh.triangles.empty()) throw InputError(a->mesh, "", "no triangles to segment");
                      const WeldedMesh welded = weld(mesh);
                      std::vector<Tri> tris(mesh.triangles.size());
                      for (std::size_t f = 0; f < tris.size(); ++f)
                        for (int k = 0; k < 3; ++k) tris[f][k] = welded.map.file_to_welded[mesh.triangles[f][k]];
                      ThreadPool pool(std::max(1u, a->threads));
                      shuffler::SegmentOptions opt;
                      opt.dmax = a->dmax;
                      opt.pool = &pool;
                      ProgressBar bar("segment");
                      opt.progress = [&bar](double f) { bar.update(f); };
                      const auto t0 = std::chrono::steady_clock::now();
                      const shuffler::Segmentation s = shuffler::segment(welded.positions, tris, opt);
                      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                      bar.done();
                      shuffler::write_seg(a->output, s.labels);
                      if (!a->png.empty()) {
                        std::vector<preview::Panel> panels(2);
                        for (auto& p : panels) {
                          p.mesh = &mesh;
                          for (std::uint32_t l : s.labels) p.face_colours.push_back(preview::label_colour(l));
                        }
                        panels[0].view = preview::front_view(Vec3f::UnitY(), Vec3f::UnitZ());
                        panels[0].title = std::to_string(s.part_count) + " parts";
                        panels[1].view = preview::side_view(Vec3f::UnitY(), Vec3f::UnitZ());
                        panels[1].title = "side";
                        preview::write_png(preview::render_panels(panels, 512, 512), a->png);
                      }
                      std::printf("%zu faces -> %zu parts (%zu grown, %d rounds), largest convexity error %.4f of the "
                                  "diagonal, %.2f s -> %s\n",
                                  mesh.triangles.size(), s.part_count, s.grown_parts, s.rounds, s.max_error, secs,
                                  a->output.c_str());
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
