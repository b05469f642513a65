// `boneless map` run as a user runs it, on a generated humanoid and a C3D clip written here (no
// shared data needed): `--scan N` keeps the best-fitting of N evenly spaced frames and records
// it; `--frame K` overrides the scan; the `--png` preview, decoded here with stb_image, shows the
// mesh where its vertices project and a dot of the right colour (green, red when flagged) at
// every mapped marker's vertex, in both panels.
#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "meshio/mesh_io.h"
#include "mocap_io/c3d_writer.h"
#include "support/run_command.h"

namespace boneless {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::run_command;

const std::string kExe = BONELESS_EXE;

// The clip's frames: 10 at 60 Hz. Frame 5 is the rest pose of the landmarks (what the mesh
// stands in), frame 6 the same with one marker 0.5 m off (it must be flagged), the others the
// walk, whose swinging limbs fit the standing mesh worse. --scan 5 tries frames 1, 3, 5, 7, 9.
constexpr std::int64_t kFrames = 10, kRestFrame = 5, kStrayFrame = 6;
constexpr std::size_t kStray = 12;  // a marker index

struct Scene {
  fs::path dir, mesh, clip;
  Mesh humanoid;
  std::vector<std::pair<std::string, std::uint32_t>> landmarks;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene s;
    s.dir = fs::temp_directory_path() / ("boneless_map_" + std::to_string(::getpid()));
    fs::create_directories(s.dir);
    s.mesh = s.dir / "h.ply";
    s.clip = s.dir / "c.c3d";
    s.humanoid = make_humanoid(6000);
    s.landmarks = humanoid_landmarks(s.humanoid);
    write_mesh(s.humanoid, s.mesh);
    mocap::C3dWriteSpec spec;
    spec.rate = 60;
    for (const auto& m : humanoid_landmark_points()) spec.labels.push_back(m.name);
    // Z up, millimetres, turned and moved: the mapper must undo all of it.
    const Eigen::Matrix3f y_to_z = Eigen::AngleAxisf(float(M_PI / 2), Vec3f::UnitX()).toRotationMatrix();
    const Eigen::Matrix3f turn = Eigen::AngleAxisf(float(40 * M_PI / 180), Vec3f::UnitZ()).toRotationMatrix();
    mocap::write_c3d(s.clip, spec, kFrames, [&](std::int64_t k, mocap::C3dFrame& f) {
      std::vector<Vec3f> m;
      if (k == kRestFrame || k == kStrayFrame) {
        for (const auto& l : humanoid_landmark_points()) m.push_back(l.rest);
        if (k == kStrayFrame) m[kStray] += Vec3f(0.35f, 0.0f, 0.35f);
      } else {
        m = humanoid_walk_markers(0.25 + 0.05 * double(k));
      }
      f.xyz.resize(m.size());
      f.valid.assign(m.size(), 1);
      for (std::size_t i = 0; i < m.size(); ++i) f.xyz[i] = 1000.0f * (turn * (y_to_z * m[i])) + Vec3f(2500, -800, 12);
    });
    return s;
  }();
  return s;
}

struct MapFile {
  std::int64_t align_frame = -1;
  std::vector<std::pair<std::string, std::uint32_t>> markers;
};

MapFile read_map(const fs::path& p) {
  const nlohmann::json j = nlohmann::json::parse(test::read_text(p));
  MapFile m;
  m.align_frame = j.value("align_frame", std::int64_t(-1));
  for (const auto& e : j["markers"]) m.markers.push_back({e["name"].get<std::string>(), e["vertex"].get<std::uint32_t>()});
  return m;
}

// Mean distance from each mapped vertex to its landmark vertex (metres).
double mean_landmark_offset(const Scene& s, const MapFile& m) {
  EXPECT_EQ(m.markers.size(), s.landmarks.size());
  double sum = 0;
  for (std::size_t k = 0; k < m.markers.size() && k < s.landmarks.size(); ++k) {
    EXPECT_EQ(m.markers[k].first, s.landmarks[k].first);
    sum += (s.humanoid.positions[m.markers[k].second] - s.humanoid.positions[s.landmarks[k].second]).norm();
  }
  return sum / double(std::max<std::size_t>(m.markers.size(), 1));
}

