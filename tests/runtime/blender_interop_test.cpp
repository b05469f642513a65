// Interop with Blender (Debian's `blender`, headless): our MDD and PC2 caches through Blender's
// Mesh Cache modifier on the rest mesh we write beside them, and our glTF morph-target animation
// through Blender's glTF importer, read back at two frames and compared with what we wrote, to
// 1e-5 of the bounding-box diagonal. Label `interop`; skipped (saying so) without blender.
// Blender cannot import the USD output: Debian builds it without USD (checked in the script).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "meshio/obj_io.h"
#include "runtime/animation_writer.h"
#include "support/run_command.h"

namespace boneless::runtime {
namespace {

namespace fs = std::filesystem;

// A tube of rings x segments with UVs; frame f bends and twists it.
Mesh tube() {
  Mesh m;
  const int rings = 12, segments = 16;
  for (int h = 0; h < rings; ++h)
    for (int s = 0; s < segments; ++s) {
      const float a = 2.0f * std::numbers::pi_v<float> * float(s) / float(segments);
      m.positions.emplace_back(0.3f * std::cos(a), 0.2f * float(h), 0.3f * std::sin(a));
      m.uvs.emplace_back(float(s) / float(segments), float(h) / float(rings - 1));
    }
  for (int h = 0; h + 1 < rings; ++h)
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = std::uint32_t(h * segments + s), b = std::uint32_t(h * segments + (s + 1) % segments);
      m.triangles.push_back(Tri{a, a + segments, b});
      m.triangles.push_back(Tri{b, a + segments, b + segments});
    }
  return m;
}

std::vector<Vec3f> frame(const Mesh& m, int f) {
  std::vector<Vec3f> p = m.positions;
  for (Vec3f& v : p) {
    const float t = 0.05f * float(f) * v.y();
    v = Vec3f(v.x() * std::cos(t) - v.z() * std::sin(t) + 0.1f * float(f) * v.y() * v.y(), v.y(),
              v.x() * std::sin(t) + v.z() * std::cos(t));
  }
  return p;
}

std::vector<Vec3f> read_points(const fs::path& path) {
  std::ifstream in(path);
  std::vector<Vec3f> out;
  float x, y, z;
  while (in >> x >> y >> z) out.emplace_back(x, y, z);
  return out;
}

TEST(BlenderInterop, CachesAndGltfReadBackInBlender) {
  if (test::run_command("command -v blender").exit_code != 0) GTEST_SKIP() << "blender not installed (Debian package blender)";
  const fs::path dir = fs::temp_directory_path() / ("boneless_blender_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Mesh m = tube();
  const int frames = 24, fps = 24, a = 5, b = 17;
  write_obj(m, dir / "anim.obj");
  for (const char* ext : {"pc2", "mdd", "glb"}) {
    AnimationOptions o;
    o.fps = fps;
    o.frame_count = frames;
    auto w = open_animation_writer(dir / (std::string("anim.") + ext), m, o);
    for (int f = 0; f < frames; ++f) w->write_frame(frame(m, f));
    w->close();
  }
  const std::string script = std::string(BONELESS_TEST_SOURCE_DIR) + "/blender_roundtrip.py";
  const auto r = test::run_command("blender -b --factory-startup --python '" + script + "' -- '" + dir.string() + "' " +
                                   std::to_string(fps) + " " + std::to_string(a) + " " + std::to_string(b));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  ASSERT_NE(r.out.find("boneless-interop: done"), std::string::npos) << r.out << r.err;
  const BoundingBox box = bounding_box(frame(m, b));
  const float diagonal = box.diagonal();
  for (const char* format : {"pc2", "mdd", "glb"}) {
    const std::vector<Vec3f> got = read_points(dir / (std::string("blender_") + format + ".txt"));
    ASSERT_EQ(got.size(), 2 * m.vertex_count()) << format;
    float worst = 0;
    for (int k = 0; k < 2; ++k) {
      const std::vector<Vec3f> want = frame(m, k == 0 ? a : b);
      for (std::size_t v = 0; v < want.size(); ++v)
        worst = std::max(worst, (got[std::size_t(k) * want.size() + v] - want[v]).norm());
    }
    std::printf("%s through Blender: worst vertex %.3g of the diagonal\n", format, double(worst / diagonal));
    EXPECT_LT(worst, 1e-5f * diagonal) << format;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace boneless::runtime
