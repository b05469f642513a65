// The bench report's JSON (stable field names, "format": "boneless-bench", "version") and text.
// No dissertation chapter: reporting only (the figures come from pipeline/bench.cpp).
#include "pipeline/bench_report.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace boneless::pipeline {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "boneless-bench";

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json summary_json(const Summary& s) {
  return {{"median", s.median}, {"p95", s.p95}, {"p99", s.p99}, {"max", s.max}, {"mean", s.mean}};
}

json stages_json(const StageMs& s) {
  json j;
  for (int k = 0; k < kStageCount; ++k) j[kStageNames[k]] = stage_value(s, k);
  j["total"] = s.total;
  return j;
}

json load_json(const double (&l)[3]) { return json::array({l[0], l[1], l[2]}); }

json config_json(const BenchConfig& c) {
  json pf;
  auto column = [&](const char* name, auto get) {
    json a = json::array();
    for (const BenchFrame& f : c.frames) a.push_back(get(f));
    pf[name] = std::move(a);
  };
  column("clip_frame", [](const BenchFrame& f) { return json(f.clip_frame); });
  column("total_ms", [](const BenchFrame& f) { return json(f.ms.total); });
  for (int k = 0; k < kStageCount; ++k)
    column((std::string(kStageNames[k]) + "_ms").c_str(), [k](const BenchFrame& f) { return json(stage_value(f.ms, k)); });
  column("render_ms", [](const BenchFrame& f) { return json(f.render_ms); });
  column("cpu_ms", [](const BenchFrame& f) { return json(f.cpu_ms); });
  column("markers_invalid", [](const BenchFrame& f) { return json(f.markers_invalid); });
  column("folds", [](const BenchFrame& f) { return json(f.folds); });
  column("stretch", [](const BenchFrame& f) { return finite_or_null(f.stretch); });
  column("squash", [](const BenchFrame& f) { return finite_or_null(f.squash); });
  column("edge_change", [](const BenchFrame& f) { return json(f.edge_change); });
  column("dihedral_change", [](const BenchFrame& f) { return json(f.dihedral_change); });
  column("iterations", [](const BenchFrame& f) { return json(f.iterations); });
  column("fell_back", [](const BenchFrame& f) { return json(f.fell_back); });
  return {{"method", c.method},
          {"threads", c.threads},
          {"setup_ms", c.setup_ms},
          {"rss_mb", c.rss_mb},
          {"decode_ms", summary_json(c.decode_ms)},
          {"render_ms", summary_json(c.render_ms)},
          {"cpu_ms", summary_json(c.cpu_ms)},
          {"stage_mean_ms", stages_json(c.stage_mean_ms)},
          {"repeat_median_ms", c.repeat_median_ms},
          {"shape",
           {{"max_folds", c.max_folds},
            {"frames_with_folds", c.frames_with_folds},
            {"mean_folds", c.mean_folds},
            {"max_stretch", finite_or_null(c.max_stretch)},
            {"max_squash", finite_or_null(c.max_squash)},
            {"mean_edge_change", c.mean_edge_change},
            {"mean_dihedral_change", c.mean_dihedral_change}}},
          {"frames_fell_back", c.frames_fell_back},
          {"per_frame", std::move(pf)}};
}

// Reading: every access names the field it wanted.
struct Reader {
  const std::string& file;
  const json& at(const json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) throw InputError(file, where, "missing field '" + key + "'");
    return j.at(key);
  }
  double num(const json& j, const std::string& key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (v.is_null()) return std::numeric_limits<double>::infinity();  // a non-finite figure
    if (!v.is_number()) throw InputError(file, where + "." + key, "expected a number");
    return v.get<double>();
  }
  std::string str(const json& j, const std::string& key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_string()) throw InputError(file, where + "." + key, "expected a string");
    return v.get<std::string>();
  }
  const json& arr(const json& j, const std::string& key, const std::string& where, std::size_t size) const {
    const json& v = at(j, key, where);
    if (!v.is_array()) throw InputError(file, where + "." + key, "expected an array");
    if (size != std::size_t(-1) && v.size() != size)
      throw InputError(file, where + "." + key, "expected " + std::to_string(size) + " entries, got " + std::to_string(v.size()));
    return v;
  }
  Summary summary(const json& j, const std::string& where) const {
    return {num(j, "median", where), num(j, "p95", where), num(j, "p99", where), num(j, "max", where), num(j, "mean", where)};
  }
  StageMs stages(const json& j, const std::string& where) const {
    StageMs s;
    double* slot[] = {&s.place, &s.coarse, &s.optimise, &s.fine, &s.energy, &s.other};
    for (int k = 0; k < kStageCount; ++k) *slot[k] = num(j, kStageNames[k], where);
    s.total = num(j, "total", where);
    return s;
  }
  void load(const json& j, const std::string& key, const std::string& where, double (&out)[3]) const {
    const json& a = arr(j, key, where, 3);
    for (int k = 0; k < 3; ++k) {
      if (!a[k].is_number()) throw InputError(file, where + "." + key, "expected numbers");
      out[k] = a[k].get<double>();
    }
  }
};

}  // namespace

