// Frame-time benchmarks of a user's own rig and clip (`boneless bench`, issue 24): the clip's
// frames are retargeted once, then decoded by the rig's decoder for each thread count (after a
// warm-up, `repeat` times), each frame timed with the decoder's own per-stage split, and judged
// for shape (folds, edge stretch and squash, mean edge and dihedral change against the rest
// mesh). A baseline (eval's own ARAP with the same time per frame, or the linear Laplacian) runs
// on the same frames and targets. The machine (CPU, cores, load at start and end) goes with the
// figures. The report's JSON and plot are in pipeline/bench_report.h.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace boneless::pipeline {

struct BenchOptions {
  std::filesystem::path rig, clip;
  std::string frames;                 // "A:B" (0-based, B exclusive) or "" for the whole clip
  std::vector<unsigned> threads{1};   // decoder thread counts, each >= 1, distinct
  int repeat = 1;                     // timed passes per configuration (>= 1)
  int warmup = 10;                    // frames decoded (untimed) before each configuration's passes
  std::string baseline;               // "", "arap" (eval/arap_baseline.h) or "laplacian"
  bool render = false;                // also time an offscreen render of each decoded frame
  std::uint32_t width = 1280, height = 720;  // render size
  // Clip options as `play` takes them (see pipeline/playback.h).
  std::optional<double> bvh_scale;
  std::string up_axis;
  std::optional<std::int64_t> align_frame;
  // A C3D clip's skin markers carried to the character's proportions (mocap::RetargetOptions::
  // transfer_motion), as the player does them; BVH joints never.
  bool transfer_motion = true;
  // Called with the fraction of the whole job done (0..1), from the calling thread.
  std::function<void(double)> progress;
};

// Milliseconds of one frame's decode, split as solver::FrameReport reports it; `other` is the
// part of the total no stage claims (total - the stages, clamped at 0).
struct StageMs {
  double place = 0, coarse = 0, optimise = 0, fine = 0, energy = 0, other = 0, total = 0;
};

// Order and names of the stages in the report and the plot.
inline constexpr const char* kStageNames[] = {"place", "coarse", "optimise", "fine", "energy", "other"};
inline constexpr int kStageCount = 6;
double stage_value(const StageMs& s, int stage);  // stage in [0, kStageCount)

struct BenchFrame {
  std::int64_t clip_frame = 0;
  StageMs ms;                    // median over the repeats (each stage and the total separately)
  double render_ms = -1;         // offscreen draw, -1 when not rendered
  double cpu_ms = 0;             // process CPU time (every thread) of the decode, median over the repeats
  std::uint32_t markers_invalid = 0;  // rig markers without a valid target this frame
  std::size_t folds = 0;         // triangles inverted (eval/fold_count.h), file mesh
  double stretch = 1, squash = 1;    // eval::edge_stretch, welded mesh
  double edge_change = 0;        // mean |l - l0| / l0 over the welded edges
  double dihedral_change = 0;    // mean |theta - theta0| over interior welded edges, radians
  int iterations = 0;            // the method's iterations this frame
  bool fell_back = false;        // the decoder kept its last good pose
};

struct Summary {
  double median = 0, p95 = 0, p99 = 0, max = 0, mean = 0;
};
// Nearest-rank percentiles of `values` (empty: all 0).
Summary summarise(std::vector<double> values);

struct BenchConfig {
  std::string method;            // "boneless", "arap" or "laplacian"
  unsigned threads = 1;
  std::vector<BenchFrame> frames;
  Summary decode_ms;             // of frames[].ms.total
  Summary render_ms;             // of frames[].render_ms (all 0 without --render)
  Summary cpu_ms;                // of frames[].cpu_ms: steadier than wall time on a loaded machine
  StageMs stage_mean_ms;         // mean per stage over the frames
  std::vector<double> repeat_median_ms;  // median decode time of each timed pass
  double setup_ms = 0;           // building the decoder / factoring the baseline
  double rss_mb = 0;             // resident memory after the configuration ran
  std::size_t max_folds = 0, frames_with_folds = 0;
  double mean_folds = 0, max_stretch = 1, max_squash = 1, mean_edge_change = 0, mean_dihedral_change = 0;
  std::size_t frames_fell_back = 0;
};

struct MachineInfo {
  std::string cpu_model;
  unsigned cores = 0;            // std::thread::hardware_concurrency
  double load_start[3] = {0, 0, 0}, load_end[3] = {0, 0, 0};  // getloadavg: 1, 5, 15 minutes
  std::string vulkan_device;     // with --render, else ""
  std::string date_utc;          // ISO 8601, at the start
  double peak_rss_mb = 0;        // VmHWM at the end
};

struct BenchReport {
  int version = 1;               // kBenchReportVersion when written by run_bench
  std::string rig, clip;
  std::size_t vertices = 0, welded_vertices = 0, triangles = 0, markers = 0, matched_markers = 0;
  std::int64_t first_frame = 0, end_frame = 0;  // clip frames benchmarked, end exclusive
  double clip_rate = 0;
  int warmup = 0, repeat = 1;
  std::string decoder_energy;    // "arap" or "mean-value": the decoder's default energy
  bool motion_transfer = false;  // the retargeter carried the markers to the character's proportions
  double soft_misfit = 0;        // the decoder's soft markers (fraction of the diagonal; 0: all held), as play sets it
  std::string baseline;          // "", "arap" or "laplacian"
  std::string baseline_impl;     // which implementation, in words (e.g. eval's own ARAP, not CGAL)
  std::string baseline_budget;   // how the baseline's time per frame was set
  bool render = false;
  std::uint32_t width = 0, height = 0;
  MachineInfo machine;
  std::vector<BenchConfig> configs;  // boneless per thread count (given order), then the baseline
  // Thread scaling of the boneless median: configs' threads against the first's, from this run.
  struct Scaling {
    unsigned threads = 1;
    double median_ms = 0, speedup = 1, efficiency = 1;  // speedup = first median / this median
  };
  std::vector<Scaling> scaling;
  std::vector<std::string> warnings;
};

inline constexpr int kBenchReportVersion = 1;

// Runs the benchmark. Throws InputError for a bad rig, clip, frame range, thread list (empty, 0,
// repeated, over 256), repeat < 1, warm-up < 0 or an unknown baseline, before any decode; throws
// std::runtime_error when --render finds no Vulkan device.
BenchReport run_bench(const BenchOptions& options);

// Parses "1,2,4" (each 1..256, distinct). Throws InputError naming `--threads` otherwise.
std::vector<unsigned> parse_thread_list(const std::string& text);

// The machine as far as it can be read without a renderer (CPU model from /proc/cpuinfo, cores,
// load average now, date). vulkan_device and load_end stay empty.
MachineInfo read_machine();

// Resident set size of this process now (VmRSS), MB; 0 where /proc cannot be read.
double resident_mb();

}  // namespace boneless::pipeline
