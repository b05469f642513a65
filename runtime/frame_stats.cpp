// Playback statistics summary and JSON output (see frame_stats.h).
#include "runtime/frame_stats.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

#include "core/atomic_file.h"

namespace boneless::runtime {
namespace {

StatSummary summarize_field(const std::vector<FrameStats>& frames, std::size_t warmup, double FrameStats::*field) {
  std::vector<double> v;
  for (std::size_t i = std::min(warmup, frames.size()); i < frames.size(); ++i) v.push_back(frames[i].*field);
  StatSummary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  s.median = v[v.size() / 2];
  s.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * v.size()))];
  s.max = v.back();
  return s;
}

nlohmann::json to_json(const StatSummary& s) {
  return {{"mean", s.mean}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

}  // namespace

PlaybackSummary summarize(const std::vector<FrameStats>& frames, double wall_s, std::size_t warmup) {
  PlaybackSummary s;
  s.frames = frames.size();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::size_t d = frames[i].dropped + (frames[i].late ? 1 : 0);
    s.dropped += d;
    s.late += frames[i].late ? 1 : 0;
    if (i >= warmup) s.dropped_after_warmup += d;
  }
  s.wall_s = wall_s;
  s.fps = wall_s > 0 ? frames.size() / wall_s : 0;
  s.source_ms = summarize_field(frames, warmup, &FrameStats::source_ms);
  s.wait_ms = summarize_field(frames, warmup, &FrameStats::wait_ms);
  s.normals_ms = summarize_field(frames, warmup, &FrameStats::normals_ms);
  s.render_ms = summarize_field(frames, warmup, &FrameStats::render_ms);
  s.output_ms = summarize_field(frames, warmup, &FrameStats::output_ms);
  s.total_ms = summarize_field(frames, warmup, &FrameStats::total_ms);
  return s;
}

std::string format_summary(const PlaybackSummary& s) {
  char buf[1024];
  auto line = [](const char* name, const StatSummary& v) {
    char l[160];
    std::snprintf(l, sizeof l, "  %-8s mean %7.2f  median %7.2f  p95 %7.2f  max %7.2f ms\n", name, v.mean, v.median,
                  v.p95, v.max);
    return std::string(l);
  };
  std::snprintf(buf, sizeof buf, "%zu frames in %.2f s (%.1f fps), %zu dropped (%zu of them shown late), %zu after warm-up\n",
                s.frames, s.wall_s, s.fps, s.dropped, s.late, s.dropped_after_warmup);
  return buf + line("source", s.source_ms) + line("wait", s.wait_ms) + line("normals", s.normals_ms) +
         line("render", s.render_ms) + line("output", s.output_ms) + line("total", s.total_ms);
}

void write_stats_json(const std::filesystem::path& path, const std::vector<FrameStats>& frames,
                      const PlaybackSummary& summary, const std::vector<std::string>& warnings) {
  nlohmann::json j;
  j["summary"] = {{"frames", summary.frames},       {"dropped", summary.dropped},
                  {"late", summary.late},           {"dropped_after_warmup", summary.dropped_after_warmup},
                  {"wall_s", summary.wall_s},       {"fps", summary.fps},
                  {"source_ms", to_json(summary.source_ms)}, {"wait_ms", to_json(summary.wait_ms)},
                  {"normals_ms", to_json(summary.normals_ms)}, {"render_ms", to_json(summary.render_ms)},
                  {"output_ms", to_json(summary.output_ms)}, {"total_ms", to_json(summary.total_ms)}};
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : frames) {
    nlohmann::json e = {{"frame", f.frame},         {"source_ms", f.source_ms}, {"wait_ms", f.wait_ms},
                        {"normals_ms", f.normals_ms}, {"render_ms", f.render_ms}, {"output_ms", f.output_ms},
                        {"present_wait_ms", f.present_wait_ms}, {"total_ms", f.total_ms},
                        {"dropped", f.dropped},       {"late", f.late}};
    nlohmann::json src = nlohmann::json::object();
    for (const auto& [name, ms] : f.source_timings) src[name] = ms;
    e["source"] = src;
    list.push_back(std::move(e));
  }
  j["warnings"] = warnings;
  j["frames"] = std::move(list);
  write_file_atomically(path, j.dump(1) + "\n");
}

}  // namespace boneless::runtime
