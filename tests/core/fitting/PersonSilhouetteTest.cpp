// The silhouette's distance: zero on the person, growing by the metres between the projection
// and the person, with a gradient that points away from the person.

#include <gtest/gtest.h>

#include "segue/fitting/PersonSilhouette.h"

namespace segue {
namespace {

const Intrinsics kCamera{
    .width = 160, .height = 120, .fx = 131.25, .fy = 131.25, .cx = 79.5, .cy = 59.5};

// A flat 0.4 x 0.8 m person 2 m in front of the camera, a point every centimetre.
PointSet board() {
  std::vector<Eigen::Vector3f> points;
  for (float x = -0.2F; x <= 0.2F; x += 0.01F)
    for (float y = -0.4F; y <= 0.4F; y += 0.01F)
      points.emplace_back(x, y, 2.0F);
  return PointSet::fromPoints(points);
}

TEST(PersonSilhouetteTest, DistanceIsZeroOnThePersonAndMetricOutside) {
  const PointSet points = board();
  const PersonSilhouette silhouette = PersonSilhouette::fromPoints(points.view(), kCamera, 1, 0);
  ASSERT_FALSE(silhouette.empty());
  EXPECT_EQ(silhouette.distance(Eigen::Vector3f(0.0F, 0.0F, 2.0F)), 0.0F);
  // 0.3 m right of the board's edge, at the board's depth.
  Eigen::Vector3f gradient;
  const float d = silhouette.distance(Eigen::Vector3f(0.5F, 0.0F, 2.0F), &gradient);
  EXPECT_NEAR(d, 0.3F, 0.03F);
  EXPECT_GT(gradient.x(), 0.5F);  // moving right moves away
  EXPECT_NEAR(gradient.y(), 0.0F, 0.1F);
  // Behind the camera nothing is seen: no distance.
  EXPECT_EQ(silhouette.distance(Eigen::Vector3f(0.5F, 0.0F, -1.0F)), 0.0F);
  // Off the image the camera saw nothing: a leg below a close-up's bottom edge is not pushed in.
  EXPECT_EQ(silhouette.distance(Eigen::Vector3f(3.0F, 0.0F, 2.0F)), 0.0F);
  EXPECT_EQ(silhouette.distance(Eigen::Vector3f(0.0F, 2.5F, 2.0F)), 0.0F);
}

TEST(PersonSilhouetteTest, NoPointsNoSilhouette) {
  const PointSet none;
  EXPECT_TRUE(PersonSilhouette::fromPoints(none.view(), kCamera, 1, 0).empty());
  EXPECT_EQ(PersonSilhouette().distance(Eigen::Vector3f(0.0F, 0.0F, 2.0F)), 0.0F);
}

}  // namespace
}  // namespace segue
