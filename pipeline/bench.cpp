// `boneless bench` (issue 24): the per-frame decoder of dissertation chapter 6 ("vertex split and
// optimization") timed on a user's rig and clip, with the decoder's own stage split (place,
// coarse replay, optimisation level, fine replay, energy), against a baseline on the same
// targets: Sorkine & Alexa's ARAP (eval/arap_baseline.h, our own; CGAL stays in benchmarks/)
// given the same wall time per frame, or the linear Laplacian of Table 6.3 (solver/laplacian_baseline.h).
#include "pipeline/bench.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "core/axis.h"
#include "core/error.h"
#include "core/text_reader.h"
#include "eval/accuracy.h"
#include "eval/arap_baseline.h"
#include "eval/fold_count.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/retarget.h"
#include "pipeline/clip_source.h"
#include "runtime/renderer.h"
#include "solver/decoder.h"
#include "solver/laplacian_baseline.h"
#include "solver/rig_file.h"

namespace boneless::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// CPU time of the whole process (all its threads), ms.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

// The stream label that names a rig marker: exact, else after a "Subject:" prefix, else
// case-insensitive (the rule ClipSource binds by, so bench decodes what `play` shows).
std::string after_prefix(const std::string& label) {
  auto colon = label.rfind(':');
  return colon == std::string::npos ? label : label.substr(colon + 1);
}
int find_label(const std::vector<std::string>& labels, const std::string& marker) {
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == marker) return int(i);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (after_prefix(labels[i]) == marker) return int(i);
  const std::string m = detail::to_lower(marker);
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (detail::to_lower(after_prefix(labels[i])) == m) return int(i);
  return -1;
}

// The clip retargeted once: per benchmarked frame, one target and valid flag per rig marker.
struct Targets {
  std::vector<std::int64_t> clip_frames;
  std::vector<std::vector<Vec3f>> targets;
  std::vector<std::vector<std::uint8_t>> valid;
  std::size_t matched = 0;
  bool motion_transfer = false;
  double soft_misfit = 0;  // what the player's ClipSource sets on the decoder for this clip
  double rate = 0;
  BoundingBox box;
  std::vector<std::string> warnings;
};

