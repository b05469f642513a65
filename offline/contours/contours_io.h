// Contour and feature files of contour fitting (issue 21).
//   C.json = {"camera": CAM, "contours": [{"points": [[x, y], ...], "closed": true}, ...]}
//   F.json = {"pairs": [[template_vertex, [x, y]], ...]}
// Pixel coordinates as in camera.h. A contour written by `boneless contours` also carries
// "vertices": the mesh vertex each point is the projection of (the truth for benchmarks; readers
// of traced contours never need it).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "offline/contours/camera.h"

namespace boneless::contours {

struct Contour {
  std::vector<Vec2d> points;
  bool closed = false;
  std::vector<std::int64_t> vertices;  // empty, or one source vertex per point (-1: none)
};

struct ContourSet {
  Camera camera;
  std::vector<Contour> contours;
};

struct FeaturePair {
  std::uint32_t vertex = 0;  // template vertex (file order)
  Vec2d pixel = Vec2d::Zero();
};

// Parses and validates a contour document. Throws InputError(file, where, reason) for a bad
// camera, no contours, a contour with fewer than 3 points, a point that is not [x, y] of finite
// numbers, a point off the image ([0, width] x [0, height]), or a "vertices" list of the wrong
// length.
ContourSet contours_from_json(const nlohmann::json& j, const std::string& file);
ContourSet read_contours(const std::string& path);

nlohmann::ordered_json contours_to_json(const ContourSet& set);
// Writes atomically (an existing file is replaced only on success).
void write_contours(const std::string& path, const ContourSet& set);

// Reads and validates feature pairs: vertex ids below vertex_count, distinct, pixels on the
// camera's image. Throws InputError naming the pair.
std::vector<FeaturePair> read_features(const std::string& path, std::size_t vertex_count, const Camera& camera);
std::vector<FeaturePair> features_from_json(const nlohmann::json& j, const std::string& file,
                                            std::size_t vertex_count, const Camera& camera);
nlohmann::ordered_json features_to_json(const std::vector<FeaturePair>& pairs);

}  // namespace boneless::contours
