// Settling part boundaries onto creases at triangle resolution. The parts are grown by units,
// so their borders follow patch edges; a few passes move each border triangle to the
// neighbouring label that makes the cut cheapest under cut_weights() (short, concave), which
// pulls borders into the concave creases chapter 7 says parts meet at. Afterwards each label
// is one connected region: stray islands go to the neighbour they share most border with.
#pragma once

#include <cstdint>
#include <vector>

#include "offline/shuffler/face_graph.h"

namespace boneless::shuffler {

// `labels` per triangle (any values); `weights` from cut_weights(). Returns dense labels
// numbered by first triangle. Islands under min_area_fraction of the total area are absorbed.
std::vector<std::uint32_t> refine_boundaries(const FaceGraph& graph, const std::vector<double>& weights,
                                             std::vector<std::uint32_t> labels, int passes,
                                             double min_area_fraction);

// Dense renumbering by first triangle (label of triangle 0 becomes 0, and so on).
std::vector<std::uint32_t> renumber(const std::vector<std::uint32_t>& labels, std::size_t* count = nullptr);

}  // namespace boneless::shuffler
