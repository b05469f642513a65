// Marker maps: which mesh vertex each motion-capture marker sits on. JSON:
//   {"markers": [{"name": "LFHD", "vertex": 1234}, ...], "mesh_up": "+Z", "align_frame": 75}
// Vertex ids refer to the mesh file's own vertex order. "mesh_up" (the mesh's up axis) and
// "align_frame" (the clip frame `boneless map` fitted the map on) are optional; bake copies them
// into the rig, so playback aligns the clip the way the map was fitted without a flag.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/axis.h"
#include "core/marker_binding.h"

namespace boneless {

struct MarkerMap {
  std::vector<MarkerBinding> markers;       // file order
  std::optional<SignedAxis> mesh_up;        // the mesh's up axis, when map was told or found it
  std::optional<std::int64_t> align_frame;  // the clip frame the map was fitted on
};

// Parses marker-map JSON. Throws InputError(file, where, reason) for malformed JSON (where =
// "byte N" from the parser), a missing or mistyped field (a "mesh_up" that is no axis, a
// negative "align_frame"), an empty or repeated name, a repeated
// vertex, or (when vertex_count is given) a vertex id >= vertex_count. vertex_count is the Mesh's
// (render) vertex count; file_vertices, when given, the file's position records (OBJ `v` lines,
// fewer where corners are split by UV): the error then counts those as `inspect` does
// ("the mesh has 19158 vertices (ids up to 21832 name its 21833 render vertices, ...)").
MarkerMap parse_marker_map(std::string_view json, const std::string& file,
                           std::optional<std::size_t> vertex_count = std::nullopt,
                           std::optional<std::size_t> file_vertices = std::nullopt);

// Reads and parses a marker-map file (InputError also when it cannot be opened).
MarkerMap read_marker_map(const std::filesystem::path& path, std::optional<std::size_t> vertex_count = std::nullopt,
                          std::optional<std::size_t> file_vertices = std::nullopt);

// The JSON text (two-space indented, entries in order).
std::string marker_map_to_json(const MarkerMap& map);

// Writes atomically; throws InputError on I/O failure.
void write_marker_map(const MarkerMap& map, const std::filesystem::path& path);

}  // namespace boneless