Targets retarget_clip(const solver::Rig& rig, const BenchOptions& options) {
  auto stream = mocap::open_marker_stream(options.clip);
  ClipSourceOptions range;
  parse_frame_range(options.frames, range);
  mocap::RetargetOptions ro;
  if (options.bvh_scale) {
    if (!(*options.bvh_scale > 0)) throw InputError("--scale", "", "must be positive");
    ro.unit_scale = *options.bvh_scale;
  }
  if (!options.up_axis.empty()) {
    auto axis = parse_axis(options.up_axis);
    if (!axis) throw InputError("--up", "", "expected x, y, z with an optional sign, got '" + options.up_axis + "'");
    ro.up_axis = *axis;
  }
  Targets t;
  const std::int64_t n = stream->frame_count();
  ro.align_frame = options.align_frame;
  if (!ro.align_frame && rig.align_frame) {
    if (*rig.align_frame < n)
      ro.align_frame = rig.align_frame;
    else
      t.warnings.push_back("the rig's alignment frame is outside the clip: aligned on the clip's own frame");
  }
  if (ro.align_frame && (*ro.align_frame < 0 || *ro.align_frame >= n))
    throw InputError("--align-frame", "", "frame " + std::to_string(*ro.align_frame) + " is outside " +
                                              options.clip.string() + " (" + std::to_string(n) + " frames)");
  const auto& labels = stream->labels();
  std::vector<mocap::MarkerAnchor> anchors;
  std::vector<int> binding_of(rig.marker_count(), -1);
  for (std::size_t k = 0; k < rig.marker_count(); ++k) {
    const int label = find_label(labels, rig.markers[k].name);
    if (label < 0) continue;
    binding_of[k] = int(anchors.size());
    anchors.push_back({labels[label], rig.mesh.positions[rig.markers[k].file_vertex]});
  }
  t.matched = anchors.size();
  if (anchors.size() < 3)
    throw InputError(options.clip.string(), "",
                     "only " + std::to_string(anchors.size()) + " of the rig's " + std::to_string(rig.marker_count()) +
                         " markers are labels of this clip (at least 3 are needed)");
  if (anchors.size() < rig.marker_count())
    t.warnings.push_back(std::to_string(rig.marker_count() - anchors.size()) +
                         " rig markers are not in the clip (solved as free vertices, counted invalid)");
  if (auto* bvh = dynamic_cast<mocap::BvhMarkerStream*>(stream.get())) {
    ro.align_keep = 0.6;
    anchors = mocap::bind_to_skin(*bvh, std::move(anchors), ro);
  } else {
    ro.transfer_motion = options.transfer_motion;
    // With the transfer the player lets a marker the body still cannot reach give way (ClipSource).
    if (options.transfer_motion) t.soft_misfit = ClipSourceOptions{}.capture_soft_misfit;
  }
  mocap::Retargeter retargeter(*stream, std::move(anchors), ro);
  t.motion_transfer = retargeter.motion_transfer() != nullptr;
  for (const auto& w : retargeter.warnings()) t.warnings.push_back(w);
  const std::int64_t first = std::min<std::int64_t>(range.first_frame, n);
  const std::int64_t end = range.end_frame < 0 ? n : std::min<std::int64_t>(range.end_frame, n);
  if (end <= first)
    throw InputError("--frames", "", "the range holds no frame of " + options.clip.string() + " (" + std::to_string(n) + " frames)");
  t.rate = stream->rate();
  mocap::RetargetFrame frame;
  for (std::int64_t f = first; f < end; ++f) {
    retargeter.read(f, frame);
    std::vector<Vec3f> targets(rig.marker_count(), Vec3f::Zero());
    std::vector<std::uint8_t> valid(rig.marker_count(), 0);
    for (std::size_t k = 0; k < rig.marker_count(); ++k) {
      const int b = binding_of[k];
      if (b < 0) continue;
      targets[k] = frame.targets[b];
      valid[k] = frame.valid[b] && targets[k].allFinite();
      if (valid[k]) t.box.extend(targets[k]);
    }
    t.clip_frames.push_back(f);
    t.targets.push_back(std::move(targets));
    t.valid.push_back(std::move(valid));
  }
  return t;
}

// Mean relative edge-length change and mean dihedral-angle change against the rest mesh (the
// neutral shape metrics of benchmarks/arap_comparison_benchmark.cpp), on the welded mesh.
class ShapeChange {
 public:
  ShapeChange(std::span<const Vec3d> rest, std::span<const Tri> tris) : tris_(tris.begin(), tris.end()) {
    std::unordered_map<std::uint64_t, std::uint32_t> first;
    first.reserve(tris_.size() * 2);
    for (std::uint32_t f = 0; f < tris_.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = std::min(tris_[f][k], tris_[f][(k + 1) % 3]), b = std::max(tris_[f][k], tris_[f][(k + 1) % 3]);
        auto [it, inserted] = first.try_emplace(std::uint64_t(a) << 32 | b, f);
        if (inserted)
          edges_.push_back({a, b});
        else if (it->second != kInvalidIndex)
          pairs_.push_back({it->second, f}), it->second = kInvalidIndex;  // a third face pairs with none
      }
    measure(rest, lengths0_, angles0_);
  }
  void score(std::span<const Vec3d> p, double& edge, double& dihedral) const {
    std::vector<double> l, a;
    measure(p, l, a);
    edge = 0, dihedral = 0;
    for (std::size_t e = 0; e < l.size(); ++e) edge += std::abs(l[e] - lengths0_[e]) / std::max(1e-12, lengths0_[e]);
    for (std::size_t d = 0; d < a.size(); ++d) dihedral += std::abs(a[d] - angles0_[d]);
    edge /= double(std::max<std::size_t>(1, l.size()));
    dihedral /= double(std::max<std::size_t>(1, a.size()));
  }

