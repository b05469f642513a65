// A skinned glTF character made denser: 1-to-4 midpoint subdivision of its merged mesh with every
// per-vertex attribute carried to the midpoints, the skin weights included, so that the accuracy
// harness (eval/accuracy.h) can measure a 100K-vertex character with a real skeleton and real
// animation (issue 23: accuracy asserted at the settings of BM_Decode/100000).
#pragma once

#include <cstddef>

#include "meshio/gltf_io.h"

namespace boneless::eval {

// One 1-to-4 midpoint subdivision of asset.mesh, as assets::subdivide_midpoint does it: the
// original vertices keep their ids, each edge's midpoint is appended once (in order of first
// use, triangle by triangle, edges ab, bc, ca), each triangle becomes four with its orientation
// and face label. A midpoint gets the mean of its two ends' normals (renormalised) and UVs, the
// first end's vertex_source, and the union of their skin influences with the mean weight of
// each joint (a joint absent at one end counts 0 there); the four largest are kept and scaled
// to the ends' mean weight sum. Joints and everything else of the asset (nodes, skins,
// animations) are unchanged, so the subdivided character moves with the same skeleton; the
// instances' vertex ranges still cover the original vertices only (midpoints follow them), so a
// midpoint without weights keeps the mesh node's transform (eval/gltf_skinning.h).
// Returns the asset unchanged when it has no triangles.
GltfAsset subdivide_skinned(const GltfAsset& asset);

// subdivide_skinned applied until the mesh has at least `min_vertices` vertices (0: none);
// returns how many times through `times` when not null.
GltfAsset subdivide_skinned_to(const GltfAsset& asset, std::size_t min_vertices, int* times = nullptr);

}  // namespace boneless::eval
