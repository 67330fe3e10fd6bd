// DistPose / DistMotion (the motion-graph paper eq. 2, 3) and the similarity matrices: the fast
// tiled engine against a direct evaluation of the equations, the undefined band, symmetry, bad
// input.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <mutex>

#include "RandomWalkTrack.h"
#include "segue/analysis/SimilarityMatrix.h"
#include "segue/analysis/SimilarityOverview.h"

namespace segue {
namespace {

using test::randomWalkTrack;

PoseFeatures features(const SkeletonTrack& track, FeatureSpec spec = {}) {
  Result<PoseFeatures> extracted = PoseFeatures::extract(track, spec);
  EXPECT_TRUE(extracted.isOk()) << extracted.status().describe();
  return std::move(extracted).value();
}

// Eq. 3 written out from the track's joint positions, independent of the library's helpers.
double directDistMotion(const SkeletonTrack& a, std::int64_t p, const SkeletonTrack& b,
                        std::int64_t q, int window, const FeatureSpec& spec) {
  double sum = 0.0;
  for (int i = 1 - window; i <= window; ++i) {
    for (const Anatomy landmark : spec.joints) {
      const int joint = *a.jointSet().indexOf(landmark);
      Eigen::Vector3d pa = a.position(p + i, joint).cast<double>();
      Eigen::Vector3d pb = b.position(q + i, joint).cast<double>();
      if (spec.frame == FeatureFrame::RootRelative) {
        const int root = *a.jointSet().indexOf(Anatomy::Pelvis);
        pa -= a.position(p + i, root).cast<double>();
        pb -= b.position(q + i, root).cast<double>();
      }
      sum += (pa - pb).norm();
    }
  }
  return sum / (2.0 * window);
}

// |actual - expected| <= 1e-4 relative (with a floor far below any distance in the data).
void expectClose(float actual, double expected, std::int64_t p, std::int64_t q) {
  ASSERT_TRUE(std::isfinite(actual)) << "p " << p << " q " << q;
  ASSERT_NEAR(actual, expected, 1e-4 * std::abs(expected) + 1e-7) << "p " << p << " q " << q;
}

void expectMatricesAgree(const SimilarityMatrix& fast, const SimilarityMatrix& reference) {
  ASSERT_EQ(fast.rows(), reference.rows());
  ASSERT_EQ(fast.cols(), reference.cols());
  for (std::int64_t p = 0; p < fast.rows(); ++p) {
    for (std::int64_t q = 0; q < fast.cols(); ++q) {
      const float r = reference.at(p, q);
      if (std::isnan(r)) {
        ASSERT_TRUE(std::isnan(fast.at(p, q))) << "p " << p << " q " << q;
      } else {
        expectClose(fast.at(p, q), r, p, q);
      }
    }
  }
}

// Assembles the visited tiles into a full matrix, checking every pair is visited once.
SimilarityMatrix assembleTiles(const PoseFeatures& a, const PoseFeatures& b,
                               const SimilarityOptions& options, bool self) {
  SimilarityMatrix matrix(a.frameCount(), b.frameCount(), options.window);
  std::vector<int> visits(static_cast<std::size_t>(a.frameCount() * b.frameCount()), 0);
  std::mutex mutex;
  const Status status = visitSimilarityTiles(a, b, options, self, [&](const SimilarityTile& tile) {
    std::lock_guard lock(mutex);
    EXPECT_LE(tile.rowCount, options.tileSize);
    EXPECT_LE(tile.colCount, options.tileSize);
    if (self) {
      EXPECT_GE(tile.colBegin, tile.rowBegin) << "self-similarity visits upper tiles";
    }
    for (std::int64_t p = tile.rowBegin; p < tile.rowBegin + tile.rowCount; ++p) {
      for (std::int64_t q = tile.colBegin; q < tile.colBegin + tile.colCount; ++q) {
        matrix.at(p, q) = tile.at(p, q);
        ++visits[static_cast<std::size_t>(p * b.frameCount() + q)];
      }
    }
  });
  EXPECT_TRUE(status.isOk()) << status.describe();
  for (std::int64_t p = 0; p < a.frameCount(); ++p) {
    for (std::int64_t q = 0; q < b.frameCount(); ++q) {
      const int expected = self && q < p - (p % options.tileSize) ? 0 : 1;
      EXPECT_EQ(visits[static_cast<std::size_t>(p * b.frameCount() + q)], expected)
          << "p " << p << " q " << q;
    }
  }
  return matrix;
}

TEST(DistPose, SumsEuclideanDistancesOfTheFeaturePoints) {
  SkeletonTrack track = randomWalkTrack(4, 1);
  SkeletonTrack moved = track;
  // Every feature joint of frame 2 moved by a 3-4-12 vector (length 13 cm), the hip kept.
  for (const Anatomy landmark : FeatureSpec{}.joints) {
    moved.position(2, *track.jointSet().indexOf(landmark)) += Eigen::Vector3f(0.03F, 0.04F, 0.12F);
  }
  const PoseFeatures a = features(track);
  const PoseFeatures b = features(moved);
  EXPECT_NEAR(distPose(a, 2, b, 2), 5 * 0.13, 1e-6);
  EXPECT_NEAR(distPose(a, 1, b, 1), 0.0, 1e-9);
  EXPECT_FLOAT_EQ(distPose(a, 0, b, 3), distPose(b, 3, a, 0));
}

TEST(DistPose, RootRelativeIgnoresWhereThePersonStandsCameraFrameDoesNot) {
  const SkeletonTrack track = randomWalkTrack(12, 2);
  SkeletonTrack shifted = track;
  for (std::int64_t f = 0; f < shifted.frameCount(); ++f) {
    for (Eigen::Vector3f& joint : shifted.positions(f))
      joint += Eigen::Vector3f(0.0F, 0.3F, 0.4F);
  }
  FeatureSpec camera;
  camera.frame = FeatureFrame::Camera;
  // Root-relative: identical poses; camera frame: each of 5 features 0.5 m away.
  EXPECT_NEAR(distMotion(features(track), 6, features(shifted), 6, 3), 0.0, 1e-6);
  EXPECT_NEAR(distMotion(features(track, camera), 6, features(shifted, camera), 6, 3), 2.5, 1e-5);
}

TEST(PoseFeatures, HipCentreIsTheHipsMidpointWhereThereIsNoPelvisJoint) {
  const JointSet& nite = JointSet::openNI();
  SkeletonTrack track("nite", TrackRole::Sensor, sharedJointSet(nite));
  std::vector<Eigen::Vector3f> joints(static_cast<std::size_t>(nite.size()),
                                      Eigen::Vector3f(0.0F, 0.0F, 2.0F));
  joints[static_cast<std::size_t>(*nite.indexOf(Anatomy::HipLeft))] = {0.1F, 0.0F, 2.0F};
  joints[static_cast<std::size_t>(*nite.indexOf(Anatomy::HipRight))] = {-0.1F, 0.2F, 2.0F};
  joints[static_cast<std::size_t>(*nite.indexOf(Anatomy::Head))] = {0.0F, -0.6F, 2.1F};
  const std::vector<TrackingState> states(joints.size(), TrackingState::Tracked);
  const std::vector<float> confidences(joints.size(), 1.0F);
  track.appendFrame(0.0, joints, states, confidences);
  Result<PoseFeatures> extracted = PoseFeatures::extract(track, FeatureSpec{});
  ASSERT_TRUE(extracted.isOk()) << extracted.status().describe();
  // Head minus the hips' midpoint (0, 0.1, 2).
  EXPECT_FLOAT_EQ(extracted->coordinate(0, 0)[0], 0.0F);
  EXPECT_FLOAT_EQ(extracted->coordinate(0, 1)[0], -0.7F);
  EXPECT_NEAR(extracted->coordinate(0, 2)[0], 0.1F, 1e-6);
}

TEST(DistMotion, FastMatrixEqualsDirectEquationThreeOnRandomData) {
  const SkeletonTrack trackA = randomWalkTrack(300, 11);
  const SkeletonTrack trackB = randomWalkTrack(257, 12);
  const PoseFeatures a = features(trackA);
  const PoseFeatures b = features(trackB);
  for (const int window : {1, 5, 8}) {
    SimilarityOptions options;
    options.window = window;
    options.tileSize = 64;  // several tiles, ragged at the edges
    Result<SimilarityMatrix> fast = computeSimilarityMatrix(a, b, options);
    ASSERT_TRUE(fast.isOk()) << fast.status().describe();
    for (std::int64_t p = window - 1; p <= a.frameCount() - window - 1; p += 7) {
      for (std::int64_t q = window - 1; q <= b.frameCount() - window - 1; q += 5) {
        expectClose(fast->at(p, q), directDistMotion(trackA, p, trackB, q, window, a.spec()), p, q);
      }
    }
    expectMatricesAgree(*fast, computeSimilarityMatrixReference(a, b, window));
  }
}

TEST(DistMotion, TiledVisitorFullMatrixAndReferenceAgree) {
  const PoseFeatures a = features(randomWalkTrack(203, 21));
  const PoseFeatures b = features(randomWalkTrack(171, 22));
  const SimilarityMatrix reference = computeSimilarityMatrixReference(a, b, 4);
  for (const int tileSize : {8, 37, 1024}) {
    SimilarityOptions options;
    options.window = 4;
    options.tileSize = tileSize;
    expectMatricesAgree(assembleTiles(a, b, options, false), reference);
    Result<SimilarityMatrix> full = computeSimilarityMatrix(a, b, options);
    ASSERT_TRUE(full.isOk());
    expectMatricesAgree(*full, reference);
  }
}

TEST(DistMotion, OtherFeatureCountsAndCameraFrame) {
  const SkeletonTrack track = randomWalkTrack(90, 31);
  const SkeletonTrack other = randomWalkTrack(80, 32);
  FeatureSpec one;
  one.joints = {Anatomy::HandRight};
  FeatureSpec nine;  // more than the unrolled kernels: the generic path
  nine.joints = {Anatomy::Head,       Anatomy::HandLeft,  Anatomy::HandRight,
                 Anatomy::FootLeft,   Anatomy::FootRight, Anatomy::ElbowLeft,
                 Anatomy::ElbowRight, Anatomy::KneeLeft,  Anatomy::KneeRight};
  nine.frame = FeatureFrame::Camera;
  for (const FeatureSpec& spec : {one, nine}) {
    const PoseFeatures a = features(track, spec);
    const PoseFeatures b = features(other, spec);
    SimilarityOptions options;
    options.window = 3;
    options.tileSize = 32;
    Result<SimilarityMatrix> fast = computeSimilarityMatrix(a, b, options);
    ASSERT_TRUE(fast.isOk());
    expectMatricesAgree(*fast, computeSimilarityMatrixReference(a, b, 3));
    expectClose(fast->at(40, 50), directDistMotion(track, 40, other, 50, 3, spec), 40, 50);
  }
}

TEST(DistMotion, UndefinedWhereTheWindowLeavesEitherClip) {
  const PoseFeatures a = features(randomWalkTrack(40, 41));
  const PoseFeatures b = features(randomWalkTrack(30, 42));
  SimilarityOptions options;
  options.window = 5;
  options.tileSize = 16;
  Result<SimilarityMatrix> matrix = computeSimilarityMatrix(a, b, options);
  ASSERT_TRUE(matrix.isOk());
  EXPECT_EQ(matrix->firstDefined(), 4);
  EXPECT_EQ(matrix->lastDefinedRow(), 34);
  EXPECT_EQ(matrix->lastDefinedCol(), 24);
  for (std::int64_t p = 0; p < 40; ++p) {
    for (std::int64_t q = 0; q < 30; ++q) {
      const bool inside = p >= 4 && p <= 34 && q >= 4 && q <= 24;
      EXPECT_EQ(std::isfinite(matrix->at(p, q)), inside) << "p " << p << " q " << q;
      EXPECT_EQ(distMotionDefined(a, p, b, q, 5), inside);
    }
  }
}

TEST(DistMotion, UntrackedFramesMakeTheirWindowsUndefined) {
  SkeletonTrack track = randomWalkTrack(60, 51);
  track.states(30)[static_cast<std::size_t>(*track.jointSet().indexOf(Anatomy::HandLeft))] =
      TrackingState::NotTracked;
  const PoseFeatures a = features(track);
  EXPECT_FALSE(a.frameValid(30));
  EXPECT_EQ(a.validFrameCount(), 59);
  const PoseFeatures b = features(randomWalkTrack(50, 52));
  SimilarityOptions options;
  options.window = 3;
  options.tileSize = 16;
  Result<SimilarityMatrix> matrix = computeSimilarityMatrix(a, b, options);
  ASSERT_TRUE(matrix.isOk());
  // Windows p - 2 .. p + 3 that hold frame 30: p = 27 .. 32.
  for (std::int64_t p = 2; p <= 56; ++p) {
    const bool touches = p >= 27 && p <= 32;
    EXPECT_EQ(std::isnan(matrix->at(p, 20)), touches) << "p " << p;
  }
  expectMatricesAgree(*matrix, computeSimilarityMatrixReference(a, b, 3));
}

TEST(SelfSimilarity, SymmetricZeroOnTheDiagonalAndUpperTilesOnly) {
  const PoseFeatures a = features(randomWalkTrack(150, 61));
  SimilarityOptions options;
  options.window = 5;
  options.tileSize = 40;
  Result<SimilarityMatrix> matrix = computeSimilarityMatrix(a, a, options);
  ASSERT_TRUE(matrix.isOk());
  for (std::int64_t p = 4; p <= 144; ++p) {
    EXPECT_EQ(matrix->at(p, p), 0.0F) << p;
    for (std::int64_t q = 4; q <= 144; ++q) {
      ASSERT_EQ(matrix->at(p, q), matrix->at(q, p)) << "p " << p << " q " << q;
      if (q != p) {
        EXPECT_GT(matrix->at(p, q), 0.0F);
      }
    }
  }
  const SimilarityMatrix reference = computeSimilarityMatrixReference(a, a, 5);
  expectMatricesAgree(*matrix, reference);
  // The visitor gives the upper tiles, which agree with the reference.
  const SimilarityMatrix upper = assembleTiles(a, a, options, true);
  for (std::int64_t p = 4; p <= 144; ++p) {
    for (std::int64_t q = p; q <= 144; ++q)
      expectClose(upper.at(p, q), reference.at(p, q), p, q);
  }
}

TEST(SimilarityTiles, MaxLagVisitsOnlyTheBandAroundTheDiagonal) {
  const PoseFeatures a = features(randomWalkTrack(200, 71));
  SimilarityOptions options;
  options.tileSize = 16;
  options.maxLag = 20;
  std::mutex mutex;
  std::vector<int> covered(200 * 200, 0);
  ASSERT_TRUE(visitSimilarityTiles(a, a, options, true, [&](const SimilarityTile& tile) {
                std::lock_guard lock(mutex);
                for (std::int64_t p = tile.rowBegin; p < tile.rowBegin + tile.rowCount; ++p) {
                  for (std::int64_t q = tile.colBegin; q < tile.colBegin + tile.colCount; ++q) {
                    covered[static_cast<std::size_t>(p * 200 + q)] = 1;
                    EXPECT_LE(std::abs(p - q), 20 + 2 * 16) << "a tile far from the band";
                  }
                }
              }).isOk());
  for (std::int64_t p = 0; p < 200; ++p) {
    for (std::int64_t q = p; q < std::min<std::int64_t>(200, p + 21); ++q) {
      EXPECT_EQ(covered[static_cast<std::size_t>(p * 200 + q)], 1) << "p " << p << " q " << q;
    }
  }
}

TEST(SimilarityValidation, RejectsShortClipsMissingLandmarksMismatchedSpecsAndBadOptions) {
  const PoseFeatures longClip = features(randomWalkTrack(40, 81));
  const PoseFeatures shortClip = features(randomWalkTrack(9, 82));
  SimilarityOptions options;  // N = 5 needs 10 frames
  Result<SimilarityMatrix> tooShort = computeSimilarityMatrix(longClip, shortClip, options);
  ASSERT_FALSE(tooShort.isOk());
  EXPECT_EQ(tooShort.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(tooShort.status().message().find("has 9 frames"), std::string::npos)
      << tooShort.status().describe();
  EXPECT_NE(tooShort.status().message().find("random walk 82"), std::string::npos);
  EXPECT_FALSE(visitSimilarityTiles(shortClip, shortClip, options, true, [](const SimilarityTile&) {
               }).isOk());

  // Kinect v1 skeletons have no hand tips; NiTE has no pelvis but both hips (their midpoint is
  // the hip centre) and no Neck landmark.
  FeatureSpec handTips;
  handTips.joints = {Anatomy::Head, Anatomy::HandTipLeft};
  const Status missing = handTips.validate(JointSet::kinectV1());
  EXPECT_EQ(missing.code(), StatusCode::InvalidArgument);
  EXPECT_NE(missing.message().find("HandTipLeft"), std::string::npos) << missing.describe();
  EXPECT_FALSE(PoseFeatures::extract(randomWalkTrack(20, 84), handTips).isOk());
  EXPECT_TRUE(FeatureSpec{}.validate(JointSet::openNI()).isOk());
  FeatureSpec neck;
  neck.joints = {Anatomy::Neck};
  EXPECT_FALSE(neck.validate(JointSet::openNI()).isOk());
  FeatureSpec twice;
  twice.joints = {Anatomy::Head, Anatomy::Head};
  EXPECT_FALSE(twice.validate(JointSet::kinectV1()).isOk());
  EXPECT_FALSE(FeatureSpec{.joints = {}}.validate(JointSet::kinectV1()).isOk());

  FeatureSpec camera;
  camera.frame = FeatureFrame::Camera;
  const PoseFeatures cameraClip = features(randomWalkTrack(40, 83), camera);
  Result<SimilarityMatrix> mismatched = computeSimilarityMatrix(longClip, cameraClip, options);
  ASSERT_FALSE(mismatched.isOk());
  EXPECT_NE(mismatched.status().message().find("feature specs differ"), std::string::npos);

  SimilarityOptions badWindow;
  badWindow.window = 0;
  EXPECT_EQ(computeSimilarityMatrix(longClip, longClip, badWindow).status().code(),
            StatusCode::InvalidArgument);
  SimilarityOptions badTile;
  badTile.tileSize = 2;
  EXPECT_FALSE(badTile.validate().isOk());
  SimilarityOptions small;
  small.maxMatrixBytes = 1000;  // 40 x 40 floats = 6400 bytes
  Result<SimilarityMatrix> tooBig = computeSimilarityMatrix(longClip, longClip, small);
  ASSERT_FALSE(tooBig.isOk());
  EXPECT_NE(tooBig.status().message().find("tiles"), std::string::npos);
}

// Memory is checked before it is allocated: under an address-space limit (`ulimit -v`) a matrix
// or an overview larger than the limit allows is refused with its size and what lowers it,
// instead of std::bad_alloc.
TEST(SimilarityValidation, WorkLargerThanTheMemoryLimitIsRefusedBeforeAllocating) {
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &saved), 0);
  long pages = 0;
  std::ifstream("/proc/self/statm") >> pages;
  rlimit limited = saved;
  limited.rlim_cur = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) +
                     (rlim_t{512} << 20U);
  if (saved.rlim_cur != RLIM_INFINITY)
    limited.rlim_cur = std::min(limited.rlim_cur, saved.rlim_cur);
  const PoseFeatures longClip = features(randomWalkTrack(20000, 85));
  ASSERT_EQ(setrlimit(RLIMIT_AS, &limited), 0);
  Result<SimilarityMatrix> matrix =
      computeSimilarityMatrix(longClip, longClip, SimilarityOptions{});
  Result<SimilarityOverview> overview = SimilarityOverview::create(30000, 30000, 65536, true);
  setrlimit(RLIMIT_AS, &saved);
  ASSERT_FALSE(matrix.isOk());
  EXPECT_NE(matrix.status().message().find("1.6 GB of memory"), std::string::npos)
      << matrix.status().message();
  EXPECT_NE(matrix.status().message().find("--overview"), std::string::npos);
  ASSERT_FALSE(overview.isOk());
  EXPECT_NE(overview.status().message().find("3.6 GB of memory"), std::string::npos)
      << overview.status().message();
  EXPECT_NE(overview.status().message().find("fewer cells"), std::string::npos);
}

