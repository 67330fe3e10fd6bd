// One frame's fit: analytic Jacobians against central differences, a known pose recovered from
// points on its own surface, determinism, and bad starts that the free-space term corrects.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "segue/fitting/ArticulatedFit.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/synth/BodyModel.h"

namespace segue {
namespace {

using J = SynthJoint;

const Intrinsics kCamera{
    .width = 320, .height = 240, .fx = 262.5, .fy = 262.5, .cx = 159.5, .cy = 119.5};

// A pose away from the rest: root 2.5 m in front of the camera, every articulated joint turned
// by a few degrees about a random axis, the left elbow bent far.
LocalPose posed(const CapsuleBody& body, unsigned seed, double degrees) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  LocalPose pose = body.standingPose(Eigen::Vector3f(0.1F, 0.05F, 2.5F));
  for (int j = 0; j < body.rig().jointCount(); ++j) {
    Eigen::Vector3d axis(unit(random), unit(random), unit(random));
    axis.normalize();
    const double angle = degrees * M_PI / 180.0 * (0.5 + 0.5 * std::abs(unit(random)));
    pose.localRotations[static_cast<std::size_t>(j)] =
        Eigen::Quaternionf(Eigen::AngleAxisf(static_cast<float>(angle), axis.cast<float>()));
  }
  return pose;
}

// Points on the camera-facing half of every capsule of the body at `pose`.
PointSet surfacePoints(const CapsuleBody& body, const LocalPose& pose, int perCapsule,
                       unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> unit(0.0F, 1.0F);
  const std::vector<Eigen::Vector3f> joints = body.rig().toPositions(pose);
  std::vector<Eigen::Vector3f> points;
  for (const BodyCapsule& capsule : body.capsules()) {
    const Eigen::Vector3f a = capsule.a.at(joints), b = capsule.b.at(joints);
    Eigen::Vector3f axis = b - a;
    if (axis.norm() < 1e-6F) axis = Eigen::Vector3f::UnitY();
    const Eigen::Vector3f u = axis.normalized().unitOrthogonal();
    const Eigen::Vector3f v = axis.normalized().cross(u);
    int made = 0;
    for (int attempt = 0; attempt < perCapsule * 20 && made < perCapsule; ++attempt) {
      const float s = unit(random), angle = 2.0F * static_cast<float>(M_PI) * unit(random);
      const Eigen::Vector3f normal = std::cos(angle) * u + std::sin(angle) * v;
      const Eigen::Vector3f p = a + s * (b - a) + capsule.radius * normal;
      if (normal.dot(p) >= 0.0F) continue;  // faces away from the camera at the origin
      bool buried = false;                  // inside another capsule: no camera would see it
      for (const BodyCapsule& other : body.capsules()) {
        const AxisProjection q = projectOntoAxis(p, other.a.at(joints), other.b.at(joints));
        if (&other != &capsule && q.axisDistance < other.radius - 0.005F) buried = true;
      }
      if (buried) continue;
      points.push_back(p);
      ++made;
    }
  }
  return PointSet::fromPoints(points);
}

double meanJointError(const std::vector<Eigen::Vector3f>& a,
                      const std::vector<Eigen::Vector3f>& b) {
  double sum = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j)
    sum += static_cast<double>((a[j] - b[j]).norm());
  return sum / static_cast<double>(a.size());
}

