// The four-stage part formation loop of chapter 7 on prepared units (used by segment.cpp).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/types.h"
#include "offline/shuffler/face_graph.h"
#include "offline/shuffler/segment.h"
#include "offline/shuffler/units.h"

namespace boneless::shuffler {

// Returns a part id per unit (0..parts-1, every unit assigned). *rounds receives the number of
// stage-1 rounds. Progress, when set, is reported from 0 to `progress_share`.
std::vector<std::uint32_t> grow_loop(std::span<const Vec3f> positions, std::span<const Tri> triangles,
                                     const FaceGraph& graph, const Units& units, const SegmentOptions& options,
                                     int* rounds, double progress_share);

}  // namespace boneless::shuffler
