// An orbit camera (y up) looking at a target point, and the matrices the renderer uses.
// Conventions: right-handed world, y up; Vulkan clip space (+y down, depth 0..1).
#pragma once

#include "core/types.h"

namespace boneless::runtime {

struct Camera {
  Vec3f target = Vec3f::Zero();
  float distance = 3.0f;
  float yaw = 0.0f;           // radians about +y; 0 looks along -z (camera on +z)
  float pitch = 0.25f;        // radians above the horizon, clamped to (-1.5, 1.5)
  float fov_y = 0.7f;         // vertical field of view, radians
  float near_plane = 0.01f;   // also scaled by frame_box
  float far_plane = 100.0f;

  // A camera looking at the box's centre from the front (+z), slightly above, at a distance
  // where the whole box fits the vertical field of view with a margin. Empty box: unit box.
  static Camera framing(const BoundingBox& box, float yaw = 0.0f, float pitch = 0.25f);

  // Keeps a moving subject framed (the player's follow mode): the target moves `ease` of the way
  // toward the box's centre (1: at once; smaller values smooth the motion), and the distance
  // makes `reference_height` (the subject's standing height) fill `fill` of the view's height.
  void follow(const BoundingBox& subject, float reference_height, float fill = 0.7f, float ease = 1.0f);

  Vec3f eye() const;
  // World to camera (looking down -z in camera space).
  Mat4f view() const;
  // Perspective projection for width/height aspect, Vulkan conventions (y flipped, z in [0,1]).
  Mat4f projection(float aspect) const;
  Mat4f view_projection(float aspect) const { return projection(aspect) * view(); }

  // Mouse interaction: drag deltas in pixels over a viewport of height `viewport_height`.
  void orbit(float dx_px, float dy_px);
  void pan(float dx_px, float dy_px, float viewport_height);
  void zoom(float wheel_steps);
};

}  // namespace boneless::runtime
