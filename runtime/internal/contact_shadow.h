// The ground's soft contact shadow: vertices are binned into a 32x32 grid on the ground plane
// (xz); each cell keeps its lowest height above the ground, turned into an occlusion
// exp(-height / falloff) and blurred (separable Gaussian, sigma 1.5 cells). ground.frag samples it bilinearly.
// Cheap: one pass over at most ~65K sampled vertices plus a 1024-cell blur.
#pragma once

#include <array>
#include <span>

#include "core/types.h"

namespace boneless::runtime {

constexpr int kShadowGrid = 32;  // must match shaders/common.glsl

struct ShadowGrid {
  float origin_x = 0, origin_z = 0, cell = 1;
  std::array<float, kShadowGrid * kShadowGrid> occlusion{};  // row-major, z rows, x columns
};

// `falloff` is the height over which the darkening fades (world units, > 0).
ShadowGrid compute_shadow_grid(std::span<const Vec3f> positions, float ground_y, float falloff);

}  // namespace boneless::runtime