std::string bench_report_json(const BenchReport& r) {
  json j;
  j["format"] = kFormat;
  j["version"] = r.version;
  j["rig"] = r.rig;
  j["clip"] = r.clip;
  j["mesh"] = {{"vertices", r.vertices}, {"welded_vertices", r.welded_vertices}, {"triangles", r.triangles},
               {"markers", r.markers}, {"matched_markers", r.matched_markers}};
  j["frames"] = {{"first", r.first_frame}, {"end", r.end_frame}, {"count", r.end_frame - r.first_frame},
                 {"clip_rate", r.clip_rate}};
  j["warmup"] = r.warmup;
  j["repeat"] = r.repeat;
  j["decoder"] = {{"energy", r.decoder_energy}, {"soft_misfit", r.soft_misfit}};
  j["retarget"] = {{"motion_transfer", r.motion_transfer}};
  j["baseline"] = r.baseline.empty() ? json(nullptr)
                                     : json{{"method", r.baseline}, {"implementation", r.baseline_impl}, {"budget", r.baseline_budget}};
  j["render"] = r.render ? json{{"width", r.width}, {"height", r.height}} : json(nullptr);
  j["machine"] = {{"cpu_model", r.machine.cpu_model},     {"cores", r.machine.cores},
                  {"load_start", load_json(r.machine.load_start)}, {"load_end", load_json(r.machine.load_end)},
                  {"vulkan_device", r.machine.vulkan_device}, {"date_utc", r.machine.date_utc},
                  {"peak_rss_mb", r.machine.peak_rss_mb}};
  json configs = json::array();
  for (const BenchConfig& c : r.configs) configs.push_back(config_json(c));
  j["configs"] = std::move(configs);
  json scaling = json::array();
  for (const auto& s : r.scaling)
    scaling.push_back({{"threads", s.threads}, {"median_ms", s.median_ms}, {"speedup", s.speedup}, {"efficiency", s.efficiency}});
  j["scaling"] = std::move(scaling);
  j["warnings"] = r.warnings;
  return j.dump(2) + "\n";
}

