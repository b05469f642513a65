// `boneless inspect` for motion files: one JSON summary, rendered as text for the readable form.
#include "mocap_io/inspect.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "mocap_io/bvh_kinematics.h"
#include "mocap_io/bvh_reader.h"
#include "mocap_io/c3d_reader.h"

namespace boneless::mocap {
namespace {

std::string lower_ext(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool parse_index(std::string_view s, std::int64_t& v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Text labels can hold any bytes: keep them valid UTF-8 for JSON (other bytes become '?').
std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s) out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  return out;
}

nlohmann::json c3d_json(const std::filesystem::path& file, const std::string& frames) {
  C3dReader r(file);
  const C3dInfo& I = r.info();
  const FrameRange range = parse_frame_range(frames, I.frames, file.string());
  nlohmann::json j;
  j["format"] = "c3d";
  j["vendor"] = printable(I.manufacturer_company + (I.manufacturer_software.empty() ? "" : " / " + I.manufacturer_software));
  j["processor"] = to_string(I.processor);
  j["storage"] = to_string(I.storage);
  j["scale"] = I.scale;
  j["points"] = I.points;
  nlohmann::json labels = nlohmann::json::array();
  for (const auto& l : I.labels) labels.push_back(printable(l));
  j["labels"] = labels;
  j["rate"] = I.rate;
  j["first_frame"] = I.first_frame;
  j["frames"] = I.frames;
  j["stated_frames"] = I.stated_frames;
  j["units"] = printable(I.units);
  j["analog_channels"] = I.analog_channels;
  j["analog_rate"] = I.analog_channels > 0 ? nlohmann::json(I.analog_rate) : nlohmann::json(nullptr);
  j["analog_samples_per_frame"] = I.analog_samples_per_frame;
  nlohmann::json al = nlohmann::json::array();
  for (const auto& a : I.analog) al.push_back(printable(a.label));
  j["analog_labels"] = al;
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : I.events)
    ev.push_back({{"label", printable(e.label)}, {"time", e.time}, {"context", printable(e.context)}, {"source", e.from_header ? "header" : "EVENT"}});
  j["events"] = ev;
  j["joints"] = nullptr;
  j["frame_time"] = I.rate > 0 ? nlohmann::json(1.0 / I.rate) : nlohmann::json(nullptr);
  // Gap statistics over the whole clip (streamed).
  std::int64_t invalid = 0, gaps = 0, longest = 0;
  std::vector<std::int64_t> run(I.points, 0);
  std::vector<std::uint8_t> ever(I.points, 0);
  nlohmann::json data = nlohmann::json::array();
  C3dFrame f;
  // Without points there is nothing to count: read only the requested range.
  const std::int64_t scan_begin = I.points > 0 ? 0 : range.begin, scan_end = I.points > 0 ? I.frames : range.end;
  for (std::int64_t k = scan_begin; k < scan_end; ++k) {
    r.read_frame(k, f);
    for (std::size_t m = 0; m < I.points; ++m) {
      if (f.valid[m]) {
        ever[m] = 1;
        run[m] = 0;
      } else {
        ++invalid;
        if (run[m]++ == 0) ++gaps;
        longest = std::max(longest, run[m]);
      }
    }
    if (k >= range.begin && k < range.end) {
      nlohmann::json xyz = nlohmann::json::array();
      for (std::size_t m = 0; m < I.points; ++m)
        xyz.push_back(f.valid[m] ? nlohmann::json({f.xyz[m].x(), f.xyz[m].y(), f.xyz[m].z()}) : nlohmann::json(nullptr));
      data.push_back({{"index", k}, {"xyz", xyz}});
    }
  }
  j["gaps"] = {{"invalid_samples", invalid},
               {"samples", static_cast<std::int64_t>(I.points) * I.frames},
               {"gaps", gaps},
               {"longest_gap", longest},
               {"never_valid", std::count(ever.begin(), ever.end(), 0)}};
  nlohmann::json w = nlohmann::json::array();
  for (const auto& s : I.warnings) w.push_back(printable(s));
  j["warnings"] = w;
  j["data"] = data;
  return j;
}

nlohmann::json bvh_json(const std::filesystem::path& file, const std::string& frames) {
  BvhReader r(file);
  const BvhInfo& I = r.info();
  const FrameRange range = parse_frame_range(frames, I.frames, file.string());
  const auto ids = I.joint_indices();
  nlohmann::json j;
  j["format"] = "bvh";
  j["points"] = ids.size();
  nlohmann::json labels = nlohmann::json::array(), joints = nlohmann::json::array();
  for (int id : ids) {
    const BvhJoint& b = I.joints[static_cast<std::size_t>(id)];
    labels.push_back(printable(b.name));
    nlohmann::json ch = nlohmann::json::array();
    for (auto c : b.channels) ch.push_back(to_string(c));
    int end_sites = 0;
    for (const auto& o : I.joints) end_sites += (o.end_site && o.parent == id) ? 1 : 0;
    joints.push_back({{"name", printable(b.name)},
                      {"parent", b.parent < 0 ? nlohmann::json(nullptr) : nlohmann::json(printable(I.joints[static_cast<std::size_t>(b.parent)].name))},
                      {"offset", {b.offset.x(), b.offset.y(), b.offset.z()}},
                      {"channels", ch},
                      {"end_sites", end_sites}});
  }
  j["labels"] = labels;
  j["rate"] = I.frame_time > 0 ? nlohmann::json(1.0 / I.frame_time) : nlohmann::json(nullptr);
  j["first_frame"] = nullptr;
  j["frames"] = I.frames;
  j["stated_frames"] = I.stated_frames;
  j["units"] = nullptr;
  j["analog_channels"] = 0;
  j["analog_rate"] = nullptr;
  j["events"] = nlohmann::json::array();
  j["joints"] = joints;
  j["channels"] = I.channel_count;
  j["frame_time"] = I.frame_time;
  nlohmann::json w = nlohmann::json::array();
  for (const auto& s : I.warnings) w.push_back(printable(s));
  j["warnings"] = w;
  nlohmann::json data = nlohmann::json::array();
  std::vector<double> values;
  std::vector<Vec3d> pos;
  for (std::int64_t k = range.begin; k < range.end; ++k) {
    r.read_channels(k, values);
    joint_world_positions(I, values, pos);
    nlohmann::json world = nlohmann::json::array();
    for (int id : ids) {
      const Vec3d& p = pos[static_cast<std::size_t>(id)];
      world.push_back({p.x(), p.y(), p.z()});
    }
    data.push_back({{"index", k}, {"world", world}});
  }
  j["data"] = data;
  return j;
}

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string point_text(const nlohmann::json& p) {
  if (p.is_null()) return "invalid";
  return "(" + num(p[0].get<double>()) + ", " + num(p[1].get<double>()) + ", " + num(p[2].get<double>()) + ")";
}

}  // namespace

