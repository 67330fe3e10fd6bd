// The sensor skeleton's errors have the configured size, and its bad runs are flagged.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

using J = SynthJoint;

struct Fixture {
  std::shared_ptr<const SynthScene> scene;
  SkeletonTrack truth;
};

Fixture truthOf(const std::string& motion, double seconds, std::uint64_t seed = 21) {
  SynthSpec spec;
  spec.motion = motion;
  spec.durationSeconds = seconds;
  spec.seed = seed;
  auto scene = SynthScene::create(spec).value();
  SkeletonTrack truth = makeTruthTrack(*scene);
  return {scene, std::move(truth)};
}

SensorErrorParameters quiet() {
  SensorErrorParameters p;
  p.jitterMetres = 0.0;
  p.driftMetres = 0.0;
  p.surfacePull = 0.0;
  p.spontaneousRunsPerSecond = 0.0;
  p.poseRunsPerSecond = 0.0;
  return p;
}

Eigen::Vector3d error(const SkeletonTrack& sensor, const SkeletonTrack& truth, std::int64_t f,
                      int j) {
  return (sensor.position(f, j) - truth.position(f, j)).cast<double>();
}

TEST(SensorSkeleton, SeverityZeroIsTheTruth) {
  const Fixture fx = truthOf("greeting", 6.0);
  SensorErrorParameters p;
  p.severity = 0.0;
  const SensorSkeleton s = makeSensorSkeleton(fx.truth, fx.scene->body(), p, 1);
  EXPECT_EQ(s.track.role(), TrackRole::Sensor);
  EXPECT_EQ(s.track.name(), "sensor");
  EXPECT_TRUE(s.runs.empty());
  EXPECT_EQ(s.track.allPositions(), fx.truth.allPositions());
  EXPECT_EQ(s.track.timestamps(), fx.truth.timestamps());
  EXPECT_EQ(s.track.statistics().inferred, 0);
}

TEST(SensorSkeleton, JitterHasItsConfiguredSpread) {
  const Fixture fx = truthOf("ready", 20.0);
  SensorErrorParameters p = quiet();
  p.jitterMetres = 0.004;
  const SensorSkeleton s = makeSensorSkeleton(fx.truth, fx.scene->body(), p, 2);
  auto spread = [&](int joint) {
    double sum2 = 0.0;
    for (std::int64_t f = 0; f < fx.truth.frameCount(); ++f)
      sum2 += error(s.track, fx.truth, f, joint).squaredNorm();
    return std::sqrt(sum2 / (3.0 * static_cast<double>(fx.truth.frameCount())));
  };
  EXPECT_NEAR(spread(J::Spine), 0.004, 0.0004);
  EXPECT_NEAR(spread(J::ElbowLeft), 0.0064, 0.00064);
  EXPECT_NEAR(spread(J::HandRight), 0.0104, 0.00104);
  EXPECT_NEAR(spread(J::FootLeft), 0.0104, 0.00104);
}

TEST(SensorSkeleton, JointsArePulledTowardTheCamera) {
  const Fixture fx = truthOf("stretching_arms", 4.0);
  SensorErrorParameters p = quiet();
  p.surfacePull = 0.5;
  const SensorSkeleton s = makeSensorSkeleton(fx.truth, fx.scene->body(), p, 3);
  for (std::int64_t f = 0; f < fx.truth.frameCount(); f += 17) {
    for (int j = 0; j < J::Count; ++j) {
      const Eigen::Vector3d t = fx.truth.position(f, j).cast<double>();
      const Eigen::Vector3d expected = -0.5 * fx.scene->body().fleshDepth(j) * t.normalized();
      EXPECT_NEAR((error(s.track, fx.truth, f, j) - expected).norm(), 0.0, 2e-6);
    }
  }
  EXPECT_NEAR(fx.scene->body().fleshDepth(J::Spine), fx.scene->body().flesh().abdomen.z(), 1e-12);
}

TEST(SensorSkeleton, DriftWandersSlowlyWithItsSpread) {
  const Fixture fx = truthOf("ready", 120.0);
  SensorErrorParameters p = quiet();
  p.driftMetres = 0.006;
  const SensorSkeleton s = makeSensorSkeleton(fx.truth, fx.scene->body(), p, 4);
  double sum2 = 0.0;
  double lagged = 0.0;
  int samples = 0;
  for (int j : {static_cast<int>(J::HipCenter), static_cast<int>(J::Spine),
                static_cast<int>(J::ShoulderCenter), static_cast<int>(J::Head)}) {
    for (std::int64_t f = 1; f < fx.truth.frameCount(); ++f) {
      const Eigen::Vector3d e = error(s.track, fx.truth, f, j);
      sum2 += e.squaredNorm();
      lagged += e.dot(error(s.track, fx.truth, f - 1, j));
      samples += 3;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / samples), 0.006, 0.006 * 0.3);
  EXPECT_GT(lagged / sum2, 0.99);  // frame to frame it barely moves
}

