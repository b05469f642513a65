// Orbit camera matrices (Vulkan clip conventions) and mouse interaction.
#include "runtime/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace boneless::runtime {

Camera Camera::framing(const BoundingBox& box, float yaw, float pitch) {
  Camera c;
  c.yaw = yaw;
  c.pitch = pitch;
  BoundingBox b = box;
  if (b.empty()) {
    b.extend(Vec3f(-0.5f, -0.5f, -0.5f));
    b.extend(Vec3f(0.5f, 0.5f, 0.5f));
  }
  c.target = b.center();
  const float radius = std::max(0.5f * b.diagonal(), 1e-4f);
  c.distance = 1.15f * radius / std::sin(0.5f * c.fov_y);
  c.near_plane = std::max(c.distance - 4.0f * radius, c.distance * 0.01f);
  c.near_plane = std::min(c.near_plane, 0.1f * c.distance);
  c.far_plane = c.distance + 20.0f * radius;
  return c;
}

void Camera::follow(const BoundingBox& subject, float reference_height, float fill, float ease) {
  if (subject.empty()) return;
  const float h = std::max(reference_height, 1e-4f);
  ease = std::clamp(ease, 0.0f, 1.0f);
  target += ease * (subject.center() - target);
  // At distance d the view is 2 d tan(fov/2) high at the target.
  distance = h / (std::clamp(fill, 0.05f, 1.0f) * 2.0f * std::tan(0.5f * fov_y));
  const float radius = std::max(0.5f * subject.diagonal(), 0.5f * h);
  near_plane = std::min(std::max(distance - 4.0f * radius, distance * 0.01f), 0.1f * distance);
  far_plane = distance + 20.0f * radius;
}

Vec3f Camera::eye() const {
  const float cp = std::cos(pitch), sp = std::sin(pitch);
  return target + distance * Vec3f(cp * std::sin(yaw), sp, cp * std::cos(yaw));
}

Mat4f Camera::view() const {
  const Vec3f e = eye();
  const Vec3f f = (target - e).normalized();
  Vec3f up(0, 1, 0);
  Vec3f s = f.cross(up);
  if (s.norm() < 1e-6f) s = Vec3f(1, 0, 0);
  s.normalize();
  const Vec3f u = s.cross(f);
  Mat4f m = Mat4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Mat4f Camera::projection(float aspect) const {
  const float t = 1.0f / std::tan(0.5f * fov_y);
  const float n = near_plane, f = far_plane;
  Mat4f p = Mat4f::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = -t;  // Vulkan: +y down in clip space
  p(2, 2) = f / (n - f);
  p(2, 3) = n * f / (n - f);
  p(3, 2) = -1.0f;
  return p;
}

void Camera::orbit(float dx_px, float dy_px) {
  yaw -= dx_px * 0.008f;
  pitch = std::clamp(pitch + dy_px * 0.008f, -1.5f, 1.5f);
}

void Camera::pan(float dx_px, float dy_px, float viewport_height) {
  const Mat4f v = view();
  const Vec3f right = v.block<1, 3>(0, 0).transpose();
  const Vec3f up = v.block<1, 3>(1, 0).transpose();
  const float world_per_px = 2.0f * distance * std::tan(0.5f * fov_y) / std::max(viewport_height, 1.0f);
  target += (-dx_px * right + dy_px * up) * world_per_px;
}

void Camera::zoom(float wheel_steps) {
  const float scale = std::pow(0.9f, wheel_steps);
  distance *= scale;
  near_plane *= scale;
}

}  // namespace boneless::runtime