BenchReport parse_bench_report(std::string_view text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(file, "", std::string("not JSON: ") + e.what());
  }
  const Reader rd{file};
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    throw InputError(file, "format", "not a boneless bench report (\"format\": \"boneless-bench\")");
  BenchReport r;
  r.version = int(rd.num(j, "version", ""));
  if (r.version != kBenchReportVersion)
    throw InputError(file, "version", "version " + std::to_string(r.version) + "; this build reads version " +
                                          std::to_string(kBenchReportVersion));
  r.rig = rd.str(j, "rig", "");
  r.clip = rd.str(j, "clip", "");
  const json& mesh = rd.at(j, "mesh", "");
  r.vertices = std::size_t(rd.num(mesh, "vertices", "mesh"));
  r.welded_vertices = std::size_t(rd.num(mesh, "welded_vertices", "mesh"));
  r.triangles = std::size_t(rd.num(mesh, "triangles", "mesh"));
  r.markers = std::size_t(rd.num(mesh, "markers", "mesh"));
  r.matched_markers = std::size_t(rd.num(mesh, "matched_markers", "mesh"));
  const json& frames = rd.at(j, "frames", "");
  r.first_frame = std::int64_t(rd.num(frames, "first", "frames"));
  r.end_frame = std::int64_t(rd.num(frames, "end", "frames"));
  r.clip_rate = rd.num(frames, "clip_rate", "frames");
  r.warmup = int(rd.num(j, "warmup", ""));
  r.repeat = int(rd.num(j, "repeat", ""));
  r.decoder_energy = rd.str(rd.at(j, "decoder", ""), "energy", "decoder");
  r.soft_misfit = rd.num(rd.at(j, "decoder", ""), "soft_misfit", "decoder");
  if (const json& mt = rd.at(rd.at(j, "retarget", ""), "motion_transfer", "retarget"); mt.is_boolean())
    r.motion_transfer = mt.get<bool>();
  else
    throw InputError(file, "retarget.motion_transfer", "expected true or false");
  if (const json& b = rd.at(j, "baseline", ""); !b.is_null()) {
    r.baseline = rd.str(b, "method", "baseline");
    r.baseline_impl = rd.str(b, "implementation", "baseline");
    r.baseline_budget = rd.str(b, "budget", "baseline");
  }
  if (const json& rend = rd.at(j, "render", ""); !rend.is_null()) {
    r.render = true;
    r.width = std::uint32_t(rd.num(rend, "width", "render"));
    r.height = std::uint32_t(rd.num(rend, "height", "render"));
  }
  const json& m = rd.at(j, "machine", "");
  r.machine.cpu_model = rd.str(m, "cpu_model", "machine");
  r.machine.cores = unsigned(rd.num(m, "cores", "machine"));
  rd.load(m, "load_start", "machine", r.machine.load_start);
  rd.load(m, "load_end", "machine", r.machine.load_end);
  r.machine.vulkan_device = rd.str(m, "vulkan_device", "machine");
  r.machine.date_utc = rd.str(m, "date_utc", "machine");
  r.machine.peak_rss_mb = rd.num(m, "peak_rss_mb", "machine");
  const json& configs = rd.arr(j, "configs", "", std::size_t(-1));
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const json& cj = configs[i];
    const std::string where = "configs[" + std::to_string(i) + "]";
    BenchConfig c;
    c.method = rd.str(cj, "method", where);
    c.threads = unsigned(rd.num(cj, "threads", where));
    c.setup_ms = rd.num(cj, "setup_ms", where);
    c.rss_mb = rd.num(cj, "rss_mb", where);
    c.decode_ms = rd.summary(rd.at(cj, "decode_ms", where), where + ".decode_ms");
    c.render_ms = rd.summary(rd.at(cj, "render_ms", where), where + ".render_ms");
    c.cpu_ms = rd.summary(rd.at(cj, "cpu_ms", where), where + ".cpu_ms");
    c.stage_mean_ms = rd.stages(rd.at(cj, "stage_mean_ms", where), where + ".stage_mean_ms");
    for (const json& v : rd.arr(cj, "repeat_median_ms", where, std::size_t(-1))) c.repeat_median_ms.push_back(v.get<double>());
    const json& shape = rd.at(cj, "shape", where);
    const std::string sw = where + ".shape";
    c.max_folds = std::size_t(rd.num(shape, "max_folds", sw));
    c.frames_with_folds = std::size_t(rd.num(shape, "frames_with_folds", sw));
    c.mean_folds = rd.num(shape, "mean_folds", sw);
    c.max_stretch = rd.num(shape, "max_stretch", sw);
    c.max_squash = rd.num(shape, "max_squash", sw);
    c.mean_edge_change = rd.num(shape, "mean_edge_change", sw);
    c.mean_dihedral_change = rd.num(shape, "mean_dihedral_change", sw);
    c.frames_fell_back = std::size_t(rd.num(cj, "frames_fell_back", where));
    const json& pf = rd.at(cj, "per_frame", where);
    const std::string pw = where + ".per_frame";
    const std::size_t n = rd.arr(pf, "clip_frame", pw, std::size_t(-1)).size();
    c.frames.resize(n);
    auto column = [&](const std::string& name, auto set) {
      const json& a = rd.arr(pf, name, pw, n);
      for (std::size_t k = 0; k < n; ++k) {
        const json& v = a[k];
        if (!(v.is_number() || v.is_boolean() || v.is_null())) throw InputError(file, pw + "." + name, "expected numbers");
        set(c.frames[k], v.is_null() ? std::numeric_limits<double>::infinity() : v.get<double>());
      }
    };
    column("clip_frame", [](BenchFrame& f, double v) { f.clip_frame = std::int64_t(v); });
    column("total_ms", [](BenchFrame& f, double v) { f.ms.total = v; });
    column("place_ms", [](BenchFrame& f, double v) { f.ms.place = v; });
    column("coarse_ms", [](BenchFrame& f, double v) { f.ms.coarse = v; });
    column("optimise_ms", [](BenchFrame& f, double v) { f.ms.optimise = v; });
    column("fine_ms", [](BenchFrame& f, double v) { f.ms.fine = v; });
    column("energy_ms", [](BenchFrame& f, double v) { f.ms.energy = v; });
    column("other_ms", [](BenchFrame& f, double v) { f.ms.other = v; });
    column("render_ms", [](BenchFrame& f, double v) { f.render_ms = v; });
    column("cpu_ms", [](BenchFrame& f, double v) { f.cpu_ms = v; });
    column("markers_invalid", [](BenchFrame& f, double v) { f.markers_invalid = std::uint32_t(v); });
    column("folds", [](BenchFrame& f, double v) { f.folds = std::size_t(v); });
    column("stretch", [](BenchFrame& f, double v) { f.stretch = v; });
    column("squash", [](BenchFrame& f, double v) { f.squash = v; });
    column("edge_change", [](BenchFrame& f, double v) { f.edge_change = v; });
    column("dihedral_change", [](BenchFrame& f, double v) { f.dihedral_change = v; });
    column("iterations", [](BenchFrame& f, double v) { f.iterations = int(v); });
    // fell_back is written as a boolean.
    const json& fb = rd.arr(pf, "fell_back", pw, n);
    for (std::size_t k = 0; k < n; ++k) c.frames[k].fell_back = fb[k].is_boolean() && fb[k].get<bool>();
    r.configs.push_back(std::move(c));
  }
  for (const json& s : rd.arr(j, "scaling", "", std::size_t(-1)))
    r.scaling.push_back({unsigned(rd.num(s, "threads", "scaling")), rd.num(s, "median_ms", "scaling"),
                         rd.num(s, "speedup", "scaling"), rd.num(s, "efficiency", "scaling")});
  for (const json& w : rd.arr(j, "warnings", "", std::size_t(-1)))
    if (w.is_string()) r.warnings.push_back(w.get<std::string>());
  return r;
}

