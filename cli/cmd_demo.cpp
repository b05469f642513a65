// `boneless demo`: the bundled default. Generates the humanoid, writes a procedural walk as a
// real C3D file (the same path a user's clip takes), bakes the rig, then plays it in a window
// when a display exists, or renders demo.mp4 when none does. Needs nothing from shared data.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "cli/command.h"
#include "cli/playback.h"
#include "cli/progress.h"
#include "core/error.h"
#include "core/humanoid.h"
#include "core/marker_map.h"
#include "core/mesh_io.h"
#include "core/shapes.h"
#include "mocap_io/c3d_writer.h"
#include "runtime/video_writer.h"
#include "solver/rig.h"
#include "solver/rig_file.h"

namespace boneless::cli {
namespace {

struct DemoOptions {
  std::string dir = "boneless-demo";
  std::size_t vertices = 30000;
  double seconds = 6.0;
  double rate = 60.0;
  bool force_video = false;
  std::string size = "1280x720";
};

// The walk's 40 landmark markers in millimetres, Y up, as a capture system would write them.
void write_walk_c3d(const std::filesystem::path& path, double seconds, double rate) {
  mocap::C3dWriteSpec spec;
  spec.rate = rate;
  spec.units = "mm";
  spec.storage = mocap::C3dStorage::kFloat;
  for (const HumanoidLandmark& m : humanoid_landmark_points()) spec.labels.push_back(m.name);
  const std::int64_t frames = std::int64_t(seconds * rate);
  mocap::write_c3d(path, spec, frames, [&](std::int64_t k, mocap::C3dFrame& f) {
    std::vector<Vec3f> markers = humanoid_walk_markers(double(k) / rate);
    f.xyz.resize(markers.size());
    f.valid.assign(markers.size(), 1);
    for (std::size_t i = 0; i < markers.size(); ++i) f.xyz[i] = markers[i] * 1000.0f;
  });
}

Registration reg{{"demo", "The bundled default: a generated character walks (window, or demo.mp4 headless)", [](CLI::App& sub) {
                    auto o = std::make_shared<DemoOptions>();
                    sub.add_option("-o,--output-dir", o->dir, "folder for the demo's files");
                    sub.add_option("--vertices", o->vertices, "character size (5000..200000 vertices)");
                    sub.add_option("--seconds", o->seconds, "clip length");
                    sub.add_flag("--video", o->force_video, "render demo.mp4 even when a display exists");
                    sub.add_option("--size", o->size, "image size WxH");
                    return std::function<int()>([o] {
                      if (o->vertices < 5000 || o->vertices > 200000)
                        throw InputError("--vertices", "", "the humanoid takes 5000 to 200000 vertices");
                      if (!(o->seconds > 0 && o->seconds <= 600)) throw InputError("--seconds", "", "must be in (0, 600]");
                      std::filesystem::path dir(o->dir);
                      std::filesystem::create_directories(dir);
                      const auto mesh_path = dir / "humanoid.glb", map_path = dir / "humanoid.markers.json";
                      const auto clip_path = dir / "walk.c3d", rig_path = dir / "humanoid.rig";

                      Mesh mesh = make_humanoid(o->vertices);
                      write_mesh(mesh, mesh_path);
                      MarkerMap map;
                      for (auto& [name, v] : humanoid_landmarks(mesh)) map.markers.push_back({name, v});
                      write_marker_map(map, map_path);
                      write_walk_c3d(clip_path, o->seconds, o->rate);
                      std::fprintf(stderr, "demo: %s (%zu vertices), %s (%zu markers), %s (%.0f frames at %.0f Hz)\n",
                                   mesh_path.string().c_str(), mesh.vertex_count(), map_path.string().c_str(),
                                   map.markers.size(), clip_path.string().c_str(), o->seconds * o->rate, o->rate);

                      std::vector<solver::MarkerBinding> bindings;
                      for (const auto& m : map.markers) bindings.push_back({m.name, m.vertex});
                      solver::BakeOptions bake;
                      ProgressBar bake_bar("bake  ");
                      bake.progress = [&](double f) { bake_bar.update(f); };
                      solver::Rig rig = solver::bake_rig(mesh, bindings, bake, mesh_path.string());
                      bake_bar.done();
                      solver::save_rig(rig, rig_path);

                      PlaybackRequest r;
                      r.rig = rig_path;
                      r.clip = clip_path;
                      parse_size(o->size, r.width, r.height);
                      const bool display = std::getenv("DISPLAY") != nullptr;
                      if (display && !o->force_video) {
                        r.target = runtime::RenderTarget::kWindow;
                        r.max_fps = 30.0;  // like `play --fps auto`: the 60 Hz walk shown at 30 fps
                        auto source = make_clip_source(r);
                        run_playback(r, *source);
                        return kExitOk;
                      }
                      const auto video_path = dir / "demo.mp4";
                      r.target = runtime::RenderTarget::kOffscreen;
                      r.real_time = false;
                      r.overlay = runtime::PlayerOptions::Overlay::kCaption;
                      auto source = make_clip_source(r);
                      runtime::VideoWriter video(video_path, r.width, r.height, source->frame_rate());
                      ProgressBar bar("render");
                      r.on_frame = [&](std::size_t, const runtime::RgbaImage& pixels) { video.write_frame(pixels); };
                      r.on_progress = [&](std::size_t done, std::size_t total) { bar.update(double(done) / double(total)); };
                      run_playback(r, *source);
                      video.close();
                      bar.done();
                      std::fprintf(stderr, "demo: no display, wrote %s (%llu frames)\n", video_path.string().c_str(),
                                   static_cast<unsigned long long>(video.frame_count()));
                      return kExitOk;
                    });
                  }}};

}  // namespace
}  // namespace boneless::cli
