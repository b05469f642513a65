// Real data (label `real`): the CMU/cgspeed walk.bvh, whose first frame is a T-pose, mapped onto
// the A-posed MakeHuman body (as `boneless map` does for BVH: joints are interior points, first
// frame, up axis detected). The arms differ in pose, so the fit must take its heading from the
// left/right joint pairs: a quarter turn had put the left hand's joints on the face and the right
// arm's on the back. Every left arm joint must land on the mesh's left, every right one on its
// right, and the spine and head near the surface. The same holds for the legs: the clip stands
// with its feet together, the mesh with them apart, and a plain nearest-vertex snap put both legs'
// joints on one leg (LeftLeg, LeftFoot and LeftToeBase on the right leg); the snap is now
// side-aware. With the skeleton's parents the T-posed arms are swung down onto the A-posed ones
// before the snap, so the hands' joints land on the hands (they snapped to the forearms).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "meshio/mesh_io.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/marker_stream.h"
#include "mocap_io/retarget.h"
#include "eval/fold_count.h"
#include "offline/markers/marker_mapping.h"
#include "solver/decoder.h"
#include "solver/rig.h"
#include "support/test_data.h"
#include "tests/offline/markers/makehuman_body.h"

namespace boneless::markers {
namespace {

TEST(BvhMappingReal, TPoseWalkMapsLeftJointsToTheLeftOfAnAPosedBody) {
  BONELESS_REQUIRE_DATA("bvh/cmu-cgspeed/walk.bvh");
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  // As `boneless map` does: the whole file, mapped onto its 'body' face group.
  const Mesh mesh = read_mesh(test::data_file("human/makehuman_base.obj"));
  const Mesh body = test::makehuman_body(mesh);  // for the side test (same vertices as the group)
  ASSERT_GT(body.vertex_count(), 10000u);
  auto stream = mocap::open_marker_stream(test::data_file("bvh/cmu-cgspeed/walk.bvh"));
  MappingOptions mo;
  mo.interior_points = true;
  mo.target_label = "body";
  mo.markers_up = mocap::detect_up_axis(*stream).vector().cast<float>();
  mo.parents = dynamic_cast<mocap::BvhMarkerStream&>(*stream).marker_parents();
  const mocap::MarkerFrame first = stream->read(0);
  const MappingResult map = map_markers(mesh, stream->labels(), first.positions, first.valid, mo);
  // The T-posed arms are swung down onto the A-posed ones: without the skeleton the hands'
  // joints snapped to the forearms, 28 and 31 % of the height away.
  EXPECT_GE(map.swings.size(), 2u);
  for (const MappedMarker& m : map.markers)
    if (m.name == "LeftHand" || m.name == "RightHand") EXPECT_LT(m.distance, 0.06f * map.height) << m.name;
  ASSERT_EQ(map.markers.size(), 31u);
  // Each left/right pair judged here from the mesh (its left is +X): the left joint's vertex lies
  // left of the right one's, every one of the 12 pairs (the hip joints included: they coincide
  // with Hips in the clip, but the side-aware snap puts each on its own side).
  const auto pairs = side_pairs(stream->labels());
  std::size_t right = 0;
  for (const auto& [l, r] : pairs) {
    const float lx = mesh.positions[map.markers[l].vertex].x(), rx = mesh.positions[map.markers[r].vertex].x();
    EXPECT_GT(lx, rx) << map.markers[l].name << " / " << map.markers[r].name;
    right += lx > rx;
  }
  std::printf("walk.bvh: %zu left/right pairs, %zu on their sides (judged from the mesh); the fit's own count %zu of %zu\n",
              pairs.size(), right, map.side_pairs_correct, map.side_pairs);
  EXPECT_EQ(pairs.size(), 12u);
  EXPECT_EQ(map.side_pairs, pairs.size());
  // The fit counts on the clip's own points at the chosen heading, before the snap: the clip
  // stands with its feet together and its hip joints on the pelvis' centre, so some pairs are
  // barely apart there (10 of 12 on 2026-12-21). Held at that; chance would be 6.
  EXPECT_GE(map.side_pairs_correct, 10u);

  // The mesh's left is +X (MakeHuman faces +Z with +Y up); its midline is the centre of the box.
  const BoundingBox box = bounding_box(body.positions);
  const float mid = box.center().x();
  const float height = box.max.y() - box.min.y();
  std::size_t arm_joints = 0, leg_joints = 0;
  for (const MappedMarker& m : map.markers) {
    ASSERT_TRUE(m.used) << m.name;
    const std::string& n = m.name;
    const bool arm = n.find("Arm") != std::string::npos || n.find("Hand") != std::string::npos ||
                     n.find("Finger") != std::string::npos || n.find("Thumb") != std::string::npos;
    const float x = mesh.positions[m.vertex].x() - mid;  // m.vertex is a file vertex id
    const bool leg = n.find("Leg") != std::string::npos || n.find("Foot") != std::string::npos ||
                     n.find("Toe") != std::string::npos || n.find("HipJoint") != std::string::npos;
    const bool left = n.rfind("Left", 0) == 0 || n == "LThumb" || n == "LHipJoint";
    if (arm || leg) {
      arm_joints += arm;
      leg_joints += leg;
      // The hip joints sit on the pelvis' centre (zero offset from Hips): the right side is all
      // that can be asked of them.
      const float margin = n.find("HipJoint") != std::string::npos ? 0.0f : 0.02f * height;
      EXPECT_GT(left ? x : -x, margin) << n << " landed on the wrong side (x " << x << ")";
    }
    const bool axial = n == "Hips" || n.find("Spine") != std::string::npos || n.find("Neck") != std::string::npos ||
                       n == "Head" || n == "LowerBack";
    if (axial) {
      EXPECT_LT(m.distance, 0.05f * height) << n;
    }
  }
  EXPECT_EQ(arm_joints, 12u);
  EXPECT_EQ(leg_joints, 10u);
}

// The walk played on the baked body as `boneless play` does for BVH (mocap::bind_to_skin, the
// alignment on the closest 60 %), against joint centres as plain targets on the same rig: the
// skin points fold fewer triangles (local-frame count, every 3rd frame). Both figures are printed;
// neither is zero: the clip starts in a T-pose, so the A-posed body is pulled into it, and the arm
// joints, mapped a T-pose away from their vertices, stay joint-centre targets.
TEST(BvhMappingReal, SkinPointsFoldLessThanJointCentres) {
  BONELESS_REQUIRE_DATA("bvh/cmu-cgspeed/walk.bvh");
  BONELESS_REQUIRE_DATA("human/makehuman_base.obj");
  const Mesh body = test::makehuman_body(read_mesh(test::data_file("human/makehuman_base.obj")));
  auto mean_folds = [&](bool skin) {
    mocap::BvhMarkerStream stream(test::data_file("bvh/cmu-cgspeed/walk.bvh"));
    MappingOptions mo;
    mo.interior_points = true;
    mo.markers_up = mocap::detect_up_axis(stream).vector().cast<float>();
    mo.parents = stream.marker_parents();
    const mocap::MarkerFrame first = stream.read(0);
    const MappingResult map = map_markers(body, stream.labels(), first.positions, first.valid, mo);
    std::vector<MarkerBinding> rig_markers;
    std::vector<mocap::MarkerAnchor> clip_markers;
    for (const MappedMarker& m : map.markers) {
      rig_markers.push_back({m.name, m.vertex});
      clip_markers.push_back({m.name, body.positions[m.vertex]});
    }
    solver::BakeOptions bo;
    bo.threads = 2;
    auto rig = std::make_shared<const solver::Rig>(solver::bake_rig(body, rig_markers, bo));
    mocap::RetargetOptions ro;
    ro.align_keep = 0.6;
    if (skin) clip_markers = mocap::bind_to_skin(stream, std::move(clip_markers), ro);
    mocap::Retargeter retarget(stream, clip_markers, ro);
    solver::DecoderSettings ds;
    ds.threads = 2;
    solver::Decoder decoder(rig, ds);
    const eval::FoldCounter folds(body.positions, body.triangles);
    mocap::RetargetFrame frame;
    std::size_t total = 0, frames = 0;
    for (std::int64_t f = 0; f < retarget.frame_count(); f += 3, ++frames) {
      retarget.read(f, frame);
      EXPECT_FALSE(decoder.decode(frame.targets, frame.valid).fell_back) << "frame " << f;
      total += folds.inverted(decoder.positions()).size();
    }
    return double(total) / double(frames);
  };
  const double joints = mean_folds(false), skin = mean_folds(true);
  std::printf("walk.bvh on the MakeHuman body: inverted triangles per frame, joint centres %.1f, skin points %.1f\n",
              joints, skin);
  EXPECT_LT(skin, 0.85 * joints);
}

}  // namespace
}  // namespace boneless::markers
