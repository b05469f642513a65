// Procedural meshes for tests, benchmarks and the bundled demo. All are closed, manifold,
// consistently oriented (outward normals) triangle meshes, deterministic for given arguments.
#pragma once

#include "core/mesh.h"

namespace boneless {

// Icosahedron subdivided `subdivisions` times, projected to a sphere: 10*4^s + 2 vertices.
Mesh make_icosphere(int subdivisions, float radius = 1.0f);

// 1-to-4 midpoint subdivision: every edge gets its midpoint (shared by the triangles on it),
// every triangle becomes four with the same orientation. The original vertices keep their ids
// (midpoints are appended), so marker vertex ids stay valid. Positions and triangles only.
Mesh subdivide_midpoint(const Mesh& mesh);

// Cylinder along +y from y=0 to y=height with `segments` around and `rings` along its
// length, closed by hemispherical caps of `cap_rings` rings (cap_rings = 0: flat caps).
Mesh make_capsule(float radius, float height, int segments, int rings, int cap_rings);

// A closed manifold humanoid figure (torso, head, two arms, two legs), about 1.8 units tall
// standing on y = 0 facing +z, with close to `target_vertices` vertices (5K..200K; it is
// clamped to that range). Genus 0, one component.
Mesh make_humanoid(std::size_t target_vertices);

// Named landmark vertices on the humanoid (head top, hands, feet, elbows...): pairs of a
// marker name and a vertex index into the mesh returned by make_humanoid with the same count.
std::vector<std::pair<std::string, std::uint32_t>> humanoid_landmarks(const Mesh& humanoid);

}  // namespace boneless