TEST(ArticulatedFitTest, JacobianMatchesCentralDifferences) {
  const CapsuleBody body = CapsuleBody::fromHeight(1.7).value();
  ArticulatedFitOptions options;
  options.hingeLimitDegrees = 5.0;  // so that limit rows are active at the test pose
  options.spineLimitDegrees = 5.0;
  const ArticulatedFitter fitter(body, options);
  const LocalPose truth = posed(body, 3, 20.0);
  const LocalPose pose = posed(body, 4, 25.0);
  const PointSet points = surfacePoints(body, truth, 40, 5);
  const PersonSilhouette silhouette = PersonSilhouette::fromPoints(points.view(), kCamera, 2, 1);
  const std::vector<Eigen::Vector3f> previous = body.rig().toPositions(posed(body, 6, 15.0));
  const FitFrameData data{points.view(), &silhouette, previous};

  Eigen::VectorXd residuals;
  Eigen::MatrixXd jacobian;
  fitter.linearise(pose, data, residuals, jacobian);
  ASSERT_EQ(jacobian.cols(), fitter.parameterCount());
  ASSERT_EQ(jacobian.rows(), residuals.size());
  const double h = 1e-4;
  Eigen::MatrixXd numeric(jacobian.rows(), jacobian.cols());
  for (int p = 0; p < fitter.parameterCount(); ++p) {
    Eigen::VectorXd step = Eigen::VectorXd::Zero(fitter.parameterCount());
    step[p] = h;
    Eigen::VectorXd plus, minus;
    Eigen::MatrixXd unused;
    fitter.linearise(fitter.applyStep(pose, step), data, plus, unused);
    fitter.linearise(fitter.applyStep(pose, -step), data, minus, unused);
    numeric.col(p) = (plus - minus) / (2.0 * h);
  }
  // Rows whose nearest capsule changes within the step (a point between two capsules) have no
  // derivative; nearly every row must match closely, and the whole matrix too.
  int matching = 0;
  for (Eigen::Index r = 0; r < jacobian.rows(); ++r) {
    const double scale = std::max(1e-3, numeric.row(r).norm());
    if ((jacobian.row(r) - numeric.row(r)).norm() <= 2e-2 * scale) ++matching;
  }
  EXPECT_GE(matching, static_cast<int>(0.99 * static_cast<double>(jacobian.rows())));
  EXPECT_LT((jacobian - numeric).norm(), 2e-2 * numeric.norm());
  // Every kind of row took part: data, free space, temporal, limits.
  EXPECT_GT(residuals.head(static_cast<Eigen::Index>(points.size())).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(residuals.tail(6).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ArticulatedFitTest, RecoversAPoseFromPointsOnItsSurface) {
  const CapsuleBody body = CapsuleBody::fromHeight(1.75).value();
  const ArticulatedFitter fitter(body, {});
  const LocalPose truth = posed(body, 11, 12.0);
  const PointSet points = surfacePoints(body, truth, 80, 12);
  const PersonSilhouette silhouette = PersonSilhouette::fromPoints(points.view(), kCamera, 2, 1);
  LocalPose start = truth;
  // About what a person moves between two frames at 30 frames/s in a brisk movement. (From
  // much farther, nearest-capsule correspondences can fold a limb: tracking then restarts.)
  start.rootTranslation += Eigen::Vector3f(0.03F, -0.02F, 0.03F);
  for (int j : {static_cast<int>(J::ShoulderLeft), static_cast<int>(J::ElbowRight),
                static_cast<int>(J::HipLeft)}) {
    start.localRotations[static_cast<std::size_t>(j)] =
        Eigen::Quaternionf(Eigen::AngleAxisf(0.15F, Eigen::Vector3f(0.0F, 0.0F, 1.0F))) *
        start.localRotations[static_cast<std::size_t>(j)];
  }
  const std::vector<Eigen::Vector3f> expected = body.rig().toPositions(truth);
  const double before = meanJointError(body.rig().toPositions(start), expected);
  const PoseFit fit = fitter.fit(start, {points.view(), &silhouette, {}});
  EXPECT_GT(before, 0.03);
  EXPECT_LT(meanJointError(fit.joints, expected), 0.01);
  EXPECT_LT(fit.cost.meanSurfaceMetres, 0.003);
  EXPECT_EQ(fit.cost.unexplainedFraction, 0.0);
}

TEST(ArticulatedFitTest, TheSameInputGivesTheSamePose) {
  const CapsuleBody body = CapsuleBody::fromHeight(1.6).value();
  const ArticulatedFitter fitter(body, {});
  const PointSet points = surfacePoints(body, posed(body, 21, 30.0), 60, 22);
  const PersonSilhouette silhouette = PersonSilhouette::fromPoints(points.view(), kCamera, 2, 1);
  const LocalPose start = freshStartPoses(body, points.view())[1];
  const PoseFit first = fitter.fit(start, {points.view(), &silhouette, {}});
  const PoseFit second = fitter.fit(start, {points.view(), &silhouette, {}});
  ASSERT_EQ(first.joints.size(), second.joints.size());
  for (std::size_t j = 0; j < first.joints.size(); ++j)
    EXPECT_EQ(first.joints[j], second.joints[j]);
  EXPECT_EQ(first.iterations, second.iterations);
}

TEST(ArticulatedFitTest, JointLimitsHoldTheElbowBack) {
  // Points of a straight arm; a start with the elbow folded shut. Without limits the fit may
  // keep the fold; with them, the elbow stays within its limit.
  const CapsuleBody body = CapsuleBody::fromHeight(1.75).value();
  ArticulatedFitOptions options;
  options.hingeLimitDegrees = 90.0;
  const ArticulatedFitter fitter(body, options);
  const LocalPose truth = body.standingPose(Eigen::Vector3f(0.0F, 0.0F, 2.5F));
  const PointSet points = surfacePoints(body, truth, 60, 31);
  LocalPose start = truth;
  start.localRotations[J::ElbowLeft] =
      Eigen::Quaternionf(Eigen::AngleAxisf(2.8F, Eigen::Vector3f::UnitX()));
  const PoseFit fit = fitter.fit(start, {points.view(), nullptr, {}});
  const double angle = Eigen::AngleAxisf(fit.pose.localRotations[J::ElbowLeft]).angle();
  EXPECT_LT(angle, 90.0 * M_PI / 180.0 + 0.05);
}

TEST(ArticulatedFitTest, ABodyBehindANearerSurfaceIsNotInFreeSpace) {
  // The body stands 0.3 m beside the person's silhouette, so that much of it projects outside.
  const CapsuleBody body = CapsuleBody::fromHeight(1.75).value();
  const ArticulatedFitter fitter(body, {});
  const LocalPose truth = body.standingPose(Eigen::Vector3f(0.0F, 0.0F, 2.5F));
  const PointSet points = surfacePoints(body, truth, 60, 41);
  const PersonSilhouette silhouette = PersonSilhouette::fromPoints(points.view(), kCamera, 2, 1);
  LocalPose aside = truth;
  aside.rootTranslation.x() += 0.3F;
  auto costWith = [&](const DepthFrame* depth) {
    return fitter.evaluate(aside, {points.view(), &silhouette, {}, depth});
  };
  auto everywhere = [](double metres) {
    return DepthFrame(kCamera,
                      std::vector<std::uint16_t>(static_cast<std::size_t>(320 * 240),
                                                 static_cast<std::uint16_t>(metres * 1000.0)));
  };
  const FitCost open = costWith(nullptr);
  EXPECT_GT(open.freeSpace, 0.0);
  EXPECT_GT(open.outsideFraction, 0.1);
  // A wall behind the body: the camera saw past it, as without a depth image.
  const DepthFrame wall = everywhere(4.0);
  EXPECT_EQ(costWith(&wall).freeSpace, open.freeSpace);
  // A surface at the body's own depth (its front, or the floor at its feet) hides nothing.
  const DepthFrame own = everywhere(2.45);
  EXPECT_EQ(costWith(&own).freeSpace, open.freeSpace);
  // Something nearer in front of all of it: nothing was seen there, so nothing is pushed.
  const DepthFrame screen = everywhere(1.8);
  EXPECT_EQ(costWith(&screen).freeSpace, 0.0);
  EXPECT_EQ(costWith(&screen).outsideFraction, 0.0);
  EXPECT_EQ(costWith(&screen).data, open.data);
}

TEST(ArticulatedFitOptionsTest, RefusesNonsense) {
  ArticulatedFitOptions options;
  EXPECT_TRUE(options.validate());
  options.maxIterations = 0;
  EXPECT_FALSE(options.validate());
  options = {};
  options.outlierMetres = options.huberMetres / 2;
  EXPECT_FALSE(options.validate());
  options = {};
  options.hingeLimitDegrees = 200.0;
  EXPECT_FALSE(options.validate());
}

TEST(CapsuleBodyTest, BuildsFromAnEstimatedRigAndRefusesOtherJointSets) {
  const CapsuleBody standing = CapsuleBody::fromHeight(1.8).value();
  EXPECT_NEAR(standing.height(), 1.8, 1e-9);
  // A rig with the same bones gives back the same height.
  auto rig = Rig::create(sharedJointSet(JointSet::kinectV1()),
                         std::vector<Eigen::Vector3f>(standing.rig().restOffsets().begin(),
                                                      standing.rig().restOffsets().end()));
  ASSERT_TRUE(rig);
  const CapsuleBody fromRig = CapsuleBody::fromRig(*rig).value();
  EXPECT_NEAR(fromRig.height(), 1.8, 0.01);
  auto other = Rig::create(sharedJointSet(JointSet::openNI()),
                           std::vector<Eigen::Vector3f>(15, Eigen::Vector3f(0.0F, 0.2F, 0.0F)));
  ASSERT_TRUE(other);
  const auto refused = CapsuleBody::fromRig(*other);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.status().message().find("kinect_v1"), std::string::npos);
}

}  // namespace
}  // namespace segue
