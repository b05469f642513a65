// Contour fitting (dissertation chapter 8) on meshes built in code: the silhouette of a sphere,
// Viterbi on a hand-made HMM, a sphere fitted to an ellipse, file validation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "assets/shapes.h"
#include "core/error.h"
#include "core/halfedge.h"
#include "offline/contours/contours_io.h"
#include "offline/contours/fit.h"
#include "offline/contours/silhouette.h"
#include "offline/contours/viterbi.h"

namespace boneless::contours {
namespace {

struct TestMesh {
  std::vector<Vec3d> positions;
  std::vector<Tri> triangles;
};

TestMesh sphere(int subdivisions, double radius) {
  const Mesh m = make_icosphere(subdivisions, float(radius));
  TestMesh t;
  for (const Vec3f& p : m.positions) t.positions.push_back(p.cast<double>());
  t.triangles = m.triangles;
  return t;
}

Camera camera_at(double distance) {
  Camera c;
  c.width = 512;
  c.height = 512;
  c.fov_y_deg = 30;
  c.eye = Vec3d(0, 0, distance);
  c.target = Vec3d::Zero();
  c.up = Vec3d::UnitY();
  c.finish();
  return c;
}

TEST(Silhouette, SphereIsACircleOfTheRightRadius) {
  const TestMesh s = sphere(4, 1.0);  // 2562 vertices
  const Camera cam = camera_at(4.0);
  const HalfedgeMesh mesh(s.positions.size(), s.triangles);
  const Silhouette sil = extract_silhouette(s.positions, s.triangles, mesh, cam);
  ASSERT_FALSE(sil.vertices.empty());
  // A sphere of radius r seen from distance d: the rim's cone has half-angle asin(r / d), so the
  // circle's radius in pixels is f tan(asin(r / d)) = f r / sqrt(d^2 - r^2).
  const double expected = cam.focal * 1.0 / std::sqrt(16.0 - 1.0);
  const Vec2d centre(256, 256);
  double sum = 0.0;
  std::vector<double> angles;
  for (std::uint32_t v : sil.vertices) {
    const Vec2d p = cam.project(s.positions[v]) - centre;
    const double r = p.norm();
    EXPECT_GT(r, 0.98 * expected);
    EXPECT_LT(r, 1.0 + 1e-6 + expected);
    sum += r;
    angles.push_back(std::atan2(p.y(), p.x()));
  }
  EXPECT_NEAR(sum / double(sil.vertices.size()), expected, 0.01 * expected);
  // The whole circle: no angular gap wider than 10 degrees, and one closed chain around it.
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2 * std::numbers::pi - angles.back();
  for (std::size_t k = 1; k < angles.size(); ++k) gap = std::max(gap, angles[k] - angles[k - 1]);
  EXPECT_LT(gap, 10.0 * std::numbers::pi / 180.0);
  std::size_t longest = 0;
  for (const auto& c : sil.chains) longest = std::max(longest, c.size());
  EXPECT_GT(double(longest), 0.8 * double(sil.vertices.size()));
}

TEST(Silhouette, NothingWhenTheCameraLooksAway) {
  const TestMesh s = sphere(2, 1.0);
  Camera cam = camera_at(4.0);
  cam.target = Vec3d(0, 0, 8);  // looking away from the sphere
  cam.finish();
  const HalfedgeMesh mesh(s.positions.size(), s.triangles);
  EXPECT_TRUE(extract_silhouette(s.positions, s.triangles, mesh, cam).vertices.empty());
}

TEST(Silhouette, HiddenRimIsNotVisible) {
  // A small sphere right behind a big one: its rim projects inside the big one's disc.
  TestMesh big = sphere(3, 1.0), small = sphere(3, 0.3);
  const std::uint32_t offset = std::uint32_t(big.positions.size());
  for (Vec3d p : small.positions) big.positions.push_back(p + Vec3d(0, 0, -2.0));
  for (Tri t : small.triangles) big.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const HalfedgeMesh mesh(big.positions.size(), big.triangles);
  const Silhouette sil = extract_silhouette(big.positions, big.triangles, mesh, camera_at(4.0));
  ASSERT_FALSE(sil.vertices.empty());
  for (std::uint32_t v : sil.vertices) EXPECT_LT(v, offset) << "a vertex of the hidden sphere is on the silhouette";
}

TEST(Viterbi, ClassicExampleHasItsKnownOptimum) {
  // The textbook HMM (states Healthy, Fever; observations normal, cold, dizzy): start 0.6 / 0.4,
  // transitions H->H 0.7, H->F 0.3, F->H 0.4, F->F 0.6; emissions H: 0.5 0.4 0.1, F: 0.1 0.3 0.6.
  // The most likely state sequence is Healthy, Healthy, Fever with probability 0.01512.
  const double start[2] = {0.6, 0.4};
  const double trans[2][2] = {{0.7, 0.3}, {0.4, 0.6}};
  const double emit[2][3] = {{0.5, 0.4, 0.1}, {0.1, 0.3, 0.6}};
  const int obs[3] = {0, 1, 2};
  std::vector<std::vector<double>> e(3, std::vector<double>(2));
  for (int t = 0; t < 3; ++t)
    for (int s = 0; s < 2; ++s) e[t][s] = std::log(emit[s][obs[t]]) + (t == 0 ? std::log(start[s]) : 0.0);
  const ViterbiResult r = viterbi(e, [&](std::size_t, std::uint32_t a, std::uint32_t b) { return std::log(trans[a][b]); });
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path[0], 0u);
  EXPECT_EQ(r.path[1], 0u);
  EXPECT_EQ(r.path[2], 1u);
  EXPECT_NEAR(std::exp(r.log_probability), 0.01512, 1e-9);
}

TEST(Viterbi, AgreesWithExhaustiveSearchOnRaggedTrellis) {
  // Candidates per observation 3, 1, 4, 2, 3; log values from a fixed formula.
  const std::vector<std::size_t> counts = {3, 1, 4, 2, 3};
  std::vector<std::vector<double>> e(counts.size());
  for (std::size_t t = 0; t < counts.size(); ++t)
    for (std::size_t c = 0; c < counts[t]; ++c) e[t].push_back(-std::fmod(0.37 * double(t * 7 + c * 3) + 0.11, 1.3));
  auto trans = [](std::size_t t, std::uint32_t a, std::uint32_t b) {
    return -std::fmod(0.53 * double(t + 2 * a + 5 * b) + 0.07, 1.1);
  };
  double best = -1e300;
  std::vector<std::uint32_t> best_path, path(counts.size());
  std::function<void(std::size_t, double)> search = [&](std::size_t t, double acc) {
    if (t == counts.size()) {
      if (acc > best) {
        best = acc;
        best_path = path;
      }
      return;
    }
    for (std::uint32_t c = 0; c < counts[t]; ++c) {
      path[t] = c;
      search(t + 1, acc + e[t][c] + (t > 0 ? trans(t, path[t - 1], c) : 0.0));
    }
  };
  search(0, 0.0);
  const ViterbiResult r = viterbi(e, trans);
  EXPECT_EQ(r.path, best_path);
  EXPECT_NEAR(r.log_probability, best, 1e-12);
}

// An ellipse in the image around the sphere's projected centre.
ContourSet ellipse_contours(const Camera& cam, double rx, double ry, int points) {
  ContourSet set;
  set.camera = cam;
  Contour c;
  c.closed = true;
  for (int k = 0; k < points; ++k) {
    const double a = 2 * std::numbers::pi * k / points;
    c.points.emplace_back(256 + rx * std::cos(a), 256 + ry * std::sin(a));
  }
  set.contours.push_back(c);
  return set;
}

TEST(Fit, SphereMovesTowardAnEllipse) {
  const TestMesh s = sphere(4, 1.0);  // 2562 vertices
  const Camera cam = camera_at(4.0);
  const double r = cam.focal / std::sqrt(15.0);  // about 246 px
  FitView view;
  view.contours = ellipse_contours(cam, 1.15 * r, 0.9 * r, 180);
  FitOptions options;
  options.max_rounds = 2;
  const FitResult fit = fit_contours(s.positions, s.triangles, std::span<const FitView>(&view, 1), options);
  ASSERT_EQ(fit.distance.size(), 1u);
  // Wider in x and flatter in y than the sphere, as the ellipse is.
  double max_x = 0, max_y = 0;
  for (const Vec3d& p : fit.positions) {
    ASSERT_TRUE(p.allFinite());
    const Vec2d q = cam.project(p) - Vec2d(256, 256);
    max_x = std::max(max_x, std::abs(q.x()));
    max_y = std::max(max_y, std::abs(q.y()));
  }
  EXPECT_GT(max_x, 1.08 * r);
  EXPECT_LT(max_x, 1.25 * r);
  EXPECT_LT(max_y, 0.95 * r);
  EXPECT_GT(max_y, 0.85 * r);
  EXPECT_GT(fit.rounds.front().matched, fit.rounds.front().samples / 2);
}

TEST(Fit, CameraSeeingNothingIsAnInputError) {
  const TestMesh s = sphere(2, 1.0);
  Camera cam = camera_at(4.0);
  cam.eye = Vec3d(0, 0, -4);
  cam.target = Vec3d(0, 0, -8);
  cam.finish();
  FitView view;
  view.contours = ellipse_contours(cam, 100, 80, 40);
  EXPECT_THROW(fit_contours(s.positions, s.triangles, std::span<const FitView>(&view, 1)), InputError);
}

TEST(Files, ContoursRoundTripAndValidation) {
  ContourSet set = ellipse_contours(camera_at(4.0), 100, 50, 12);
  set.contours[0].vertices.assign(12, 7);
  const ContourSet back = contours_from_json(nlohmann::json::parse(contours_to_json(set).dump()), "c.json");
  ASSERT_EQ(back.contours.size(), 1u);
  ASSERT_EQ(back.contours[0].points.size(), 12u);
  EXPECT_TRUE(back.contours[0].closed);
  EXPECT_EQ(back.contours[0].vertices, set.contours[0].vertices);
  for (std::size_t k = 0; k < 12; ++k) EXPECT_LT((back.contours[0].points[k] - set.contours[0].points[k]).norm(), 1e-3);
  EXPECT_EQ(back.camera.eye, set.camera.eye);

  auto doc = nlohmann::json::parse(contours_to_json(set).dump());
  auto two = doc;
  two["contours"][0]["points"] = {{1, 1}, {2, 2}};
  EXPECT_THROW(contours_from_json(two, "c.json"), InputError);
  auto off = doc;
  off["contours"][0]["points"][3] = {600, 20};
  try {
    contours_from_json(off, "c.json");
    FAIL() << "a point off the image was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("off the"), std::string::npos) << e.what();
  }
  auto cam = doc;
  cam["camera"]["fov_y_deg"] = 180;
  EXPECT_THROW(contours_from_json(cam, "c.json"), InputError);
  cam = doc;
  cam["camera"]["up"] = {0, 0, 1};  // parallel to the viewing direction
  EXPECT_THROW(contours_from_json(cam, "c.json"), InputError);
  cam = doc;
  cam["camera"]["target"] = cam["camera"]["eye"];
  EXPECT_THROW(contours_from_json(cam, "c.json"), InputError);

  const auto f = nlohmann::json::parse(R"({"pairs": [[3, [10, 20]], [5, [30.5, 40]]]})");
  const auto pairs = features_from_json(f, "f.json", 10, set.camera);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].vertex, 5u);
  EXPECT_THROW(features_from_json(f, "f.json", 4, set.camera), InputError);  // vertex 5 >= 4
  EXPECT_THROW(features_from_json(nlohmann::json::parse(R"({"pairs": [[1, [10, 900]]]})"), "f.json", 10, set.camera),
               InputError);
}

}  // namespace
}  // namespace boneless::contours
