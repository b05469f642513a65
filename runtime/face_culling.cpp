// Closed-surface test and orientation for back-face culling (see face_culling.h).
#include "runtime/face_culling.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <cstdint>
#include <vector>

namespace boneless::runtime {

bool closed_and_oriented(std::span<const Tri> triangles) {
  if (triangles.empty()) return false;
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * triangles.size());
  auto key = [](std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; };
  for (const Tri& t : triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return false;
    for (int k = 0; k < 3; ++k) edges.push_back(key(t[k], t[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;  // an edge used twice one way
  for (std::uint64_t e : edges) {
    const std::uint64_t reverse = key(static_cast<std::uint32_t>(e), static_cast<std::uint32_t>(e >> 32));
    if (!std::binary_search(edges.begin(), edges.end(), reverse)) return false;  // boundary or flipped neighbour
  }
  return true;
}

bool closed_and_oriented(std::span<const Tri> triangles, std::span<const Vec3f> positions) {
  // Weld: vertices sorted by their position bits, each mapped to the first of its run.
  auto bits = [&](std::uint32_t v) {
    std::array<std::uint32_t, 3> b;
    std::memcpy(b.data(), positions[v].data(), sizeof b);
    return b;
  };
  std::vector<std::uint32_t> order(positions.size());
  for (std::uint32_t v = 0; v < order.size(); ++v) order[v] = v;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return bits(a) < bits(b); });
  std::vector<std::uint32_t> weld(positions.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    weld[order[i]] = i > 0 && bits(order[i]) == bits(order[i - 1]) ? weld[order[i - 1]] : order[i];
  std::vector<Tri> welded(triangles.begin(), triangles.end());
  for (Tri& t : welded)
    for (std::uint32_t& v : t) v = weld[v];
  return closed_and_oriented(welded);
}

double signed_volume6(std::span<const Vec3f> positions, std::span<const Tri> triangles) {
  if (triangles.empty()) return 0;
  // Relative to one vertex (the sum does not depend on the origin for a closed surface): keeps
  // the float products small for a character far from the world origin.
  const Vec3f o = positions[triangles[0][0]];
  double v = 0;
  for (const Tri& t : triangles) {
    const Vec3f a = positions[t[0]] - o, b = positions[t[1]] - o, c = positions[t[2]] - o;
    v += double(a.dot(b.cross(c)));
  }
  return v;
}

}  // namespace boneless::runtime
