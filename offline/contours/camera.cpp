// The pinhole camera of contour fitting (issue 21; dissertation chapter 8 traces contours over an
// image, so every comparison between the template and a contour happens in pixels).
#include "offline/contours/camera.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace boneless::contours {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3d read_vec3(const nlohmann::json& j, const char* key, const std::string& file, const std::string& where) {
  if (!j.contains(key)) throw InputError(file, where, std::string("missing \"") + key + "\"");
  const auto& v = j[key];
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw InputError(file, where, std::string("\"") + key + "\" must be [x, y, z]");
  Vec3d out(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  if (!out.allFinite()) throw InputError(file, where, std::string("\"") + key + "\" is not finite");
  return out;
}

}  // namespace

void Camera::finish(const std::string& file, const std::string& where) {
  if (width < 1 || width > 16384 || height < 1 || height > 16384)
    throw InputError(file, where, "width and height must be in [1, 16384]");
  if (!std::isfinite(fov_y_deg) || fov_y_deg <= 0.0 || fov_y_deg >= 180.0)
    throw InputError(file, where, "fov_y_deg must be in (0, 180)");
  if (!eye.allFinite() || !target.allFinite() || !up.allFinite())
    throw InputError(file, where, "eye, target and up must be finite");
  const Vec3d f = target - eye;
  if (f.norm() <= 1e-12 * std::max(1.0, eye.norm())) throw InputError(file, where, "eye and target coincide");
  forward = f.normalized();
  if (up.norm() == 0.0) throw InputError(file, where, "up is zero");
  const Vec3d r = forward.cross(up.normalized());
  if (r.norm() < 1e-6) throw InputError(file, where, "up is parallel to the viewing direction");
  right = r.normalized();
  down = forward.cross(right);  // right-handed: right x down = forward
  focal = 0.5 * height / std::tan(0.5 * fov_y_deg * kPi / 180.0);
}

Vec2d Camera::project(const Vec3d& p) const {
  const Vec3d d = p - eye;
  const double z = d.dot(forward);
  return Vec2d(0.5 * width + focal * d.dot(right) / z, 0.5 * height + focal * d.dot(down) / z);
}

Vec3d Camera::ray(const Vec2d& pixel) const {
  return (forward + ((pixel.x() - 0.5 * width) / focal) * right + ((pixel.y() - 0.5 * height) / focal) * down)
      .normalized();
}

Camera camera_from_json(const nlohmann::json& j, const std::string& file, const std::string& where) {
  if (!j.is_object()) throw InputError(file, where, "a camera must be a JSON object");
  Camera c;
  for (const char* key : {"width", "height"}) {
    if (!j.contains(key)) throw InputError(file, where, std::string("missing \"") + key + "\"");
    if (!j[key].is_number_integer()) throw InputError(file, where, std::string("\"") + key + "\" must be an integer");
    const auto v = j[key].get<std::int64_t>();
    if (v < 1 || v > 16384) throw InputError(file, where, "width and height must be in [1, 16384]");
    (key[0] == 'w' ? c.width : c.height) = int(v);
  }
  if (!j.contains("fov_y_deg")) throw InputError(file, where, "missing \"fov_y_deg\"");
  if (!j["fov_y_deg"].is_number()) throw InputError(file, where, "\"fov_y_deg\" must be a number");
  c.fov_y_deg = j["fov_y_deg"].get<double>();
  c.eye = read_vec3(j, "eye", file, where);
  c.target = read_vec3(j, "target", file, where);
  c.up = read_vec3(j, "up", file, where);
  c.finish(file, where);
  return c;
}

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, at_byte(e.byte), "malformed JSON");
  }
}

Camera read_camera(const std::string& path) { return camera_from_json(read_json_file(path), path, "camera"); }

nlohmann::ordered_json camera_to_json(const Camera& c) {
  nlohmann::ordered_json j;
  j["width"] = c.width;
  j["height"] = c.height;
  j["fov_y_deg"] = c.fov_y_deg;
  j["eye"] = {c.eye.x(), c.eye.y(), c.eye.z()};
  j["target"] = {c.target.x(), c.target.y(), c.target.z()};
  j["up"] = {c.up.x(), c.up.y(), c.up.z()};
  return j;
}

}  // namespace boneless::contours
