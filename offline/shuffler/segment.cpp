// Chapter 7, section 7.1.1: segmentation into nearly convex, compact parts. This file wires the
// stages: triangle graph and units, the four-stage growing loop (grow_loop.cpp, eqs. 7.1-7.2),
// merging into components (merge.cpp), boundary settling (refine.cpp), and the final eq. 7.1
// measurement of every part.
#include "offline/shuffler/segment.h"

#include <algorithm>

#include "offline/shuffler/convexity.h"
#include "offline/shuffler/face_graph.h"
#include "offline/shuffler/grow_loop.h"
#include "offline/shuffler/merge.h"
#include "offline/shuffler/refine.h"
#include "offline/shuffler/units.h"

namespace boneless::shuffler {

std::vector<std::uint32_t> grow_convex_parts(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                                             const SegmentOptions& options, int* rounds) {
  if (triangles.empty()) return {};
  FaceGraph graph = build_face_graph(positions, triangles);
  Units units = build_units(positions, triangles, graph, options.max_units);
  std::vector<std::uint32_t> unit_part = grow_loop(positions, triangles, graph, units, options, rounds, 1.0);
  std::vector<std::uint32_t> labels(triangles.size());
  for (std::uint32_t f = 0; f < triangles.size(); ++f) labels[f] = unit_part[units.unit_of_face[f]];
  return renumber(labels);
}

Segmentation segment(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                     const SegmentOptions& options) {
  Segmentation out;
  if (triangles.empty()) return out;
  FaceGraph graph = build_face_graph(positions, triangles);
  Units units = build_units(positions, triangles, graph, options.max_units);
  std::vector<std::uint32_t> unit_part = grow_loop(positions, triangles, graph, units, options, &out.rounds, 0.8);
  out.grown_parts = unit_part.empty() ? 0 : *std::max_element(unit_part.begin(), unit_part.end()) + 1;
  double merge_dmax = options.merge_dmax < 0 ? options.dmax : options.merge_dmax;
  unit_part = merge_parts(graph, units, unit_part, out.grown_parts, merge_dmax, options.min_part_area, options.pool);
  if (options.progress) options.progress(0.9);
  std::vector<std::uint32_t> labels(triangles.size());
  for (std::uint32_t f = 0; f < triangles.size(); ++f) labels[f] = unit_part[units.unit_of_face[f]];
  if (options.refine_passes > 0) {
    std::vector<double> weights = cut_weights(positions, triangles, graph);
    labels = refine_boundaries(graph, weights, std::move(labels), options.refine_passes, options.min_part_area);
  }
  // Triangles with a repeated corner have no neighbours: they take the label of the triangle
  // before them in file order (or after, for the first).
  bool any = false;
  for (std::uint32_t f = 0; f < triangles.size(); ++f) {
    const Tri& t = triangles[f];
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) continue;
    any = true;
    std::uint32_t src = kInvalidIndex;
    for (std::uint32_t d = 1; d < triangles.size() && src == kInvalidIndex; ++d) {
      for (std::int64_t c : {static_cast<std::int64_t>(f) - d, static_cast<std::int64_t>(f) + d}) {
        if (c < 0 || c >= static_cast<std::int64_t>(triangles.size())) continue;
        const Tri& o = triangles[c];
        if (o[0] != o[1] && o[1] != o[2] && o[0] != o[2]) {
          src = static_cast<std::uint32_t>(c);
          break;
        }
      }
    }
    if (src != kInvalidIndex) labels[f] = labels[src];
  }
  out.labels = any ? renumber(labels, &out.part_count) : renumber(labels, &out.part_count);
  auto errors = convexity_errors(positions, triangles, out.labels, out.part_count, options.pool);
  for (const auto& e : errors) out.max_error = std::max(out.max_error, e.error / std::max(graph.diagonal, 1e-30));
  if (options.progress) options.progress(1.0);
  return out;
}

}  // namespace boneless::shuffler