TEST(CliMap, ScanKeepsTheBestFittingFrameAndRecordsIt) {
  const Scene& s = scene();
  const fs::path plain = s.dir / "plain.json", scanned = s.dir / "scan.json", fixed = s.dir / "fixed.json";
  const std::string args = " " + quote(s.mesh) + " " + quote(s.clip) + " -o ";
  auto a = run_command(kExe + " map" + args + quote(plain));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  auto b = run_command(kExe + " map" + args + quote(scanned) + " --scan 5");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  auto c = run_command(kExe + " map" + args + quote(fixed) + " --scan 5 --frame 3");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const MapFile mp = read_map(plain), ms = read_map(scanned), mf = read_map(fixed);
  // Without --scan: the first frame with every marker valid (a walking one).
  EXPECT_EQ(mp.align_frame, 0);
  // The scan finds the standing frame among 1, 3, 5, 7, 9 and says so.
  EXPECT_EQ(ms.align_frame, kRestFrame);
  EXPECT_NE(b.out.find("fitted on frame 5"), std::string::npos) << b.out;
  // --frame wins over --scan.
  EXPECT_EQ(mf.align_frame, 3);
  // Fitted on the standing frame, the markers land on their landmark vertices (about 1 cm off
  // the skin; vertex spacing about 2 cm), much closer than from the walking frame.
  const double off_scan = mean_landmark_offset(s, ms), off_plain = mean_landmark_offset(s, mp);
  std::printf("mean distance to the landmark vertex: --scan %.4f m, first frame %.4f m\n", off_scan, off_plain);
  EXPECT_LT(off_scan, 0.015);
  EXPECT_LT(off_scan, 0.5 * off_plain);
  // A bad count is one line and exit 2, and nothing is written.
  auto bad = run_command(kExe + " map" + args + quote(s.dir / "bad.json") + " --scan x");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(s.dir / "bad.json"));
}

