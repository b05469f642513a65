// Marker mapping on the generated humanoid: its named landmark markers, moved into another frame
// (rotated so that z is up, turned, scaled to millimetres, translated), must map back onto the
// landmark vertices; a walking frame maps close to them; flags and errors behave.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cctype>
#include <cstdio>
#include <set>

#include "core/error.h"
#include "assets/humanoid.h"
#include "assets/shapes.h"
#include "offline/markers/marker_mapping.h"

namespace boneless::markers {
namespace {

const Mesh& humanoid() {
  static const Mesh m = make_humanoid(8000);
  return m;
}

struct Moved {
  std::vector<std::string> names;
  std::vector<Vec3f> points;
};

// Markers in a mocap-like frame: Z up, facing `heading` degrees, millimetres, offset.
Moved move(const std::vector<Vec3f>& model, double heading) {
  Moved m;
  for (const auto& l : humanoid_landmark_points()) m.names.push_back(l.name);
  const Eigen::Matrix3f y_to_z = Eigen::AngleAxisf(float(M_PI / 2), Vec3f::UnitX()).toRotationMatrix();
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(float(heading * M_PI / 180), Vec3f::UnitZ()).toRotationMatrix();
  for (const Vec3f& p : model) m.points.push_back(1000.0f * (turn * (y_to_z * p)) + Vec3f(2500, -800, 12));
  return m;
}

TEST(MarkerMapping, RecoversLandmarkVerticesFromAMovedRestFrame) {
  const Mesh& h = humanoid();
  const auto landmarks = humanoid_landmarks(h);
  std::vector<Vec3f> rest;
  for (const auto& l : humanoid_landmark_points()) rest.push_back(l.rest);
  for (double heading : {0.0, 137.0, 250.0}) {
    const Moved mv = move(rest, heading);
    const MappingResult r = map_markers(h, mv.names, mv.points, {});
    ASSERT_EQ(r.markers.size(), landmarks.size());
    EXPECT_NEAR(r.scale, 0.001, 0.0001) << heading;
    std::size_t exact = 0;
    double mean_off = 0;
    for (std::size_t k = 0; k < landmarks.size(); ++k) {
      const MappedMarker& m = r.markers[k];
      ASSERT_TRUE(m.used);
      const float off = (h.positions[m.vertex] - h.positions[landmarks[k].second]).norm();
      EXPECT_LT(off, 0.03f) << m.name << " heading " << heading;
      exact += m.vertex == landmarks[k].second;
      mean_off += off / double(landmarks.size());
      EXPECT_FALSE(m.too_far) << m.name;
    }
    // The markers float about 1 cm off the skin, so the nearest vertex after the fit is often a
    // neighbour of the landmark vertex (vertex spacing is about 2 cm here).
    EXPECT_GE(exact, landmarks.size() * 4 / 10) << heading;
    EXPECT_LT(mean_off, 0.015) << heading;
    EXPECT_EQ(r.side_pairs, 17u);
    EXPECT_EQ(r.side_pairs_correct, 17u);
    std::set<std::uint32_t> distinct;
    for (const auto& m : r.markers) distinct.insert(m.vertex);
    EXPECT_EQ(distinct.size(), r.markers.size());
    EXPECT_LT(r.rms, 0.03);
  }
}

// Measured 2026-12-21 (printed): the walking frame's markers land on average 3.1 cm from their
// landmark vertex, 28 of 40 within 3 cm, the farthest the swinging right toe (28 cm: the limbs
// swing in the walk while the mesh stands, so a swung foot cannot land on its landmark). Bounded
// at twice the mean, 25 of 40 within 3 cm, and 35 cm (was: 80 % within 8 cm).
constexpr float kWalkMean = 0.031f, kWalkMax = 0.35f;
constexpr std::size_t kWalkWithin3cm = 25;

TEST(MarkerMapping, WalkingFrameMapsNearTheLandmarks) {
  const Mesh& h = humanoid();
  const auto landmarks = humanoid_landmarks(h);
  const Moved mv = move(humanoid_walk_markers(0.0), 60.0);
  const MappingResult r = map_markers(h, mv.names, mv.points, {});
  float mean = 0, worst = 0;
  std::string worst_name;
  std::size_t within_3cm = 0;
  for (std::size_t k = 0; k < landmarks.size(); ++k) {
    const float d = (h.positions[r.markers[k].vertex] - h.positions[landmarks[k].second]).norm();
    mean += d / float(landmarks.size());
    within_3cm += d < 0.03f;
    if (d > worst) worst = d, worst_name = landmarks[k].first;
  }
  std::printf("walking frame: landmark offset mean %.4f m, max %.4f m (%s), %zu of %zu within 3 cm; side pairs %zu of %zu\n",
              mean, worst, worst_name.c_str(), within_3cm, landmarks.size(), r.side_pairs_correct, r.side_pairs);
  EXPECT_LT(mean, 2 * kWalkMean);
  EXPECT_GE(within_3cm, kWalkWithin3cm);
  EXPECT_LT(worst, kWalkMax) << worst_name;
  // Every left/right pair lands on its own side, walking or not.
  EXPECT_EQ(r.side_pairs, 17u);
  EXPECT_EQ(r.side_pairs_correct, r.side_pairs);
}

TEST(MarkerMapping, SidePairsFromNames) {
  const std::vector<std::string> names = {"Male:LFHD", "Male:RFHD", "LeftArm", "RightArm", "lfemur", "rfemur",
                                          "l_knee",    "r_knee",    "STRN",    "Lonely",   "lowerback", "C7"};
  const auto pairs = side_pairs(names);
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_EQ(pairs[0], (std::pair<std::size_t, std::size_t>{0, 1}));
  EXPECT_EQ(pairs[1], (std::pair<std::size_t, std::size_t>{2, 3}));
  EXPECT_EQ(pairs[2], (std::pair<std::size_t, std::size_t>{4, 5}));
  EXPECT_EQ(pairs[3], (std::pair<std::size_t, std::size_t>{6, 7}));
}

TEST(MarkerMapping, SideLabelsDecideFrontFromBack) {
  // Mirror the names (every L marker called R and back): the best fit must now face the other
  // way, so that the "left" markers still land on the mesh's left.
  const Mesh& h = humanoid();
  std::vector<Vec3f> rest;
  for (const auto& l : humanoid_landmark_points()) rest.push_back(l.rest);
  Moved mv = move(rest, 0.0);
  for (std::string& n : mv.names)
    if (n.size() > 1 && (n[0] == 'L' || n[0] == 'R') && std::isupper(static_cast<unsigned char>(n[1])))
      n[0] = n[0] == 'L' ? 'R' : 'L';
  const MappingResult r = map_markers(h, mv.names, mv.points, {});
  EXPECT_EQ(r.side_pairs_correct, r.side_pairs);
  const std::size_t head = 0;  // HEAD stays on the head either way
  EXPECT_GT(h.positions[r.markers[head].vertex].y(), 1.7f);
  // Facing the other way, a front marker (STRN, index 8) lands on the back (z < 0).
  EXPECT_LT(h.positions[r.markers[8].vertex].z(), 0.0f);
  MappingOptions no_sides;
  no_sides.use_side_labels = false;
  const MappingResult plain = map_markers(h, mv.names, mv.points, {}, no_sides);
  EXPECT_EQ(plain.side_pairs, 0u);
  EXPECT_GT(h.positions[plain.markers[8].vertex].z(), 0.0f);  // the geometric fit alone faces front
}

TEST(MarkerMapping, InvalidMarkersAreLeftOutAndFarOnesFlagged) {
  const Mesh& h = humanoid();
  std::vector<Vec3f> rest;
  for (const auto& l : humanoid_landmark_points()) rest.push_back(l.rest);
  Moved mv = move(rest, 30.0);
  std::vector<std::uint8_t> valid(mv.points.size(), 1);
  valid[3] = 0;
  mv.points[5] += Vec3f(0, 0, 0) + 1000.0f * Vec3f(0.4f, 0.4f, 0);  // a stray marker 0.57 m out
  const MappingResult r = map_markers(h, mv.names, mv.points, valid);
  EXPECT_FALSE(r.markers[3].used);
  EXPECT_EQ(r.markers[3].vertex, kInvalidIndex);
  EXPECT_TRUE(r.markers[5].too_far);
  EXPECT_FALSE(r.warnings.empty());
  // Two markers at the same place: one of them is moved to another vertex and flagged.
  Moved dup = move(rest, 0.0);
  dup.points[1] = dup.points[0];
  const MappingResult r2 = map_markers(h, dup.names, dup.points, {});
  EXPECT_NE(r2.markers[0].vertex, r2.markers[1].vertex);
  EXPECT_TRUE(r2.markers[0].shared_vertex || r2.markers[1].shared_vertex);
}

TEST(MarkerMapping, RejectsTooFewMarkersAndMismatchedSizes) {
  const Mesh& h = humanoid();
  std::vector<std::string> names = {"a", "b"};
  std::vector<Vec3f> pts = {Vec3f(0, 0, 0), Vec3f(0, 1, 0)};
  EXPECT_THROW(map_markers(h, names, pts, {}), InputError);
  names.push_back("c");
  EXPECT_THROW(map_markers(h, names, pts, {}), InputError);
  pts.push_back(Vec3f(std::nanf(""), 0, 0));
  EXPECT_THROW(map_markers(h, names, pts, {}), InputError);
  EXPECT_THROW(map_markers(Mesh{}, names, pts, {}), InputError);
}

TEST(MarkerMapping, DetectsUpAxis) {
  std::vector<Vec3f> rest;
  for (const auto& l : humanoid_landmark_points()) rest.push_back(l.rest);
  EXPECT_EQ(detect_markers_up(rest), Vec3f(0, 1, 0));
  const Moved mv = move(rest, 0.0);
  EXPECT_EQ(detect_markers_up(mv.points), Vec3f(0, 0, 1));
  std::vector<Vec3f> flipped;
  for (const Vec3f& p : rest) flipped.push_back(-p);
  EXPECT_EQ(detect_markers_up(flipped), Vec3f(0, -1, 0));
}

}  // namespace
}  // namespace boneless::markers
