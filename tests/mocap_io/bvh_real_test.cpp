// Staged BVH files: counts against MANIFEST.md and joint world positions of every frame against
// the independent evaluator of bvh_reference.h.
#include <gtest/gtest.h>

#include "bvh_reference.h"
#include "mocap_io/bvh_kinematics.h"
#include "mocap_io/bvh_reader.h"
#include "support/test_data.h"

namespace boneless::mocap {
namespace {

struct Row {
  const char* path;
  std::size_t joints, end_sites, channels;
  std::int64_t frames;
  double frame_time;
  const char* root_channels;
  double root_x_min, root_x_max;  // Xposition range of the root
};

// From MANIFEST.md ("measured" lines). Exception: MANIFEST gives 01_01's root Xposition range as
// [8.185, 10.19]; the file's rows hold [8.1694, 10.2000] (checked with awk over all 2752 rows).
const Row kRows[] = {
    {"bvh/cmu-cgspeed/01_01.bvh", 31, 7, 96, 2752, 0.0083333, "Xposition Yposition Zposition Zrotation Yrotation Xrotation", 8.1694, 10.2},
    {"bvh/cmu-cgspeed/walk.bvh", 31, 7, 96, 344, 0.0083333, "Xposition Yposition Zposition Zrotation Yrotation Xrotation", 9.438, 11.134},
    {"bvh/mocapbank/test_mocapbank.bvh", 19, 5, 60, 455, 0.033333, "Xposition Yposition Zposition Zrotation Xrotation Yrotation", -54.483, -18.0},
};

void PrintTo(const Row& r, std::ostream* os) { *os << r.path; }

class BvhStaged : public ::testing::TestWithParam<Row> {};

TEST_P(BvhStaged, CountsAndWorldPositionsAgree) {
  const Row& m = GetParam();
  BONELESS_REQUIRE_DATA(m.path);
  BvhReader r(test::data_file(m.path));
  const BvhInfo& I = r.info();
  EXPECT_EQ(I.joint_indices().size(), m.joints);
  EXPECT_EQ(I.joints.size() - m.joints, m.end_sites);
  EXPECT_EQ(I.channel_count, m.channels);
  EXPECT_EQ(I.frames, m.frames);
  EXPECT_EQ(I.stated_frames, m.frames);
  EXPECT_NEAR(I.frame_time, m.frame_time, 1e-7);
  std::string rc;
  for (auto c : I.joints[0].channels) rc += (rc.empty() ? "" : " ") + std::string(to_string(c));
  EXPECT_EQ(rc, m.root_channels);
  const reference::Clip ref = reference::parse_file(test::data_file(m.path).string());
  ASSERT_EQ(static_cast<std::int64_t>(ref.rows.size()), I.frames);
  std::vector<double> values;
  std::vector<Vec3d> world;
  double xmin = 1e300, xmax = -1e300, worst = 0;
  for (std::int64_t k = 0; k < I.frames; ++k) {
    r.read_channels(k, values);
    xmin = std::min(xmin, values[0]);
    xmax = std::max(xmax, values[0]);
    joint_world_positions(I, values, world);
    const auto expect = reference::world_positions(ref, static_cast<std::size_t>(k));
    for (std::size_t j = 0; j < world.size(); ++j) worst = std::max(worst, (world[j] - expect[j]).norm());
  }
  EXPECT_LE(worst, 1e-9);
  EXPECT_NEAR(xmin, m.root_x_min, 1e-3);
  EXPECT_NEAR(xmax, m.root_x_max, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Staged, BvhStaged, ::testing::ValuesIn(kRows), [](const auto& info) {
  std::string n = info.param.path;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

}  // namespace
}  // namespace boneless::mocap