bool is_motion_file(const std::filesystem::path& path) {
  const std::string e = lower_ext(path);
  return e == ".c3d" || e == ".bvh";
}

FrameRange parse_frame_range(const std::string& text, std::int64_t frames, const std::string& file) {
  if (text.empty()) return {0, 0};
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw InputError(file, "--frames", "expected A:B, got '" + text + "'");
  const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
  FrameRange r{0, frames};
  if (!a.empty() && !parse_index(a, r.begin)) throw InputError(file, "--frames", "'" + a + "' is not a frame index");
  if (!b.empty() && !parse_index(b, r.end)) throw InputError(file, "--frames", "'" + b + "' is not a frame index");
  if (r.begin < 0 || r.end < r.begin || r.end > frames)
    throw InputError(file, "--frames", "range " + text + " is outside 0:" + std::to_string(frames) + " (A <= B <= frames)");
  return r;
}

nlohmann::json inspect_json(const std::filesystem::path& file, const std::string& frames) {
  const std::string e = lower_ext(file);
  if (e == ".c3d") return c3d_json(file, frames);
  if (e == ".bvh") return bvh_json(file, frames);
  throw InputError(file.string(), "", "not a motion file (expected .c3d or .bvh)");
}

std::string inspect_text(const std::filesystem::path& file, const std::string& frames) {
  const nlohmann::json j = inspect_json(file, frames);
  std::ostringstream o;
  o << "file: " << file.string() << "\n";
  auto labels_line = [&](const nlohmann::json& l) {
    std::string s;
    for (const auto& x : l) s += (s.empty() ? "" : " ") + (x.get<std::string>().empty() ? std::string("\"\"") : x.get<std::string>());
    return s;
  };
  if (j["format"] == "c3d") {
    const std::string vendor = j["vendor"].get<std::string>();
    o << "format: C3D (" << j["processor"].get<std::string>() << " processor, " << j["storage"].get<std::string>()
      << " storage, scale " << num(j["scale"].get<double>()) << ")\n";
    o << "vendor: " << (vendor.empty() ? "(no MANUFACTURER group)" : vendor) << "\n";
    o << "points: " << j["points"] << ", units: " << (j["units"].get<std::string>().empty() ? "(not stated)" : j["units"].get<std::string>())
      << ", rate: " << num(j["rate"].get<double>()) << " Hz\n";
    o << "frames: " << j["frames"] << " readable (stated " << j["stated_frames"] << "), first frame " << j["first_frame"] << "\n";
    o << "labels: " << labels_line(j["labels"]) << "\n";
    if (j["analog_channels"].get<int>() > 0)
      o << "analog: " << j["analog_channels"] << " channels @ " << num(j["analog_rate"].get<double>()) << " Hz ("
        << j["analog_samples_per_frame"] << " samples per frame): " << labels_line(j["analog_labels"]) << "\n";
    else
      o << "analog: none\n";
    o << "events: " << j["events"].size();
    for (const auto& e : j["events"])
      o << "\n  " << (e["label"].get<std::string>().empty() ? "\"\"" : e["label"].get<std::string>()) << " " << num(e["time"].get<double>())
        << " s (" << e["source"].get<std::string>() << (e["context"].get<std::string>().empty() ? "" : ", " + e["context"].get<std::string>()) << ")";
    o << "\n";
    const auto& g = j["gaps"];
    const double samples = g["samples"].get<double>();
    o << "gaps: " << g["invalid_samples"] << " invalid of " << g["samples"] << " samples ("
      << num(samples > 0 ? 100.0 * g["invalid_samples"].get<double>() / samples : 0.0) << "%), " << g["gaps"] << " gaps, longest "
      << g["longest_gap"] << " frames, " << g["never_valid"] << " points never valid\n";
    for (const auto& d : j["data"]) {
      o << "frame " << d["index"] << ":";
      for (const auto& p : d["xyz"]) o << " " << point_text(p);
      o << "\n";
    }
  } else {
    o << "format: BVH\n";
    o << "joints: " << j["points"] << ", channels per frame: " << j["channels"] << "\n";
    for (const auto& jt : j["joints"]) {
      std::string ch;
      for (const auto& c : jt["channels"]) ch += " " + c.get<std::string>();
      o << "  " << jt["name"].get<std::string>() << " (parent " << (jt["parent"].is_null() ? "none" : jt["parent"].get<std::string>())
        << ", offset " << point_text(jt["offset"]) << "):" << (ch.empty() ? " no channels" : ch)
        << (jt["end_sites"].get<int>() > 0 ? ", End Site" : "") << "\n";
    }
    o << "frames: " << j["frames"] << " readable (stated " << j["stated_frames"] << "), frame time " << num(j["frame_time"].get<double>())
      << " s (" << (j["rate"].is_null() ? std::string("rate unknown") : num(j["rate"].get<double>()) + " fps") << ")\n";
    for (const auto& d : j["data"]) {
      o << "frame " << d["index"] << ":";
      for (const auto& p : d["world"]) o << " " << point_text(p);
      o << "\n";
    }
  }
  for (const auto& w : j["warnings"]) o << "warning: " << w.get<std::string>() << "\n";
  return o.str();
}

}  // namespace boneless::mocap
