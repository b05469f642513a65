// Contour (C.json) and feature (F.json) files of contour fitting (issue 21; dissertation chapter
// 8: "Each contour consists of a sequence of points"; user point correspondences, 8.1.1).
#include "offline/contours/contours_io.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace boneless::contours {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Vec2d read_pixel(const nlohmann::json& v, const Camera& camera, const std::string& file, const std::string& where) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    throw InputError(file, where, "expected [x, y]");
  const Vec2d p(v[0].get<double>(), v[1].get<double>());
  if (!p.allFinite()) throw InputError(file, where, "not a finite point");
  if (!camera.inside(p))
    throw InputError(file, where,
                     "(" + fmt(p.x()) + ", " + fmt(p.y()) + ") lies off the " + std::to_string(camera.width) + "x" +
                         std::to_string(camera.height) + " image");
  return p;
}

}  // namespace

ContourSet contours_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(file, "", "expected an object with \"camera\" and \"contours\"");
  if (!j.contains("camera")) throw InputError(file, "", "missing \"camera\"");
  ContourSet set;
  set.camera = camera_from_json(j["camera"], file, "camera");
  if (!j.contains("contours") || !j["contours"].is_array()) throw InputError(file, "", "missing \"contours\" array");
  const auto& list = j["contours"];
  if (list.empty()) throw InputError(file, "contours", "no contours");
  for (std::size_t c = 0; c < list.size(); ++c) {
    const std::string where = "contour " + std::to_string(c);
    const auto& item = list[c];
    if (!item.is_object() || !item.contains("points") || !item["points"].is_array())
      throw InputError(file, where, "expected an object with a \"points\" array");
    Contour contour;
    const auto& pts = item["points"];
    if (pts.size() < 3)
      throw InputError(file, where, "has " + std::to_string(pts.size()) + " points (at least 3 are needed)");
    for (std::size_t k = 0; k < pts.size(); ++k)
      contour.points.push_back(read_pixel(pts[k], set.camera, file, where + " point " + std::to_string(k)));
    if (item.contains("closed")) {
      if (!item["closed"].is_boolean()) throw InputError(file, where, "\"closed\" must be true or false");
      contour.closed = item["closed"].get<bool>();
    }
    if (item.contains("vertices")) {
      const auto& ids = item["vertices"];
      if (!ids.is_array() || ids.size() != pts.size())
        throw InputError(file, where, "\"vertices\" must have one entry per point");
      for (const auto& id : ids) {
        if (!id.is_number_integer()) throw InputError(file, where, "\"vertices\" must be integers");
        contour.vertices.push_back(id.get<std::int64_t>());
      }
    }
    set.contours.push_back(std::move(contour));
  }
  return set;
}

ContourSet read_contours(const std::string& path) { return contours_from_json(read_json_file(path), path); }

nlohmann::ordered_json contours_to_json(const ContourSet& set) {
  nlohmann::ordered_json j;
  j["camera"] = camera_to_json(set.camera);
  j["contours"] = nlohmann::ordered_json::array();
  for (const Contour& c : set.contours) {
    nlohmann::ordered_json item;
    item["points"] = nlohmann::ordered_json::array();
    for (const Vec2d& p : c.points) {
      // Three decimals: a thousandth of a pixel.
      item["points"].push_back({std::round(p.x() * 1000.0) / 1000.0, std::round(p.y() * 1000.0) / 1000.0});
    }
    item["closed"] = c.closed;
    if (!c.vertices.empty()) item["vertices"] = c.vertices;
    j["contours"].push_back(std::move(item));
  }
  return j;
}

void write_contours(const std::string& path, const ContourSet& set) {
  write_file_atomically(path, contours_to_json(set).dump() + "\n");
}

std::vector<FeaturePair> features_from_json(const nlohmann::json& j, const std::string& file,
                                            std::size_t vertex_count, const Camera& camera) {
  if (!j.is_object() || !j.contains("pairs") || !j["pairs"].is_array())
    throw InputError(file, "", "expected an object with a \"pairs\" array");
  std::vector<FeaturePair> out;
  const auto& pairs = j["pairs"];
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::string where = "pair " + std::to_string(k);
    const auto& p = pairs[k];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number_integer())
      throw InputError(file, where, "expected [vertex, [x, y]]");
    const auto v = p[0].get<std::int64_t>();
    if (v < 0 || std::uint64_t(v) >= vertex_count)
      throw InputError(file, where,
                       "vertex " + std::to_string(v) + " is not below the template's " + std::to_string(vertex_count));
    FeaturePair f;
    f.vertex = std::uint32_t(v);
    f.pixel = read_pixel(p[1], camera, file, where);
    for (const FeaturePair& g : out)
      if (g.vertex == f.vertex) throw InputError(file, where, "vertex " + std::to_string(v) + " appears twice");
    out.push_back(f);
  }
  return out;
}

std::vector<FeaturePair> read_features(const std::string& path, std::size_t vertex_count, const Camera& camera) {
  return features_from_json(read_json_file(path), path, vertex_count, camera);
}

nlohmann::ordered_json features_to_json(const std::vector<FeaturePair>& pairs) {
  nlohmann::ordered_json j;
  j["pairs"] = nlohmann::ordered_json::array();
  for (const FeaturePair& f : pairs)
    j["pairs"].push_back({f.vertex, {std::round(f.pixel.x() * 1000.0) / 1000.0, std::round(f.pixel.y() * 1000.0) / 1000.0}});
  return j;
}

}  // namespace boneless::contours
