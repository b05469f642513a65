// Marker maps: which mesh vertex each motion-capture marker sits on. JSON:
//   {"markers": [{"name": "LFHD", "vertex": 1234}, ...]}
// Vertex ids refer to the mesh file's own vertex order. Read by bake and by retargeting.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace boneless {

struct MarkerMapEntry {
  std::string name;
  std::uint32_t vertex = 0;
};

struct MarkerMap {
  std::vector<MarkerMapEntry> markers;  // file order
};

// Parses marker-map JSON. Throws InputError(file, where, reason) for malformed JSON (where =
// "byte N" from the parser), a missing or mistyped field, an empty or repeated name, a repeated
// vertex, or (when vertex_count is given) a vertex id >= vertex_count.
MarkerMap parse_marker_map(std::string_view json, const std::string& file,
                           std::optional<std::size_t> vertex_count = std::nullopt);

// Reads and parses a marker-map file (InputError also when it cannot be opened).
MarkerMap read_marker_map(const std::filesystem::path& path, std::optional<std::size_t> vertex_count = std::nullopt);

// The JSON text (two-space indented, entries in order).
std::string marker_map_to_json(const MarkerMap& map);

// Writes atomically; throws InputError on I/O failure.
void write_marker_map(const MarkerMap& map, const std::filesystem::path& path);

}  // namespace boneless