 private:
  void measure(std::span<const Vec3d> p, std::vector<double>& lengths, std::vector<double>& angles) const {
    lengths.resize(edges_.size());
    for (std::size_t e = 0; e < edges_.size(); ++e) lengths[e] = (p[edges_[e].first] - p[edges_[e].second]).norm();
    angles.resize(pairs_.size());
    auto normal = [&](std::uint32_t f) {
      const Tri& t = tris_[f];
      return Vec3d((p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]));
    };
    for (std::size_t d = 0; d < pairs_.size(); ++d) {
      const Vec3d n = normal(pairs_[d].first), m = normal(pairs_[d].second);
      angles[d] = std::atan2(n.cross(m).norm(), n.dot(m));
    }
  }
  std::vector<Tri> tris_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges_, pairs_;
  std::vector<double> lengths0_, angles0_;
};

// Shape of one pose (welded positions), filled into `frame`.
struct Judge {
  const solver::Rig& rig;
  eval::FoldCounter folds;
  ShapeChange change;
  std::vector<Vec3f> file_pose;
  Judge(const solver::Rig& r)
      : rig(r), folds(r.mesh.positions, r.mesh.triangles), change(r.welded_positions, r.welded_triangles) {}
  void judge(std::span<const Vec3d> welded, BenchFrame& frame) {
    file_pose.resize(rig.file_to_welded.size());
    for (std::size_t i = 0; i < file_pose.size(); ++i) file_pose[i] = welded[rig.file_to_welded[i]].cast<float>();
    frame.folds = folds.inverted(file_pose).size();
    const eval::EdgeStretch es = eval::edge_stretch(rig.welded_positions, welded, rig.welded_triangles);
    frame.stretch = es.stretch;
    frame.squash = es.squash;
    change.score(welded, frame.edge_change, frame.dihedral_change);
  }
};

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One method's per-frame solve: returns welded positions and fills ms (total and stages) and
// iterations. `index` is the frame's index in Targets.
using Solve = std::function<std::span<const Vec3d>(std::size_t index, BenchFrame& frame)>;

void finish_config(BenchConfig& c) {
  std::vector<double> total, render, cpu;
  for (const BenchFrame& f : c.frames) {
    total.push_back(f.ms.total);
    cpu.push_back(f.cpu_ms);
    if (f.render_ms >= 0) render.push_back(f.render_ms);
    for (int s = 0; s < kStageCount; ++s) {
      double* slot[] = {&c.stage_mean_ms.place, &c.stage_mean_ms.coarse, &c.stage_mean_ms.optimise,
                        &c.stage_mean_ms.fine, &c.stage_mean_ms.energy, &c.stage_mean_ms.other};
      *slot[s] += stage_value(f.ms, s);
    }
    c.stage_mean_ms.total += f.ms.total;
    c.max_folds = std::max(c.max_folds, f.folds);
    c.frames_with_folds += f.folds ? 1 : 0;
    c.mean_folds += double(f.folds);
    c.max_stretch = std::max(c.max_stretch, f.stretch);
    c.max_squash = std::max(c.max_squash, f.squash);
    c.mean_edge_change += f.edge_change;
    c.mean_dihedral_change += f.dihedral_change;
    c.frames_fell_back += f.fell_back ? 1 : 0;
  }
  const double n = double(std::max<std::size_t>(1, c.frames.size()));
  for (double* v : {&c.stage_mean_ms.place, &c.stage_mean_ms.coarse, &c.stage_mean_ms.optimise, &c.stage_mean_ms.fine,
                    &c.stage_mean_ms.energy, &c.stage_mean_ms.other, &c.stage_mean_ms.total, &c.mean_folds,
                    &c.mean_edge_change, &c.mean_dihedral_change})
    *v /= n;
  c.decode_ms = summarise(total);
  c.render_ms = summarise(render);
  c.cpu_ms = summarise(cpu);
}

std::string now_utc() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double proc_status_mb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return std::strtod(line.c_str() + k.size(), nullptr) / 1024.0;  // kB
  return 0;
}

}  // namespace

double stage_value(const StageMs& s, int stage) {
  switch (stage) {
    case 0: return s.place;
    case 1: return s.coarse;
    case 2: return s.optimise;
    case 3: return s.fine;
    case 4: return s.energy;
    default: return s.other;
  }
}

Summary summarise(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double p) { return v[std::min(v.size() - 1, std::size_t(std::max(1.0, std::ceil(p * double(v.size())))) - 1)]; };
  s.median = median_of(v);
  s.p95 = rank(0.95);
  s.p99 = rank(0.99);
  s.max = v.back();
  for (double x : v) s.mean += x;
  s.mean /= double(v.size());
  return s;
}

