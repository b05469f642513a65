// `boneless export RIG CLIP -o anim.pc2 | frames_%05d.obj`: the decoded animation as a point
// cache (PC2, with the rest mesh beside it as anim.obj so a DCC tool can load both) or as an
// OBJ sequence. Vertex order is the rig mesh's file order throughout.
#include <cstdio>
#include <memory>

#include "cli/command.h"
#include "cli/clip_options.h"
#include "pipeline/playback.h"
#include "cli/progress.h"
#include "core/error.h"
#include "meshio/mesh_io.h"
#include "runtime/frame_output.h"
#include "runtime/point_cache.h"

namespace boneless::cli {
namespace {

struct ExportOptions {
  pipeline::PlaybackRequest request;
  std::string output;
};

Registration reg{{"export", "Export a decoded clip as a PC2 point cache or an OBJ sequence", [](CLI::App& sub) {
                    auto o = std::make_shared<ExportOptions>();
                    add_clip_options(sub, o->request);
                    sub.add_option("-o,--output", o->output, "anim.pc2, or frames_%05d.obj")->required();
                    sub.add_option("--fps", o->request.fps, "resample the clip to this rate");
                    return std::function<int()>([o] {
                      const std::filesystem::path out(o->output);
                      const bool pc2 = out.extension() == ".pc2";
                      const bool obj_sequence = out.extension() == ".obj" && o->output.find('%') != std::string::npos;
                      if (!pc2 && !obj_sequence)
                        throw InputError(o->output, "", "expected a .pc2 file or an OBJ pattern like frames_%05d.obj");
                      if (obj_sequence) runtime::expand_frame_pattern(o->output, 0);  // a bad pattern fails now
                      o->request.upright = false;  // the cache keeps the mesh's own frame
                      auto source = pipeline::make_clip_source(o->request);
                      const solver::Rig& rig = source->rig();
                      Mesh frame_mesh = rig.mesh;
                      frame_mesh.normals.clear();  // rest normals would be wrong on posed frames
                      std::unique_ptr<runtime::Pc2Writer> cache;
                      if (pc2)
                        cache = std::make_unique<runtime::Pc2Writer>(out, std::uint32_t(rig.mesh.vertex_count()), 0.0f, 1.0f);
                      ProgressBar bar("export");
                      runtime::SourceFrame frame;
                      std::size_t fell_back = 0;
                      for (std::size_t i = 0; i < source->frame_count(); ++i) {
                        source->produce(i, frame);
                        if (source->records()[i].fell_back) ++fell_back;
                        if (cache) {
                          cache->write_frame(frame.positions);
                        } else {
                          frame_mesh.positions = frame.positions;
                          write_mesh(frame_mesh, runtime::expand_frame_pattern(o->output, i));
                        }
                        bar.update(double(i + 1) / double(source->frame_count()));
                      }
                      if (cache) {
                        cache->close();
                        std::filesystem::path rest = out;
                        rest.replace_extension(".obj");
                        Mesh rest_mesh = rig.mesh;
                        write_mesh(rest_mesh, rest);
                        std::fprintf(stderr, "\nrest mesh: %s\n", rest.string().c_str());
                      }
                      bar.done();
                      std::fprintf(stderr, "wrote %zu frames (%zu vertices each) to %s\n", source->frame_count(),
                                   rig.mesh.vertex_count(), o->output.c_str());
                      if (fell_back) std::fprintf(stderr, "boneless: warning: %zu frame(s) kept the last good pose\n", fell_back);
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
