// The --png picture of contour fitting: the mesh seen from the contour set's camera (flat grey
// shading), its visible silhouette in blue, the image contours in red and the user's points as
// green dots, at the camera's resolution (issue 21).
#pragma once

#include <filesystem>
#include <span>

#include "core/types.h"
#include "offline/contours/contours_io.h"
#include "offline/preview/preview.h"

namespace boneless::contours {

// Draws the picture described above. Triangles must index into positions.
preview::RgbImage render_overlay(std::span<const Vec3d> positions, std::span<const Tri> triangles,
                                 const ContourSet& contours, std::span<const FeaturePair> features = {});

// Renders and writes the picture as PNG atomically. Throws InputError on I/O failure.
void write_overlay_png(std::span<const Vec3d> positions, std::span<const Tri> triangles, const ContourSet& contours,
                       std::span<const FeaturePair> features, const std::filesystem::path& path);

}  // namespace boneless::contours
