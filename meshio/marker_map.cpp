// Marker-map JSON reader and writer (format in marker_map.h), on nlohmann_json.
#include "meshio/marker_map.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace boneless {

MarkerMap parse_marker_map(std::string_view json, const std::string& file, std::optional<std::size_t> vertex_count,
                           std::optional<std::size_t> file_vertices) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json.begin(), json.end());
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    const auto colon = what.rfind(": ");
    throw InputError(file, at_byte(e.byte), "malformed JSON" + (colon == std::string::npos ? "" : what.substr(colon)));
  } catch (const nlohmann::json::exception& e) {
    // The parser throws more than parse_error: a number too large for a double ("1e8800") is
    // out_of_range 406 (found by fuzz/marker_map_fuzz). Its text without the "[json.exception...]" tag.
    std::string what = e.what();
    const auto tag = what.find("] ");
    throw InputError(file, "", "malformed JSON: " + (tag == std::string::npos ? what : what.substr(tag + 2)));
  }
  if (!doc.is_object() || !doc.contains("markers") || !doc["markers"].is_array())
    throw InputError(file, "", "expected an object with a \"markers\" array");
  MarkerMap map;
  std::set<std::string> names;
  std::set<std::uint64_t> vertices;
  std::size_t index = 0;
  for (const auto& m : doc["markers"]) {
    const std::string where = "marker " + std::to_string(index++);
    if (!m.is_object() || !m.contains("name") || !m["name"].is_string())
      throw InputError(file, where, "each marker needs a string \"name\"");
    if (!m.contains("vertex") || !m["vertex"].is_number_integer())
      throw InputError(file, where, "each marker needs an integer \"vertex\"");
    const std::string name = m["name"].get<std::string>();
    if (name.empty()) throw InputError(file, where, "empty marker name");
    if (m["vertex"].is_number_unsigned() == false && m["vertex"].get<std::int64_t>() < 0)
      throw InputError(file, where, "marker '" + name + "' has a negative vertex id");
    const std::uint64_t v = m["vertex"].get<std::uint64_t>();
    if (v > 0xfffffffeull) throw InputError(file, where, "marker '" + name + "' vertex id is too large");
    if (vertex_count && v >= *vertex_count) {
      // Counted as `inspect` counts: the file's positions are its vertices; the corners split
      // where UVs or normals differ are render vertices (ids past the positions name those).
      std::string has = std::to_string(*vertex_count) + " vertices";
      if (file_vertices && *file_vertices < *vertex_count)
        has = std::to_string(*file_vertices) + " vertices (ids up to " + std::to_string(*vertex_count - 1) + " name its " +
              std::to_string(*vertex_count) + " render vertices, corners split where UVs or normals differ)";
      throw InputError(file, where, "marker '" + name + "' uses vertex " + std::to_string(v) + " but the mesh has " + has);
    }
    if (!names.insert(name).second) throw InputError(file, where, "marker name '" + name + "' appears twice");
    if (!vertices.insert(v).second)
      throw InputError(file, where, "vertex " + std::to_string(v) + " carries two markers (second: '" + name + "')");
    map.markers.push_back({name, static_cast<std::uint32_t>(v)});
  }
  if (doc.contains("mesh_up")) {
    const auto& up = doc["mesh_up"];
    map.mesh_up = up.is_string() ? parse_axis(up.get<std::string>()) : std::nullopt;
    if (!map.mesh_up) throw InputError(file, "mesh_up", "expected an axis such as \"+Y\" or \"-Z\"");
  }
  if (doc.contains("align_frame")) {
    const auto& k = doc["align_frame"];
    if (!k.is_number_integer() || k.get<std::int64_t>() < 0)
      throw InputError(file, "align_frame", "expected a frame number (0 or more)");
    map.align_frame = k.get<std::int64_t>();
  }
  return map;
}

MarkerMap read_marker_map(const std::filesystem::path& path, std::optional<std::size_t> vertex_count,
                          std::optional<std::size_t> file_vertices) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open marker map");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_marker_map(ss.str(), path.string(), vertex_count, file_vertices);
}

std::string marker_map_to_json(const MarkerMap& map) {
  nlohmann::ordered_json doc;
  doc["markers"] = nlohmann::ordered_json::array();
  for (const MarkerBinding& m : map.markers) {
    nlohmann::ordered_json e;
    e["name"] = m.name;
    e["vertex"] = m.file_vertex;
    doc["markers"].push_back(e);
  }
  if (map.mesh_up) doc["mesh_up"] = to_string(*map.mesh_up);
  if (map.align_frame) doc["align_frame"] = *map.align_frame;
  return doc.dump(2) + "\n";
}

void write_marker_map(const MarkerMap& map, const std::filesystem::path& path) {
  write_file_atomically(path, marker_map_to_json(map));
}

}  // namespace boneless