std::vector<unsigned> parse_thread_list(const std::string& text) {
  std::vector<unsigned> out;
  auto bad = [&] { return InputError("--threads", "", "expected a list like 1,2,4 (each 1 to 256, distinct), got '" + text + "'"); };
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    unsigned v = 0;
    auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || p != item.data() + item.size() || v < 1 || v > 256) throw bad();
    if (std::find(out.begin(), out.end(), v) != out.end()) throw bad();
    out.push_back(v);
  }
  if (out.empty() || text.back() == ',') throw bad();
  return out;
}

double resident_mb() { return proc_status_mb("VmRSS"); }

MachineInfo read_machine() {
  MachineInfo m;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) m.cpu_model = line.substr(line.find_first_not_of(" \t", colon + 1));
      break;
    }
  m.cores = std::thread::hardware_concurrency();
  if (getloadavg(m.load_start, 3) != 3) m.load_start[0] = m.load_start[1] = m.load_start[2] = -1;
  m.date_utc = now_utc();
  return m;
}

BenchReport run_bench(const BenchOptions& o) {
  // Every check before the first decode.
  if (o.threads.empty()) throw InputError("--threads", "", "no thread count given");
  for (std::size_t i = 0; i < o.threads.size(); ++i) {
    if (o.threads[i] < 1 || o.threads[i] > 256) throw InputError("--threads", "", "each thread count must be 1 to 256");
    if (std::find(o.threads.begin(), o.threads.begin() + i, o.threads[i]) != o.threads.begin() + i)
      throw InputError("--threads", "", "thread count " + std::to_string(o.threads[i]) + " given twice");
  }
  if (o.repeat < 1 || o.repeat > 1000) throw InputError("--repeat", "", "must be 1 to 1000");
  if (o.warmup < 0) throw InputError("--warmup", "", "must be 0 or more");
  if (!o.baseline.empty() && o.baseline != "arap" && o.baseline != "laplacian")
    throw InputError("--baseline", "", "expected arap or laplacian, got '" + o.baseline + "'");
  if (o.render && (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192))
    throw InputError("--size", "", "render size must be 16 to 8192 on each side");

  BenchReport r;
  r.version = kBenchReportVersion;
  r.machine = read_machine();
  auto rig = std::make_shared<const solver::Rig>(solver::load_rig(o.rig));
  const Targets t = retarget_clip(*rig, o);
  r.rig = o.rig.string();
  r.clip = o.clip.string();
  r.vertices = rig->mesh.vertex_count();
  r.welded_vertices = rig->welded_positions.size();
  r.triangles = rig->mesh.triangle_count();
  r.markers = rig->marker_count();
  r.matched_markers = t.matched;
  r.first_frame = t.clip_frames.front();
  r.end_frame = t.clip_frames.back() + 1;
  r.clip_rate = t.rate;
  r.warmup = o.warmup;
  r.repeat = o.repeat;
  r.motion_transfer = t.motion_transfer;
  r.soft_misfit = t.soft_misfit;
  r.decoder_energy = solver::DecoderSettings{}.energy == solver::ShapeEnergy::kArap ? "arap" : "mean-value";
  r.baseline = o.baseline;
  r.render = o.render;
  r.width = o.render ? o.width : 0;
  r.height = o.render ? o.height : 0;
  r.warnings = t.warnings;

  std::unique_ptr<runtime::Renderer> renderer;
  runtime::Camera camera;
  if (o.render) {
    runtime::RendererOptions ro;
    ro.readback = false;
    renderer = runtime::Renderer::create(runtime::RenderTarget::kOffscreen, o.width, o.height, ro);
    renderer->set_mesh(rig->mesh.vertex_count(), rig->mesh.triangles, {}, runtime::RgbaImage{});
    BoundingBox box = t.box.empty() ? bounding_box(rig->mesh.positions) : t.box;
    const Vec3f pad = Vec3f::Constant(0.05f * float(rig->diagonal));
    box.min -= pad;
    box.max += pad;
    camera = runtime::Camera::framing(box);
    r.machine.vulkan_device = renderer->device_name();
  }

  const std::size_t n = t.clip_frames.size();
  const std::size_t warm = std::min<std::size_t>(std::size_t(o.warmup), n);
  const std::size_t configs = o.threads.size() + (o.baseline.empty() ? 0 : 1);
  const double work = double(configs) * double(warm + std::size_t(o.repeat) * n);
  double done = 0;
  auto tick = [&] {
    done += 1;
    if (o.progress) o.progress(std::min(1.0, done / work));
  };
  Judge judge(*rig);
  std::vector<Vec3f> markers_shown;

  // Runs one configuration: warm-up, `repeat` timed passes (per-frame stage medians), the shape
  // judged and the render timed on the first pass.
  auto run_config = [&](BenchConfig& c, const Solve& solve, const std::function<void()>& reset) {
    std::vector<std::vector<StageMs>> passes(n);
    std::vector<std::vector<double>> cpu(n);
    c.frames.resize(n);
    for (std::size_t i = 0; i < warm; ++i) {
      BenchFrame scratch;
      solve(i, scratch);
      tick();
    }
    for (int pass = 0; pass < o.repeat; ++pass) {
      reset();
      std::vector<double> pass_ms;
      for (std::size_t i = 0; i < n; ++i) {
        BenchFrame& f = c.frames[i];
        BenchFrame timed;
        const double cpu0 = process_cpu_ms();
        const std::span<const Vec3d> welded = solve(i, timed);
        cpu[i].push_back(process_cpu_ms() - cpu0);
        timed.ms.other = std::max(0.0, timed.ms.total - (timed.ms.place + timed.ms.coarse + timed.ms.optimise +
                                                        timed.ms.fine + timed.ms.energy));
        passes[i].push_back(timed.ms);
        pass_ms.push_back(timed.ms.total);
        if (pass == 0) {
          f.clip_frame = t.clip_frames[i];
          f.iterations = timed.iterations;
          f.fell_back = timed.fell_back;
          f.markers_invalid = std::uint32_t(std::count(t.valid[i].begin(), t.valid[i].end(), std::uint8_t(0)));
          judge.judge(welded, f);
          if (renderer) {
            markers_shown.clear();
            for (std::size_t k = 0; k < t.valid[i].size(); ++k)
              if (t.valid[i][k]) markers_shown.push_back(t.targets[i][k]);
            const auto t0 = Clock::now();
            renderer->draw(judge.file_pose, markers_shown, camera);
            renderer->finish();
            f.render_ms = ms_since(t0);
          }
        }
        tick();
      }
      c.repeat_median_ms.push_back(median_of(pass_ms));
    }
    for (std::size_t i = 0; i < n; ++i) {
      auto stage = [&](double StageMs::*m) {
        std::vector<double> v;
        for (const StageMs& s : passes[i]) v.push_back(s.*m);
        return median_of(v);
      };
      StageMs& ms = c.frames[i].ms;
      ms.place = stage(&StageMs::place), ms.coarse = stage(&StageMs::coarse), ms.optimise = stage(&StageMs::optimise);
      ms.fine = stage(&StageMs::fine), ms.energy = stage(&StageMs::energy), ms.other = stage(&StageMs::other);
      ms.total = stage(&StageMs::total);
      c.frames[i].cpu_ms = median_of(cpu[i]);
    }
    c.rss_mb = resident_mb();
    finish_config(c);
  };

  for (unsigned threads : o.threads) {
    BenchConfig c;
    c.method = "boneless";
    c.threads = threads;
    solver::DecoderSettings ds;
    ds.threads = threads;
    const auto t0 = Clock::now();
    solver::Decoder decoder(rig, ds);
    if (t.soft_misfit > 0) decoder.set_soft_misfit(t.soft_misfit);
    c.setup_ms = ms_since(t0);
    Solve solve = [&](std::size_t i, BenchFrame& f) {
      const solver::FrameReport& rep = decoder.decode(t.targets[i], t.valid[i]);
      f.ms = {rep.ms_place, rep.ms_coarse, rep.ms_optimise, rep.ms_fine, rep.ms_energy, 0, rep.ms_total};
      f.iterations = rep.iterations;
      f.fell_back = rep.fell_back;
      return decoder.welded_positions();
    };
    run_config(c, solve, [&] { decoder.reset(); });
    r.configs.push_back(std::move(c));
  }

  if (o.baseline == "arap") {
    // The same wall time per frame as the first boneless configuration took on that frame.
    const BenchConfig& ref = r.configs.front();
    r.baseline_impl = "eval::ArapDeformer: Sorkine & Alexa 2007 ARAP written for boneless (eval/arap_baseline.h), "
                      "cotangent spokes, markers as hard handles, factored once, warm-started; not CGAL";
    r.baseline_budget = "per frame, local/global iterations while the next is expected to end within the wall time of "
                        "boneless at " + std::to_string(ref.threads) + " thread(s) on that frame (at least one)";
    // A handle cannot be freed per frame: an invalid marker keeps its last valid target (the
    // next valid one before its first).
    std::vector<std::vector<Vec3d>> held(n, std::vector<Vec3d>(rig->marker_count()));
    for (std::size_t k = 0; k < rig->marker_count(); ++k) {
      std::optional<Vec3d> last;
      for (std::size_t i = 0; i < n; ++i)
        if (t.valid[i][k]) {
          last = t.targets[i][k].cast<double>();
          break;
        }
      if (!last) last = rig->welded_positions[rig->hierarchy.markers[k]];
      for (std::size_t i = 0; i < n; ++i) {
        if (t.valid[i][k]) last = t.targets[i][k].cast<double>();
        held[i][k] = *last;
      }
    }
    BenchConfig c;
    c.method = "arap";
    c.threads = 1;
    const auto t0 = Clock::now();
    eval::ArapDeformer arap(rig->welded_positions, rig->welded_triangles, rig->hierarchy.markers);
    c.setup_ms = ms_since(t0);
    std::vector<Vec3d> pose;
    Solve solve = [&](std::size_t i, BenchFrame& f) {
      // Another iteration only while it is expected to end within the budget (its cost: the
      // mean of this frame's iterations so far), so the baseline does not overrun by one.
      const double budget = ref.frames[i].ms.total;
      const auto s0 = Clock::now();
      int it = 0;
      do {
        pose = arap.deform(held[i], 1, 0.0);
        ++it;
      } while (ms_since(s0) * double(it + 1) / double(it) <= budget);
      f.ms.total = f.ms.optimise = ms_since(s0);
      f.iterations = it;
      return std::span<const Vec3d>(pose);
    };
    run_config(c, solve, [&] { arap.reset(); });
    r.configs.push_back(std::move(c));
  } else if (o.baseline == "laplacian") {
    r.baseline_impl = "solver::laplacian_deform: linear Laplacian coordinates in the global frame with the same "
                      "hard markers (dissertation Table 6.3), one sparse factorisation per frame";
    r.baseline_budget = "one linear solve per frame (no time budget)";
    BenchConfig c;
    c.method = "laplacian";
    c.threads = 1;
    std::vector<Vec3d> pose;
    Solve solve = [&](std::size_t i, BenchFrame& f) {
      const auto s0 = Clock::now();
      try {
        pose = solver::laplacian_deform(*rig, t.targets[i], t.valid[i]);
      } catch (const InputError&) {  // no usable marker this frame: keep the last pose
        if (pose.empty()) pose = rig->welded_positions;
        f.fell_back = true;
      }
      f.ms.total = f.ms.optimise = ms_since(s0);
      f.iterations = 1;
      return std::span<const Vec3d>(pose);
    };
    run_config(c, solve, [] {});
    r.configs.push_back(std::move(c));
  }

  const BenchConfig& first = r.configs.front();
  for (const BenchConfig& c : r.configs) {
    if (c.method != "boneless") continue;
    BenchReport::Scaling s;
    s.threads = c.threads;
    s.median_ms = c.decode_ms.median;
    s.speedup = c.decode_ms.median > 0 ? first.decode_ms.median / c.decode_ms.median : 0;
    s.efficiency = s.speedup * double(first.threads) / double(c.threads);
    r.scaling.push_back(s);
  }
  if (getloadavg(r.machine.load_end, 3) != 3) r.machine.load_end[0] = r.machine.load_end[1] = r.machine.load_end[2] = -1;
  r.machine.peak_rss_mb = proc_status_mb("VmHWM");
  return r;
}

}  // namespace boneless::pipeline
