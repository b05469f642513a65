// Per-frame playback statistics: what the player measured for each frame shown, a summary
// (means, medians, 95th percentiles, dropped frames, frame rate) and a JSON dump.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace boneless::runtime {

struct FrameStats {
  std::size_t frame = 0;     // clip frame index shown
  double source_ms = 0;      // FrameSource::produce on the worker (stream + decode ...)
  double wait_ms = 0;        // main thread waiting for the worker (decode not hidden by render)
  double normals_ms = 0;     // upload + normals in Renderer::draw
  double render_ms = 0;      // the rest of Renderer::draw (GPU wait, record, submit, present),
                             // without present_wait_ms
  double present_wait_ms = 0;  // real time: the finished frame held back until its due time
  double output_ms = 0;      // read-back + on_frame callback (render to file)
  double total_ms = 0;       // wall time since the previous frame was shown
  // Real time: when the frame was due and when it was shown (draw returned), both after the
  // schedule's start (the last warm-up frame, or the last seek/loop). Never shown_ms < due_ms.
  double due_ms = 0, shown_ms = 0;
  std::size_t dropped = 0;   // clip frames skipped just before this one (real-time catch-up)
  bool late = false;         // real time: drawn after its display slot ended (the time the next
                             // frame was due), so the previous frame stayed up one period more;
                             // counts as a dropped frame
  std::vector<std::pair<std::string, double>> source_timings;  // the source's own breakdown
};

struct StatSummary {
  double mean = 0, median = 0, p95 = 0, max = 0;
};

struct PlaybackSummary {
  std::size_t frames = 0;
  std::size_t dropped = 0;         // frames skipped + frames shown late, over all frames
  std::size_t late = 0;            // of those, frames shown late
  std::size_t dropped_after_warmup = 0;  // dropped, not counting the warm-up frames
  double wall_s = 0, fps = 0;
  StatSummary source_ms, wait_ms, normals_ms, render_ms, output_ms, total_ms;
};

// Summary over `frames`, skipping the first `warmup` frames for the timing statistics and
// dropped_after_warmup (all frames count for `frames`, `dropped` and `late`). wall_s is supplied by the caller.
PlaybackSummary summarize(const std::vector<FrameStats>& frames, double wall_s, std::size_t warmup = 0);

// Several lines of text for the terminal at exit.
std::string format_summary(const PlaybackSummary& summary);

// {"summary": {...}, "warnings": [...], "frames": [{"frame":..,"source_ms":..,...,"source":{"decode":..}}, ...]}
// through core/atomic_file.h; `warnings` are the source's (e.g. a truncated clip), one string each.
// Throws InputError naming the path on failure.
void write_stats_json(const std::filesystem::path& path, const std::vector<FrameStats>& frames,
                      const PlaybackSummary& summary, const std::vector<std::string>& warnings = {});

}  // namespace boneless::runtime
