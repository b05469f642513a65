// The pinhole camera contour fitting sees the template through (issue 21, dissertation chapter 8).
// JSON form: {"width": 512, "height": 512, "fov_y_deg": 30, "eye": [x,y,z], "target": [x,y,z],
// "up": [x,y,z]}. Pixel coordinates are continuous, origin at the top-left corner of the image,
// x to the right, y down; the centre of pixel (i, j) is (i + 0.5, j + 0.5).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/types.h"

namespace boneless::contours {

using Vec2d = Eigen::Vector2d;

struct Camera {
  int width = 512;
  int height = 512;
  double fov_y_deg = 30.0;
  Vec3d eye = Vec3d(0, 0, 5);
  Vec3d target = Vec3d::Zero();
  Vec3d up = Vec3d::UnitY();

  // The derived frame (set by finish(); every function below needs it).
  Vec3d forward = -Vec3d::UnitZ();  // unit, eye -> target
  Vec3d right = Vec3d::UnitX();     // unit, image +x
  Vec3d down = -Vec3d::UnitY();     // unit, image +y
  double focal = 1.0;               // pixels per unit of depth-normalised offset

  // Checks the fields and computes the frame. Throws InputError(file, where, reason) when a
  // size is not in [1, 16384], the field of view is not in (0, 180) degrees, a vector is not
  // finite, the eye equals the target, or up is parallel to the viewing direction.
  void finish(const std::string& file = "", const std::string& where = "camera");

  // Depth of a point along the viewing direction (> 0 in front of the camera).
  double depth(const Vec3d& p) const { return (p - eye).dot(forward); }
  // Pixel coordinates of p; only meaningful when depth(p) > 0.
  Vec2d project(const Vec3d& p) const;
  // Unit direction of the ray from the eye through pixel coordinates `pixel`.
  Vec3d ray(const Vec2d& pixel) const;
  // Pixels per model unit at depth `z` (> 0).
  double pixels_per_unit(double z) const { return focal / z; }
  // True when the pixel coordinates lie inside [0, width] x [0, height].
  bool inside(const Vec2d& pixel) const {
    return pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() <= width && pixel.y() <= height;
  }
  // Length of the image diagonal in pixels.
  double diagonal() const { return std::hypot(double(width), double(height)); }
};

// Reads a camera from a JSON object (the form above); calls finish(). Throws InputError naming
// `file` and `where` for a missing or mistyped field and for whatever finish() rejects.
Camera camera_from_json(const nlohmann::json& j, const std::string& file, const std::string& where = "camera");

// Reads a camera file (a JSON document holding the object above). Throws InputError when the
// file cannot be read, is not JSON, or holds a bad camera.
Camera read_camera(const std::string& path);

// The JSON object of a camera (the derived frame is not written).
nlohmann::ordered_json camera_to_json(const Camera& camera);

// Reads a whole text file (InputError when it cannot be opened) and parses it as JSON
// (InputError naming the byte of a syntax error).
nlohmann::json read_json_file(const std::string& path);

}  // namespace boneless::contours
