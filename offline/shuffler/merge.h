// Merging the grown parts into meaningful components (chapter 7: parts are the largest
// nearly convex, compact regions). The growing loop is greedy and several seeds can land in
// one convex region, so adjacent parts whose union still meets the convexity bound are merged
// (smallest union error first), and parts too small to be a component are absorbed into the
// neighbour they share the longest boundary with.
#pragma once

#include <cstdint>
#include <vector>

#include "core/thread_pool.h"
#include "offline/shuffler/face_graph.h"
#include "offline/shuffler/units.h"

namespace boneless::shuffler {

// `unit_part`: a part id per unit (0..part_count-1). Returns the merged ids (dense, numbered by
// first unit). merge_dmax is relative to the diagonal; min_area_fraction of the total area.
std::vector<std::uint32_t> merge_parts(const FaceGraph& graph, const Units& units,
                                       const std::vector<std::uint32_t>& unit_part, std::size_t part_count,
                                       double merge_dmax, double min_area_fraction, ThreadPool* pool);

}  // namespace boneless::shuffler