std::string bench_report_text(const BenchReport& r) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%s on %s: frames %lld:%lld (%lld), %zu vertices, %zu markers (%zu in the clip); decoder energy %s%s\n",
                r.rig.c_str(), r.clip.c_str(), static_cast<long long>(r.first_frame), static_cast<long long>(r.end_frame),
                static_cast<long long>(r.end_frame - r.first_frame), r.vertices, r.markers, r.matched_markers,
                r.decoder_energy.c_str(), r.motion_transfer ? ", motion transfer" : "");
  out += line;
  std::snprintf(line, sizeof line, "machine: %s, %u cores; load %.2f %.2f %.2f at start, %.2f %.2f %.2f at end; %s%s\n",
                r.machine.cpu_model.c_str(), r.machine.cores, r.machine.load_start[0], r.machine.load_start[1],
                r.machine.load_start[2], r.machine.load_end[0], r.machine.load_end[1], r.machine.load_end[2],
                r.machine.date_utc.c_str(),
                r.machine.vulkan_device.empty() ? "" : (", Vulkan " + r.machine.vulkan_device).c_str());
  out += line;
  for (const BenchConfig& c : r.configs) {
    const StageMs& s = c.stage_mean_ms;
    char render[64] = "";
    if (r.render && c.method == "boneless") std::snprintf(render, sizeof render, ", render median %.2f ms", c.render_ms.median);
    std::snprintf(line, sizeof line,
                  "%-9s %2u thr: median %.2f ms, p95 %.2f, p99 %.2f, max %.2f; stages place %.2f coarse %.2f optimise %.2f "
                  "fine %.2f energy %.2f other %.2f; CPU median %.2f ms; %.0f MB\n",
                  c.method.c_str(), c.threads, c.decode_ms.median, c.decode_ms.p95, c.decode_ms.p99, c.decode_ms.max, s.place,
                  s.coarse, s.optimise, s.fine, s.energy, s.other, c.cpu_ms.median, c.rss_mb);
    out += line;
    std::snprintf(line, sizeof line,
                  "          shape: folds max %zu, mean %.2f, in %zu frames; stretch %.3fx, squash %.3fx; edge change %.4f, "
                  "dihedral change %.4f rad%s\n",
                  c.max_folds, c.mean_folds, c.frames_with_folds, c.max_stretch, c.max_squash, c.mean_edge_change,
                  c.mean_dihedral_change,
                  render);
    out += line;
  }
  for (const auto& s : r.scaling) {
    std::snprintf(line, sizeof line, "scaling: %u threads %.2f ms, speedup %.2fx, efficiency %.0f %%\n", s.threads, s.median_ms,
                  s.speedup, 100 * s.efficiency);
    out += line;
  }
  if (!r.baseline.empty()) out += "baseline: " + r.baseline_impl + "; " + r.baseline_budget + "\n";
  for (const auto& w : r.warnings) out += "warning: " + w + "\n";
  return out;
}

}  // namespace boneless::pipeline
