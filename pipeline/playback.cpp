#include "pipeline/playback.h"

#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <thread>

#include "core/error.h"
#include "mocap_io/live_marker_stream.h"
#include "mocap_io/qtm_protocol.h"
#include "mocap_io/retarget.h"
#include "mocap_io/tcp_socket.h"
#include "runtime/texture.h"
#include "solver/rig_file.h"

namespace boneless::pipeline {

void parse_size(const std::string& text, std::uint32_t& width, std::uint32_t& height) {
  auto x = text.find('x');
  auto bad = [&] { return InputError("--size", "", "expected WIDTHxHEIGHT with even sizes 16..8192, got '" + text + "'"); };
  if (x == std::string::npos) throw bad();
  std::uint32_t w = 0, h = 0;
  auto r1 = std::from_chars(text.data(), text.data() + x, w);
  auto r2 = std::from_chars(text.data() + x + 1, text.data() + text.size(), h);
  if (r1.ec != std::errc() || r1.ptr != text.data() + x || r2.ec != std::errc() || r2.ptr != text.data() + text.size())
    throw bad();
  if (w < 16 || h < 16 || w > 8192 || h > 8192 || w % 2 || h % 2) throw bad();
  width = w;
  height = h;
}

std::unique_ptr<ClipSource> make_clip_source(const PlaybackRequest& request) {
  auto rig = std::make_shared<const solver::Rig>(solver::load_rig(request.rig));
  ClipSourceOptions options;
  parse_frame_range(request.frames, options);
  if (request.bvh_scale) {
    if (!(*request.bvh_scale > 0)) throw InputError("--scale", "", "must be positive");
    options.retarget.unit_scale = *request.bvh_scale;
  }
  if (!request.up_axis.empty()) {
    auto axis = parse_axis(request.up_axis);
    if (!axis) throw InputError("--up", "", "expected x, y, z with an optional sign, got '" + request.up_axis + "'");
    options.retarget.up_axis = *axis;
  }
  options.retarget.align_frame = request.align_frame;
  if (!request.align_frame) options.stored_align_frame = rig->align_frame;
  options.output_fps = request.fps;
  options.max_output_fps = request.max_fps;
  options.upright = request.upright;
  options.decoder.threads = request.threads ? request.threads : std::max(1u, std::thread::hardware_concurrency());
  std::unique_ptr<ClipSource> source;
  if (!request.live.empty()) {
    if (!request.clip.empty())
      throw InputError("--live", "", "give a clip file or --live, not both (" + request.clip.string() + ")");
    std::string host;
    int port = 0;
    mocap::parse_host_port(request.live, mocap::qtm::kDefaultPort, host, port);
    mocap::LiveOptions live;
    // A live stream has no end: play --frames' end, else a day at 120 Hz (the window closes first).
    live.frames = options.end_frame >= 0 ? options.end_frame : std::int64_t(24) * 3600 * 120;
    auto stream = std::make_unique<mocap::LiveMarkerStream>(host, port, live);
    // A live frame has no future: no gap filling (it looks ahead), the server's stated up axis,
    // and the alignment calibrated on the first live frame (the rig's stored frame belongs to
    // the clip its map was made from).
    options.retarget.max_gap = 0;
    if (!options.retarget.up_axis)
      if (auto up = parse_axis(stream->axis_upwards())) options.retarget.up_axis = *up;
    options.stored_align_frame.reset();
    if (!options.retarget.align_frame) options.retarget.align_frame = 0;
    std::fprintf(stderr, "live: %s, %zu markers at %.6g Hz\n", stream->source().c_str(), stream->marker_count(), stream->rate());
    const std::string name = stream->source();
    source = std::make_unique<ClipSource>(rig, std::move(stream), name, options);
  } else {
    if (request.clip.empty()) throw InputError("CLIP", "", "give a clip file (.c3d, .bvh) or --live HOST[:PORT]");
    source = std::make_unique<ClipSource>(rig, request.clip, options);
  }
  if (request.print_warnings)
    for (const auto& w : source->warnings()) std::fprintf(stderr, "boneless: warning: %s\n", w.c_str());
  return source;
}

namespace {

// Real-time window playback: lock the process's pages and have every later mapping populated
// when it is made (mlockall MCL_FUTURE). lavapipe's submission thread grows its malloc arena by
// about 17 MB at some random frame after start (measured with perf: ~4300 page faults in 50 ms,
// in its JIT vertex code and sysmalloc); in this VM each fault costs 10-20 us, so that frame took
// 60-120 ms and, landing after the warm-up, dropped 2-4 frames. Populated at mapping time the
// same growth costs a few ms (faults per run 37K -> 10K, first frame 160-220 -> 110-150 ms).
// Only where a memory-lock limit cannot make later allocations fail: no limit, or root (which
// normally holds CAP_IPC_LOCK; without it mlockall fails at once and nothing changes).
void lock_pages_for_real_time() {
  rlimit limit{};
  if (getrlimit(RLIMIT_MEMLOCK, &limit) != 0) return;
  if (limit.rlim_cur != RLIM_INFINITY && geteuid() != 0) return;
  mlockall(MCL_CURRENT | MCL_FUTURE);  // best effort: on failure nothing is locked
}

}  // namespace

PlaybackResult run_playback(const PlaybackRequest& request, ClipSource& source) {
  const solver::Rig& rig = source.rig();
  // lavapipe allocates and frees multi-megabyte blocks every frame (vertex and binning storage);
  // with glibc's default dynamic thresholds those often go back to the kernel and come back as
  // fresh zeroed pages, one page fault per 4 KiB: on 2 cores some runs spent 2 s of 6 in the
  // kernel and dropped to 6 fps. Fixed thresholds keep the memory in the process (measured:
  // 50K character, 1280x720, 28 fps in every run instead of 6-28).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  if (request.target == runtime::RenderTarget::kWindow && request.real_time) lock_pages_for_real_time();

  runtime::RendererOptions ro;
  ro.vsync = request.vsync;
  ro.present = request.present;
  ro.wireframe = request.wireframe;
  ro.title = "boneless - " + (request.live.empty() ? request.clip.filename().string() : "live " + request.live);
  auto renderer = runtime::Renderer::create(request.target, request.width, request.height, ro);
  // A texture embedded in the source glTF/GLB travels inside the rig (its encoded bytes) and is
  // decoded from there; an external texture path is resolved relative to the rig's folder (so
  // it is found only when the texture file sits beside the rig as it sat beside the mesh).
  runtime::RgbaImage texture;
  try {
    texture = runtime::load_base_color_texture(rig.mesh, request.rig);
  } catch (const InputError& e) {
    std::fprintf(stderr, "boneless: warning: drawing without texture: %s\n", e.what());
  }
  renderer->set_mesh(rig.mesh.vertex_count(), rig.mesh.triangles,
                     texture.empty() ? std::span<const Vec2f>() : std::span<const Vec2f>(rig.mesh.uvs), texture);

  renderer->set_ground_height(source.ground_height());
  runtime::PlayerOptions po;
  po.real_time = request.real_time;
  po.loop = request.loop;
  po.speed = request.speed;
  po.follow = request.follow;
  po.overlay = request.overlay;
  po.on_frame = request.on_frame;
  po.on_progress = request.on_progress;
  runtime::Player player(*renderer, source, po);
  PlaybackResult result;
  result.summary = player.run();
  result.frames = player.stats().size();
  result.rate = source.frame_rate();
  for (const DecodeRecord& r : source.records()) result.fell_back += r.fell_back ? 1 : 0;
  std::fprintf(stderr, "%s", runtime::format_summary(result.summary).c_str());
  if (result.fell_back)
    std::fprintf(stderr, "boneless: warning: %zu frame(s) kept the last good pose (the solve failed)\n", result.fell_back);
  if (const mocap::LiveMarkerStream* live = source.live()) {
    const mocap::LiveStats s = live->stats();
    std::vector<double> latency;
    for (const DecodeRecord& r : source.records())
      if (r.packet_to_frame_ms >= 0) latency.push_back(r.packet_to_frame_ms);
    std::sort(latency.begin(), latency.end());
    std::fprintf(stderr, "live: %llu frames received, %llu played, %llu dropped (newer ones arrived first), %llu reconnects; "
                 "packet to decoded frame: median %.1f ms, max %.1f ms\n",
                 (unsigned long long)s.received, (unsigned long long)s.delivered, (unsigned long long)s.dropped,
                 (unsigned long long)s.reconnects, latency.empty() ? 0.0 : latency[latency.size() / 2],
                 latency.empty() ? 0.0 : latency.back());
  }
  if (!request.stats_json.empty())
    runtime::write_stats_json(request.stats_json, player.stats(), result.summary, source.warnings());
  return result;
}

}  // namespace boneless::pipeline
