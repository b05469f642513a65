// The follow camera (the player's --follow, the demo's framing): the subject's height fills the
// asked fraction of the picture, measured by projecting it with the camera's own matrices, and the
// target eases toward a moving subject without overshooting.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/camera.h"

namespace boneless::runtime {
namespace {

BoundingBox box_at(const Vec3f& centre, float height) {
  BoundingBox b;
  b.extend(centre - Vec3f(0.2f * height, 0.5f * height, 0.1f * height));
  b.extend(centre + Vec3f(0.2f * height, 0.5f * height, 0.1f * height));
  return b;
}

// Fraction of the picture's height between the projections of the box's top and bottom centres.
float screen_height_fraction(const Camera& c, const BoundingBox& b) {
  const Mat4f vp = c.view_projection(16.0f / 9.0f);
  auto ndc_y = [&](const Vec3f& p) {
    const Eigen::Vector4f q = vp * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
    return q.y() / q.w();
  };
  const Vec3f centre = b.center();
  const float top = ndc_y(Vec3f(centre.x(), b.max.y(), centre.z()));
  const float bottom = ndc_y(Vec3f(centre.x(), b.min.y(), centre.z()));
  return std::abs(top - bottom) / 2.0f;  // NDC spans 2
}

TEST(CameraFollow, TheSubjectFillsTheAskedFractionOfThePicture) {
  for (float height : {0.3f, 1.8f, 170.0f}) {
    for (float fill : {0.6f, 0.7f, 0.8f}) {
      Camera c = Camera::framing(box_at(Vec3f::Zero(), height), 0.5f, 0.3f);
      const BoundingBox subject = box_at(Vec3f(3.0f * height, 0.5f * height, -2.0f * height), height);
      c.follow(subject, height, fill, 1.0f);
      EXPECT_LT((c.target - subject.center()).norm(), 1e-4f * height);
      // Pitch 0.3 rad foreshortens the vertical a little: within 5 % of the asked fraction.
      EXPECT_NEAR(screen_height_fraction(c, subject), fill, 0.05f * fill) << height << " " << fill;
      EXPECT_LT(c.near_plane, c.distance - 0.5f * height);
      EXPECT_GT(c.far_plane, c.distance + 0.5f * height);
    }
  }
}

TEST(CameraFollow, EasingConvergesWithoutOvershoot) {
  Camera c;
  c.target = Vec3f::Zero();
  const BoundingBox subject = box_at(Vec3f(10, 0, 0), 1.8f);
  float previous = 10.0f;
  for (int i = 0; i < 40; ++i) {
    c.follow(subject, 1.8f, 0.7f, 0.15f);
    const float gap = (subject.center() - c.target).norm();
    EXPECT_LT(gap, previous);
    EXPECT_GE(c.target.x(), 0.0f);
    EXPECT_LE(c.target.x(), 10.0f);
    previous = gap;
  }
  EXPECT_LT(previous, 0.02f);  // 0.85^40 of 10
  const Camera before = c;
  c.follow(BoundingBox{}, 1.8f);  // nothing to follow: the camera stays
  EXPECT_EQ(c.target, before.target);
  EXPECT_EQ(c.distance, before.distance);
}

}  // namespace
}  // namespace boneless::runtime