TEST(SensorSkeleton, BadRunsAreFlaggedAndBadlyWrong) {
  const Fixture fx = truthOf("ready", 30.0);
  const SensorSkeleton s = makeSensorSkeleton(fx.truth, fx.scene->body(), {}, 5);
  ASSERT_GE(s.runs.size(), 5U);
  // Which joints each frame's runs corrupt.
  const std::int64_t frames = fx.truth.frameCount();
  std::vector<std::array<bool, J::Count>> inRun(static_cast<std::size_t>(frames));
  std::vector<double> runErrors;
  for (const SensorErrorRun& run : s.runs) {
    EXPECT_LE(run.firstFrame, run.lastFrame);
    EXPECT_TRUE(run.flaggedInferred);
    const int end = run.limb == SensorLimb::LeftArm    ? J::HandLeft
                    : run.limb == SensorLimb::RightArm ? J::HandRight
                    : run.limb == SensorLimb::LeftLeg  ? J::FootLeft
                                                       : J::FootRight;
    for (std::int64_t f = run.firstFrame; f <= run.lastFrame; ++f) {
      for (int j = end - 2; j <= end; ++j)
        inRun[static_cast<std::size_t>(f)][static_cast<std::size_t>(j)] = true;
      if (run.mode == SensorErrorMode::LegSwap) {
        for (int j : {static_cast<int>(J::KneeLeft), static_cast<int>(J::AnkleLeft),
                      static_cast<int>(J::FootLeft), static_cast<int>(J::KneeRight),
                      static_cast<int>(J::AnkleRight), static_cast<int>(J::FootRight)}) {
          inRun[static_cast<std::size_t>(f)][static_cast<std::size_t>(j)] = true;
        }
      }
      if (run.mode != SensorErrorMode::LimbFreeze && f > run.firstFrame && f < run.lastFrame) {
        runErrors.push_back(error(s.track, fx.truth, f, end).norm());
      }
    }
  }
  std::vector<double> cleanErrors;
  for (std::int64_t f = 0; f < frames; ++f) {
    const auto states = s.track.states(f);
    for (int j = 0; j < J::Count; ++j) {
      const bool flagged = states[static_cast<std::size_t>(j)] == TrackingState::Inferred;
      if (flagged) {
        EXPECT_TRUE(inRun[static_cast<std::size_t>(f)][static_cast<std::size_t>(j)])
            << f << " " << j;
      }
      if (!inRun[static_cast<std::size_t>(f)][static_cast<std::size_t>(j)]) {
        EXPECT_EQ(states[static_cast<std::size_t>(j)], TrackingState::Tracked);
        cleanErrors.push_back(error(s.track, fx.truth, f, j).norm());
      }
    }
  }
  ASSERT_FALSE(runErrors.empty());
  std::sort(runErrors.begin(), runErrors.end());
  std::sort(cleanErrors.begin(), cleanErrors.end());
  EXPECT_GT(runErrors[runErrors.size() / 2], 0.1);             // runs are badly wrong
  EXPECT_LT(cleanErrors[cleanErrors.size() * 99 / 100], 0.1);  // the rest is not
  EXPECT_GT(s.track.statistics().inferred, 0);
}

TEST(SensorSkeleton, SeverityScalesTheRateOfBadRuns) {
  const Fixture fx = truthOf("swinging_arms", 30.0);
  SensorErrorParameters low;
  low.severity = 0.4;
  SensorErrorParameters high;
  high.severity = 2.0;
  const auto a = makeSensorSkeleton(fx.truth, fx.scene->body(), low, 6);
  const auto b = makeSensorSkeleton(fx.truth, fx.scene->body(), high, 6);
  EXPECT_GT(b.runs.size(), 2 * a.runs.size());
}

TEST(SensorSkeleton, UnflaggedRunsStayTracked) {
  const Fixture fx = truthOf("ready", 20.0);
  SensorErrorParameters p;
  p.inferredProbability = 0.0;
  const auto s = makeSensorSkeleton(fx.truth, fx.scene->body(), p, 7);
  EXPECT_FALSE(s.runs.empty());
  EXPECT_EQ(s.track.statistics().inferred, 0);
}

TEST(SensorSkeleton, DeterministicFromTheSeed) {
  const Fixture fx = truthOf("hurray", 10.0);
  const auto a = makeSensorSkeleton(fx.truth, fx.scene->body(), {}, 8);
  const auto b = makeSensorSkeleton(fx.truth, fx.scene->body(), {}, 8);
  const auto c = makeSensorSkeleton(fx.truth, fx.scene->body(), {}, 9);
  EXPECT_EQ(a.track.allPositions(), b.track.allPositions());
  EXPECT_NE(a.track.allPositions(), c.track.allPositions());
}

TEST(SensorSkeleton, ParametersAreValidated) {
  SensorErrorParameters p;
  EXPECT_TRUE(p.validate().isOk());
  p.severity = -1.0;
  EXPECT_FALSE(p.validate().isOk());
  p = {};
  p.inferredProbability = 1.5;
  EXPECT_FALSE(p.validate().isOk());
}

}  // namespace
}  // namespace segue
