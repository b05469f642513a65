// When the renderer may cull back faces of the character (lavapipe sets up, bins and rasterises
// every triangle on the CPU; on a closed mesh seen from outside the back half is always hidden
// behind the front half, so culling it halves that work without changing a pixel).
#pragma once

#include <span>

#include "core/types.h"

namespace boneless::runtime {

// True when every directed edge (a, b) of the triangles occurs exactly once and its reverse
// (b, a) exactly once: a closed, consistently oriented surface (no boundary, no non-manifold
// or flipped neighbour). Degenerate triangles (a repeated index) make it false. Empty: false.
bool closed_and_oriented(std::span<const Tri> triangles);

// The same test after welding vertices at bit-identical positions: a mesh split at UV or normal
// seams (the renderer draws the file's split vertices) is closed when its welded surface is.
// positions: one per vertex, every index valid.
bool closed_and_oriented(std::span<const Tri> triangles, std::span<const Vec3f> positions);

// Six times the signed volume enclosed by the triangles: positive when they wind counter-
// clockwise seen from outside (outward normals), negative when inside out. Indices must be valid.
double signed_volume6(std::span<const Vec3f> positions, std::span<const Tri> triangles);

}  // namespace boneless::runtime
