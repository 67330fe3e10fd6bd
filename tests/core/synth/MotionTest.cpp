// The motion programmes: each looks like what its name says, repeats with variation, and moves
// smoothly across repetition and rest boundaries.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <set>

#include "segue/synth/Motion.h"

namespace segue {
namespace {

using J = SynthJoint;

const BodyModel& body() {
  static const BodyModel model = BodyModel::create({}).value();
  return model;
}

// Stage-frame joints over a capture sampled at 30 fps.
std::vector<BodyPose> sample(MotionKind kind, double seconds, std::uint64_t seed = 3) {
  const MotionTimeline timeline = MotionTimeline::build(kind, seconds, MotionVariation{}, seed);
  std::vector<BodyPose> poses(static_cast<std::size_t>(seconds * 30.0));
  for (std::size_t f = 0; f < poses.size(); ++f) {
    poseBody(body(), timeline.pose(body(), static_cast<double>(f) / 30.0), poses[f]);
  }
  return poses;
}

double maxOver(const std::vector<BodyPose>& poses,
               const std::function<double(const BodyPose&)>& value) {
  double best = -1e9;
  for (const BodyPose& p : poses)
    best = std::max(best, value(p));
  return best;
}

TEST(Motion, CatalogueNamesThePapersMotionsAndTheHarderOnes) {
  const std::set<std::string> expected{"stretching_arms", "spreading_arms_knees_bent",
                                       "swinging_arms",   "deep_breathing",
                                       "ready",           "greeting",
                                       "hurray",          "handshake",
                                       "turning_side",    "crouching"};
  std::set<std::string> names;
  for (const MotionInfo& info : motionCatalogue()) {
    names.insert(info.name);
    EXPECT_EQ(motionFromName(info.name), info.kind);
    EXPECT_GT(info.periodSeconds, 1.0);
  }
  EXPECT_EQ(names, expected);
  EXPECT_FALSE(motionFromName("jumping").has_value());
}

TEST(Motion, TimelineRepeatsWithVariationAndRests) {
  const MotionTimeline a = MotionTimeline::build(MotionKind::StretchingArms, 60.0, {}, 11);
  const MotionTimeline b = MotionTimeline::build(MotionKind::StretchingArms, 60.0, {}, 11);
  const MotionTimeline c = MotionTimeline::build(MotionKind::StretchingArms, 60.0, {}, 12);
  const auto starts = a.repetitionStarts(60.0);
  EXPECT_EQ(starts, b.repetitionStarts(60.0));
  EXPECT_NE(starts, c.repetitionStarts(60.0));
  // A 4.2 s exercise with some rests: 10 to 15 repetitions in a minute.
  EXPECT_GE(starts.size(), 10U);
  EXPECT_LE(starts.size(), 15U);
  int rests = 0;
  std::set<double> lengths;
  for (const MotionSegment& s : a.segments()) {
    if (!s.repetition) {
      ++rests;
      continue;
    }
    lengths.insert(s.durationSeconds);
    EXPECT_NEAR(s.durationSeconds, 4.2, 4.2 * 0.08 * 2.5 + 1e-9);
    EXPECT_NEAR(s.amplitude, 1.0, 0.06 * 2.5 + 1e-9);
  }
  EXPECT_GE(rests, 2);                       // the lead-in and at least one pause
  EXPECT_EQ(lengths.size(), starts.size());  // every repetition has its own tempo
  EXPECT_TRUE(std::is_sorted(starts.begin(), starts.end()));
}

TEST(Motion, EveryMotionMovesSmoothly) {
  for (const MotionInfo& info : motionCatalogue()) {
    const auto poses = sample(info.kind, 20.0);
    double fastest = 0.0;
    for (std::size_t f = 1; f < poses.size(); ++f) {
      EXPECT_TRUE(poses[f].legsReached) << info.name << " frame " << f;
      for (int j = 0; j < J::Count; ++j) {
        fastest = std::max(fastest, (poses[f].joints[j] - poses[f - 1].joints[j]).norm() * 30.0);
      }
    }
    // People's hands peak around 3-4 m/s in brisk gestures; nothing teleports.
    EXPECT_LT(fastest, 4.5) << info.name;
    EXPECT_GT(fastest, 0.05) << info.name;  // even waiting is not standing still
  }
}

TEST(Motion, GymnasticsLookLikeTheirNames) {
  const auto stretching = sample(MotionKind::StretchingArms, 12.0);
  EXPECT_GT(maxOver(stretching,
                    [](const BodyPose& p) {
                      return std::min(p.joints[J::HandLeft].y(), p.joints[J::HandRight].y()) -
                             p.joints[J::Head].y();
                    }),
            0.3);  // both hands well above the head

  const auto spreading = sample(MotionKind::SpreadingArmsKneesBent, 12.0);
  const double standing = spreading.front().joints[J::HipCenter].y();
  EXPECT_GT(
      maxOver(spreading, [&](const BodyPose& p) { return standing - p.joints[J::HipCenter].y(); }),
      0.1);
  EXPECT_GT(maxOver(spreading,
                    [](const BodyPose& p) {
                      return p.joints[J::HandLeft].x() - p.joints[J::HandRight].x();
                    }),
            1.4);                        // arms spread to a full span
  for (const BodyPose& p : spreading) {  // feet never leave their spots
    EXPECT_NEAR((p.joints[J::FootLeft] - spreading.front().joints[J::FootLeft]).norm(), 0.0, 1e-9);
  }

  const auto swinging = sample(MotionKind::SwingingArms, 12.0);
  EXPECT_GT(maxOver(swinging, [](const BodyPose& p) { return p.joints[J::HandLeft].z(); }), 0.5);
  EXPECT_GT(maxOver(swinging, [](const BodyPose& p) { return -p.joints[J::HandLeft].z(); }), 0.25);

  const auto breathing = sample(MotionKind::DeepBreathing, 14.0);
  EXPECT_GT(
      maxOver(breathing,
              [](const BodyPose& p) { return p.joints[J::HandRight].y() - p.joints[J::Head].y(); }),
      0.3);
}

TEST(Motion, GesturesLookLikeTheirNames) {
  const auto ready = sample(MotionKind::Ready, 10.0);
  for (const BodyPose& p : ready) {
    EXPECT_LT((p.joints[J::HandLeft] - p.joints[J::HandRight]).norm(), 0.12);
    EXPECT_GT(p.joints[J::HandLeft].z(), p.joints[J::HipCenter].z() + 0.15);  // in front
  }

  // Greeting: the right hand rises above the shoulder and swings side to side.
  const auto greeting = sample(MotionKind::Greeting, 10.0);
  int reversals = 0;
  double previous = 0.0;
  for (std::size_t f = 1; f < greeting.size(); ++f) {
    const BodyPose& p = greeting[f];
    if (p.joints[J::HandRight].y() < p.joints[J::ShoulderRight].y() + 0.1) continue;
    const double vx = p.joints[J::HandRight].x() - greeting[f - 1].joints[J::HandRight].x();
    if (vx * previous < 0.0) ++reversals;
    previous = vx;
  }
  EXPECT_GE(reversals, 6);  // three waves per repetition, at least two repetitions

  const auto hurray = sample(MotionKind::Hurray, 8.0);
  EXPECT_GT(maxOver(hurray,
                    [](const BodyPose& p) {
                      return std::min(p.joints[J::HandLeft].y(), p.joints[J::HandRight].y()) -
                             p.joints[J::Head].y();
                    }),
            0.15);

  const auto handshake = sample(MotionKind::Handshake, 8.0);
  EXPECT_GT(maxOver(handshake,
                    [](const BodyPose& p) {
                      return p.joints[J::HandRight].z() - p.joints[J::HipCenter].z();
                    }),
            0.45);
}

TEST(Motion, HarderMotionsTurnAndCrouch) {
  // Turning to the side: the shoulders end up along the line of sight (stage z), the left arm
  // behind the trunk, and the feet turn with the body.
  const auto turning = sample(MotionKind::TurningSide, 12.0);
  EXPECT_GT(maxOver(turning,
                    [](const BodyPose& p) {
                      const Eigen::Vector3d across =
                          p.joints[J::ShoulderLeft] - p.joints[J::ShoulderRight];
                      return std::abs(across.z()) / across.norm();
                    }),
            0.98);
  EXPECT_GT(maxOver(turning,
                    [](const BodyPose& p) {
                      return p.joints[J::HipRight].z() - p.joints[J::HipLeft].z();
                    }),
            0.15);                     // the right side toward the camera
  for (const BodyPose& p : turning) {  // the feet stay under the hips: no crossed legs
    EXPECT_LT((p.joints[J::AnkleLeft] - p.joints[J::AnkleRight]).norm(), 0.4);
  }

  // Crouching: the hips sink a third of a metre with the heels down and the hands forward.
  const auto crouching = sample(MotionKind::Crouching, 12.0);
  const double standing = crouching.front().joints[J::HipCenter].y();
  EXPECT_GT(
      maxOver(crouching, [&](const BodyPose& p) { return standing - p.joints[J::HipCenter].y(); }),
      0.3);
  EXPECT_GT(maxOver(crouching,
                    [](const BodyPose& p) {
                      return p.joints[J::HandLeft].z() - p.joints[J::HipCenter].z();
                    }),
            0.5);
  for (const BodyPose& p : crouching) {
    EXPECT_NEAR((p.joints[J::FootLeft] - crouching.front().joints[J::FootLeft]).norm(), 0.0, 1e-9);
  }
}

TEST(Motion, RepetitionsResembleEachOtherSoLoopsExist) {
  // The same phase of two repetitions is much closer than opposite phases of one.
  const MotionTimeline timeline = MotionTimeline::build(MotionKind::DeepBreathing, 40.0, {}, 5);
  std::vector<const MotionSegment*> reps;
  for (const MotionSegment& s : timeline.segments()) {
    if (s.repetition) reps.push_back(&s);
  }
  ASSERT_GE(reps.size(), 3U);
  auto handAt = [&](const MotionSegment& s, double phase) {
    BodyPose pose;
    poseBody(body(), timeline.pose(body(), s.startSeconds + phase * s.durationSeconds), pose);
    return pose.joints[J::HandLeft];
  };
  for (double phase : {0.25, 0.5, 0.75}) {
    const double across = (handAt(*reps[0], phase) - handAt(*reps[2], phase)).norm();
    const double within = (handAt(*reps[0], phase) - handAt(*reps[0], phase - 0.2)).norm();
    EXPECT_LT(across, 0.25) << phase;
    EXPECT_GT(within, across) << phase;
  }
}

TEST(Motion, VariationIsValidated) {
  MotionVariation v;
  EXPECT_TRUE(v.validate().isOk());
  v.pauseMaxSeconds = 0.1;  // below the minimum
  EXPECT_FALSE(v.validate().isOk());
  v = {};
  v.tempoSpread = -0.1;
  EXPECT_FALSE(v.validate().isOk());
}

}  // namespace
}  // namespace segue