struct Image {
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;
  std::array<int, 3> at(int x, int y) const {
    const std::size_t i = 3 * (std::size_t(y) * std::size_t(w) + std::size_t(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

Image decode_png(const fs::path& p) {
  Image im;
  int n = 0;
  unsigned char* data = stbi_load(p.string().c_str(), &im.w, &im.h, &n, 3);
  if (!data) return im;
  im.rgb.assign(data, data + std::size_t(im.w) * std::size_t(im.h) * 3);
  stbi_image_free(data);
  return im;
}

// The preview's flat-shaded skin tone, (220, 200, 180) times a shade in [0.25, 1].
bool skin(const std::array<int, 3>& c) {
  if (c[0] < 50 || c[0] > 221) return false;
  const double g = double(c[1]) / c[0], b = double(c[2]) / c[0];
  return std::abs(g - 200.0 / 220.0) < 0.03 && std::abs(b - 180.0 / 220.0) < 0.03;
}
bool green(const std::array<int, 3>& c) { return c == std::array<int, 3>{20, 170, 40}; }
bool red(const std::array<int, 3>& c) { return c == std::array<int, 3>{230, 20, 20}; }

bool colour_near(const Image& im, int x, int y, int radius, bool (*want)(const std::array<int, 3>&)) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int px = x + dx, py = y + dy;
      if (px >= 0 && py >= 0 && px < im.w && py < im.h && dx * dx + dy * dy <= radius * radius && want(im.at(px, py)))
        return true;
    }
  return false;
}

TEST(CliMap, PreviewShowsTheMeshAndEachMarkerWhereItProjects) {
  const Scene& s = scene();
  const fs::path map = s.dir / "stray.json", png = s.dir / "stray.png";
  auto r = run_command(kExe + " map " + quote(s.mesh) + " " + quote(s.clip) + " -o " + quote(map) + " --frame " +
                       std::to_string(kStrayFrame) + " --png " + quote(png));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string stray_name = humanoid_landmark_points()[kStray].name;
  // The CLI flags the stray marker, and only it.
  std::size_t too_far = 0;
  for (std::size_t at = r.out.find("TOO FAR"); at != std::string::npos; at = r.out.find("TOO FAR", at + 1)) ++too_far;
  EXPECT_EQ(too_far, 1u) << r.out;
  const std::size_t line = r.out.find("  " + stray_name + " ");
  ASSERT_NE(line, std::string::npos) << r.out;
  EXPECT_NE(r.out.substr(line, r.out.find('\n', line) - line).find("TOO FAR"), std::string::npos) << r.out;
  const MapFile m = read_map(map);
  ASSERT_EQ(m.markers.size(), s.landmarks.size());

  const Image im = decode_png(png);
  ASSERT_EQ(im.w, 1400);  // two 700 x 1000 panels: front, then the side seen from the left
  ASSERT_EQ(im.h, 1000);
  // The mesh faces +z with +y up: the front panel's screen axes are (+x, +y), the side panel's
  // (-z, +y). Each panel shows the whole mesh scaled uniformly: map model extents onto the
  // skin-coloured pixels' box and check every vertex and marker against that map.
  const BoundingBox box = bounding_box(s.humanoid.positions);
  struct PanelAxes {
    int x0;
    Vec3f right;
  };
  for (const PanelAxes& p : {PanelAxes{0, Vec3f::UnitX()}, PanelAxes{700, -Vec3f::UnitZ()}}) {
    int bx0 = 1 << 30, bx1 = -1, by0 = 1 << 30, by1 = -1;
    std::size_t skin_pixels = 0;
    for (int y = 0; y < im.h; ++y)
      for (int x = p.x0; x < p.x0 + 700; ++x)
        if (skin(im.at(x, y))) {
          ++skin_pixels;
          bx0 = std::min(bx0, x), bx1 = std::max(bx1, x), by0 = std::min(by0, y), by1 = std::max(by1, y);
        }
    ASSERT_GT(skin_pixels, 20000u) << "panel at " << p.x0;
    float amin = 1e30f, amax = -1e30f;
    for (const Vec3f& v : s.humanoid.positions) amin = std::min(amin, v.dot(p.right)), amax = std::max(amax, v.dot(p.right));
    const double height = box.max.y() - box.min.y(), width = amax - amin;
    const double px = double(by1 - by0 + 1) / height;  // pixels per metre, from the height
    // Uniform scale: the width in pixels is the model's width times the same factor.
    EXPECT_NEAR(double(bx1 - bx0 + 1), width * px, 0.03 * width * px + 4) << "panel at " << p.x0;
    // The mesh stands upright in its panel and fills most of its height.
    EXPECT_GT(by1 - by0, 700) << "panel at " << p.x0;
    auto project = [&](const Vec3f& v, int& x, int& y) {
      x = int(std::floor(bx0 + (v.dot(p.right) - amin) * px));
      y = int(std::floor(by0 + (box.max.y() - v.y()) * px));
    };
    // Every vertex projects onto a drawn pixel (skin, or a marker's dot or label over it), give or
    // take the pixel its silhouette vertices sit on the edge of.
    std::size_t on_background = 0;
    for (const Vec3f& v : s.humanoid.positions) {
      int x = 0, y = 0;
      project(v, x, y);
      bool drawn = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          drawn = drawn || im.at(std::clamp(x + dx, p.x0, p.x0 + 699), std::clamp(y + dy, 0, im.h - 1)) !=
                               std::array<int, 3>{245, 245, 245};
      on_background += !drawn;
    }
    EXPECT_LE(on_background, s.humanoid.vertex_count() / 1000) << "panel at " << p.x0;
    // Every marker is a dot at its vertex: red for the flagged stray, green for the others
    // (hidden ones are drawn hollow, so the colour is looked for within the dot's radius).
    for (const auto& [name, vertex] : m.markers) {
      int x = 0, y = 0;
      project(s.humanoid.positions[vertex], x, y);
      const bool flagged = name == stray_name;
      EXPECT_TRUE(colour_near(im, x, y, 7, flagged ? red : green)) << name << " at " << x << "," << y;
      if (!flagged) {
        EXPECT_FALSE(colour_near(im, x, y, 3, red)) << name;
      }
    }
  }
  // Away from the figure the panel is empty: the corners below the title are background.
  EXPECT_EQ(im.at(5, 995), (std::array<int, 3>{245, 245, 245}));
  EXPECT_EQ(im.at(1394, 995), (std::array<int, 3>{245, 245, 245}));
}

}  // namespace
}  // namespace boneless
