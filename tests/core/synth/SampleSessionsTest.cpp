// The committed sample sessions: their recipes and session files agree, and once the build has
// generated the frames, the sessions open and a depth frame shows the person where the truth
// skeleton stands.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "TestPaths.h"
#include "segue/session/Session.h"
#include "segue/synth/SynthRecipe.h"

namespace segue {
namespace {

namespace fs = std::filesystem;

struct SampleSession {
  const char* name;
  double seconds;
  std::vector<std::string> motions;
};

const std::vector<SampleSession>& samples() {
  static const std::vector<SampleSession> list{
      {"gymnastics",
       20.0,
       {"stretching_arms", "spreading_arms_knees_bent", "swinging_arms", "deep_breathing"}},
      {"greetings", 15.0, {"ready", "greeting", "hurray", "handshake"}},
  };
  return list;
}

SynthRecipe recipeOf(const SampleSession& sample) {
  auto recipe = readSynthRecipe(test::sampleSessionsDir() / sample.name / "recipe.json");
  EXPECT_TRUE(recipe.isOk()) << recipe.status().describe();
  return std::move(recipe).value();
}

TEST(SampleSessions, RecipesAndSessionFilesAgree) {
  for (const SampleSession& sample : samples()) {
    SCOPED_TRACE(sample.name);
    const SynthRecipe recipe = recipeOf(sample);
    ASSERT_EQ(recipe.captures.size(), sample.motions.size());
    std::ifstream in(test::sampleSessionsDir() / sample.name / "session.segue.json");
    const nlohmann::json session = nlohmann::json::parse(in);
    EXPECT_EQ(session["format"], "segue-session");
    EXPECT_EQ(session["version"], 1);
    EXPECT_EQ(session["name"], sample.name);
    ASSERT_EQ(session["captures"].size(), sample.motions.size());
    for (std::size_t i = 0; i < sample.motions.size(); ++i) {
      const SynthSpec& spec = recipe.captures[i];
      EXPECT_EQ(spec.motion, sample.motions[i]);
      EXPECT_EQ(spec.captureName(), sample.motions[i]);
      EXPECT_DOUBLE_EQ(spec.durationSeconds, sample.seconds);
      EXPECT_EQ(session["captures"][i]["name"], spec.captureName());
      EXPECT_EQ(session["captures"][i]["path"], "captures/" + spec.captureName());
    }
  }
}

TEST(SampleSessions, GeneratedSessionsOpenWithTheirTruth) {
  for (const SampleSession& sample : samples()) {
    SCOPED_TRACE(sample.name);
    const fs::path folder = test::sampleSessionsDir() / sample.name;
    const SynthRecipe recipe = recipeOf(sample);
    if (!recipeIsUpToDate(recipe, folder / "captures")) {
      GTEST_SKIP() << "sample frames not generated (build the sample_sessions target)";
    }
    auto session = readSession(folder / "session.segue.json");
    ASSERT_TRUE(session.isOk()) << session.status().describe();
    ASSERT_EQ(session->captures().size(), recipe.captures.size());
    for (std::size_t i = 0; i < recipe.captures.size(); ++i) {
      const SynthSpec& spec = recipe.captures[i];
      const Capture& capture = *session->captures()[i].capture;
      EXPECT_EQ(capture.frameCount(), static_cast<std::int64_t>(sample.seconds * 30.0));
      ASSERT_NE(capture.track(TrackRole::GroundTruth), nullptr);
      ASSERT_NE(capture.track(TrackRole::Sensor), nullptr);
      EXPECT_GE(capture.markers().size(), 2U);
      // The stored frame is the rendered one, and its person stands where the truth says: the
      // highest point of the cloud off the floor and wall is the top of the body.
      auto scene = SynthScene::create(spec).value();
      const std::int64_t frame = capture.frameCount() / 2;
      auto stored = capture.depthFrame(frame);
      ASSERT_TRUE(stored.isOk()) << stored.status().describe();
      EXPECT_TRUE(**stored == *scene->renderFrame(frame)) << spec.captureName();
      const Plane floor = scene->planes()[0];
      const Plane wall = scene->planes()[1];
      double top = -1.0;
      std::vector<double> lateral;  // x of the person's points
      for (const Eigen::Vector3f& p : depthToCloud(**stored)) {
        const Eigen::Vector3d q = p.cast<double>();
        if (floor.signedDistance(q) > 0.06 && wall.signedDistance(q) > 0.25) {
          top = std::max(top, floor.signedDistance(q));
          lateral.push_back(q.x());
        }
      }
      // Position: the person's points are centred left-right on the truth skeleton's pelvis.
      ASSERT_FALSE(lateral.empty());
      std::nth_element(lateral.begin(), lateral.begin() + lateral.size() / 2, lateral.end());
      const SkeletonTrack& truth = *capture.track(TrackRole::GroundTruth);
      const int pelvis = *truth.jointSet().indexOf(Anatomy::Pelvis);
      EXPECT_NEAR(lateral[lateral.size() / 2], truth.position(frame, pelvis).x(), 0.03)
          << spec.captureName();
      // Truth: the highest point of the flesh the truth skeleton poses (bounding boxes are exact
      // along the vertical for capsules and ellipsoids; the sample camera looks level).
      std::vector<BodyPrimitive> body;
      scene->bodyPrimitivesAt(frame, body);
      double truthTop = -1.0;
      for (const BodyPrimitive& primitive : body) {
        Eigen::Vector3d low;
        Eigen::Vector3d high;
        primitive.bounds(low, high);
        truthTop = std::max(truthTop, floor.signedDistance(Eigen::Vector3d(0.0, low.y(), 0.0)));
      }
      EXPECT_NEAR(top, truthTop, 0.03) << spec.captureName();
    }
  }
}

}  // namespace
}  // namespace segue