TEST(SimilarityValidation, TrackWithoutAnyTrackedFrameIsAnError) {
  const SkeletonTrack empty = SkeletonTrack::zeros("blank", TrackRole::Sensor,
                                                   sharedJointSet(JointSet::kinectV1()), 20, 30.0);
  Result<PoseFeatures> extracted = PoseFeatures::extract(empty, FeatureSpec{});
  ASSERT_FALSE(extracted.isOk());
  EXPECT_NE(extracted.status().message().find("no frame has every feature joint tracked"),
            std::string::npos);
}

TEST(SimilarityTiles, CancelledTokenStopsTheWork) {
  const PoseFeatures a = features(randomWalkTrack(100, 91));
  CancellationToken token;
  token.cancel();
  SimilarityOptions options;
  options.tileSize = 16;
  std::atomic<int> visited{0};
  const Status status = visitSimilarityTiles(
      a, a, options, true, [&](const SimilarityTile&) { ++visited; }, ProgressReporter({}, token));
  EXPECT_EQ(status.code(), StatusCode::Cancelled);
  EXPECT_EQ(visited.load(), 0);
  EXPECT_EQ(computeSimilarityMatrix(a, a, options, ProgressReporter({}, token)).status().code(),
            StatusCode::Cancelled);
}

}  // namespace
}  // namespace segue
