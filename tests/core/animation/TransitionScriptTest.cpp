#include "segue/animation/TransitionScript.h"

#include <gtest/gtest.h>

#include <cstring>

#include "AnimationFixtures.h"
#include "segue/animation/Bvh.h"

namespace segue {
namespace {

using test::greetingsLibrary;

const char* kScript = R"([
  {"time": 1.2, "clip": "hurray"},
  {"time": 2.9, "clip": "handshake"},
  {"time": 3.5, "clip": "greeting"}
])";

std::shared_ptr<const ClipSimilarity> similarityOf(const ClipLibrary& library) {
  return std::make_shared<const ClipSimilarity>(ClipSimilarity::compute(library).value());
}

TEST(TriggerScript, ParsesEvents) {
  const auto events = parseTriggerScript(kScript, "events.json");
  ASSERT_TRUE(events.isOk()) << events.status().describe();
  ASSERT_EQ(events->size(), 3U);
  EXPECT_EQ((*events)[1].clip, "handshake");
  EXPECT_DOUBLE_EQ((*events)[1].time, 2.9);
  EXPECT_TRUE(parseTriggerScript("[]").isOk());
}

TEST(TriggerScript, RefusesMalformedScripts) {
  auto expectError = [](const char* text, const char* fragment, std::int64_t line = -1) {
    const auto events = parseTriggerScript(text, "events.json");
    ASSERT_FALSE(events.isOk()) << text;
    EXPECT_NE(events.status().describe().find(fragment), std::string::npos)
        << events.status().describe();
    EXPECT_EQ(events.status().where().file, "events.json");
    if (line > 0) {
      EXPECT_EQ(events.status().where().line, line) << events.status().describe();
    }
  };
  expectError("[\n{\"time\": 1.2, \"clip\": \"hurray\"},\n{\"time\": ,}\n]", "not valid JSON", 3);
  expectError("{\"time\": 1.2}", "JSON list");
  expectError("[{\"clip\": \"hurray\"}]", "\"time\"");
  expectError("[{\"time\": \"soon\", \"clip\": \"hurray\"}]", "\"time\"");
  expectError("[{\"time\": 1, \"clip\": 3}]", "\"clip\"");
  expectError("[{\"time\": 1, \"clip\": \"hurray\", \"wieght\": 0.5}]", "unknown key \"wieght\"");
  expectError("[3]", "event 0");
}

TEST(TriggerScript, ValidatesAgainstTheLibrary) {
  auto library = greetingsLibrary();
  const std::vector<TriggerEvent> unknown{{1.0, "hurray"}, {2.0, "hurra"}};
  const Status status = validateTriggerEvents(unknown, *library, "events.json");
  ASSERT_FALSE(status.isOk());
  EXPECT_NE(status.describe().find("event 1"), std::string::npos);
  EXPECT_NE(status.describe().find("'hurra'"), std::string::npos);
  EXPECT_NE(status.describe().find("ready, greeting, hurray, handshake"), std::string::npos);
  const std::vector<TriggerEvent> outOfOrder{{2.0, "hurray"}, {1.0, "greeting"}};
  EXPECT_NE(validateTriggerEvents(outOfOrder, *library).describe().find("increasing time order"),
            std::string::npos);
  const std::vector<TriggerEvent> same{{2.0, "hurray"}, {2.0, "greeting"}};
  EXPECT_FALSE(validateTriggerEvents(same, *library).isOk());
  const std::vector<TriggerEvent> negative{{-1.0, "hurray"}};
  EXPECT_FALSE(validateTriggerEvents(negative, *library).isOk());
  const std::vector<TriggerEvent> nan{{std::nan(""), "hurray"}};
  EXPECT_FALSE(validateTriggerEvents(nan, *library).isOk());
  // The clip time a target enters at lies inside that clip (hurray is 2.5 s long).
  const std::vector<TriggerEvent> inside{{1.0, "hurray", 2.5}};
  EXPECT_TRUE(validateTriggerEvents(inside, *library).isOk());
  const std::vector<TriggerEvent> past{{1.0, "hurray", 2.6}};
  EXPECT_NE(validateTriggerEvents(past, *library).describe().find("outside clip 'hurray'"),
            std::string::npos);
}

TEST(TriggerScript, EventsMayEnterTheTargetMidClip) {
  auto events = parseTriggerScript(R"([{"time": 1.0, "clip": "hurray", "clipTime": 0.75}])");
  ASSERT_TRUE(events.isOk()) << events.status().describe();
  EXPECT_EQ((*events)[0].clipTime, 0.75);
  EXPECT_FALSE(parseTriggerScript(R"([{"time": 1.0, "clip": "hurray", "clipTime": "x"}])").isOk());
  // Played with an immediate switch, the output at 1.5 s is hurray at 0.75 + 0.5 s.
  auto library = greetingsLibrary();
  ScriptOptions options;
  options.startClip = "greeting";
  options.method = TransitionMethod::Immediate;
  auto result = runTriggerScript(library, nullptr, *events, options);
  ASSERT_TRUE(result.isOk()) << result.status().describe();
  EXPECT_EQ(result->transitions[0].decision.targetClipTime, 0.75);
  LocalPose expected;
  library->clip(2).sample(1.25, expected);
  const LocalPose& played = result->poses[45];  // 1.5 s at 30 fps
  EXPECT_LT((played.rootTranslation - expected.rootTranslation).norm(), 1e-6F);
  for (std::size_t j = 0; j < expected.localRotations.size(); ++j)
    EXPECT_GT(std::abs(played.localRotations[j].dot(expected.localRotations[j])), 1.0F - 1e-6F);
}

TEST(TriggerScript, ReplaysBitIdentically) {
  const auto events = parseTriggerScript(kScript).value();
  std::string csv[2], json[2], bvh[2];
  std::vector<Eigen::Vector3f> positions[2];
  for (int run = 0; run < 2; ++run) {
    // Built from scratch each time: nothing carries over between runs.
    auto library = greetingsLibrary();
    ScriptOptions options{.startClip = "ready"};
    const auto result = runTriggerScript(library, similarityOf(*library), events, options);
    ASSERT_TRUE(result.isOk()) << result.status().describe();
    csv[run] = formatAnimationCsv(*result, *library);
    json[run] = formatTransitionMetricsJson(*result, *library, options);
    bvh[run] = formatBvh(library->rig(), result->poses, result->sampleRate).value();
    positions[run] = result->positions;
  }
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_EQ(json[0], json[1]);
  EXPECT_EQ(bvh[0], bvh[1]);
  ASSERT_EQ(positions[0].size(), positions[1].size());
  EXPECT_EQ(std::memcmp(positions[0].data(), positions[1].data(),
                        positions[0].size() * sizeof(Eigen::Vector3f)),
            0);
}

TEST(TriggerScript, PlaysTheEventsWithThePolicy) {
  auto library = greetingsLibrary();
  const auto events = parseTriggerScript(kScript).value();
  const auto result =
      runTriggerScript(library, similarityOf(*library), events, {.startClip = "ready"});
  ASSERT_TRUE(result.isOk());
  // ready is 2 s: at 1.2 s, s = 0.6 -> blend (not above T); hurray (2.5 s) at 2.9 s is 1.7 s in,
  // s = 0.68 -> cross-fade over 3 x 0.32 = 0.96 s; handshake 0.6 s in at 3.5 s: s = 0.2 -> blend.
  ASSERT_EQ(result->transitions.size(), 3U);
  const auto& first = result->transitions[0].decision;
  EXPECT_EQ(first.applied, AppliedTransition::Blend);
  EXPECT_NEAR(first.normalizedTime, 0.6, 1e-9);
  EXPECT_NEAR(first.fadeLength, 2.5 * 0.4, 1e-9);
  const auto& second = result->transitions[1].decision;
  EXPECT_EQ(second.sourceClip, 2);
  EXPECT_EQ(second.applied, AppliedTransition::CrossFade);
  EXPECT_NEAR(second.fadeLength, 3.0 * (1.0 - 1.7 / 2.5), 1e-9);
  EXPECT_EQ(result->transitions[2].decision.applied, AppliedTransition::Blend);
  // The output runs until the last clip has played through: 3.5 + 3 s at 30 fps.
  EXPECT_EQ(result->frameCount(), 196);
  EXPECT_NEAR(result->times.back(), 6.5, 1e-9);
  // Weights are normalised in every frame.
  for (std::int64_t f = 0; f < result->frameCount(); ++f) {
    float sum = 0.0F;
    for (int c = 0; c < 4; ++c)
      sum += result->clipWeights[static_cast<std::size_t>(f * 4 + c)];
    EXPECT_NEAR(sum, 1.0F, 1e-5) << f;
  }
  for (const auto& t : result->transitions)
    EXPECT_LT(t.metrics.boneLengthError, 1e-5);
  const std::string csv = formatAnimationCsv(*result, *library);
  EXPECT_EQ(csv.substr(0, csv.find(',', 5)), "time,HipCenter_x");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 197);
}

TEST(TriggerScript, MetricsSeparateTheMethods) {
  auto library = greetingsLibrary();
  const std::vector<TriggerEvent> events{{1.3, "handshake"}};
  auto run = [&](TransitionMethod method, PoseSpace space = PoseSpace::LocalRotations) {
    ScriptOptions options{.startClip = "greeting", .method = method};
    options.animator.poseSpace = space;
    auto result = runTriggerScript(library, similarityOf(*library), events, options);
    EXPECT_TRUE(result.isOk()) << result.status().describe();
    return result->transitions.at(0).metrics;
  };
  const ArtifactMetrics immediate = run(TransitionMethod::Immediate);
  const ArtifactMetrics crossfade = run(TransitionMethod::CrossFade);
  const ArtifactMetrics inertial = run(TransitionMethod::Inertialization);
  const ArtifactMetrics positions = run(TransitionMethod::CrossFade, PoseSpace::Positions);
  EXPECT_GT(immediate.bounce, 5.0 * crossfade.bounce);  // a pop vs a fade
  EXPECT_GT(immediate.bounce, 5.0 * inertial.bounce);
  EXPECT_GT(immediate.jerkEnergy, crossfade.jerkEnergy);
  EXPECT_LT(crossfade.boneLengthError, 1e-5);
  EXPECT_GT(positions.boneLengthError, 0.005);  // the position blend shortens bones
  // A plain switch shows only captured frames; a fade shows poses no capture has.
  EXPECT_GT(crossfade.naturalnessMean, immediate.naturalnessMean);
}

TEST(TriggerScript, RefusesBadOptions) {
  auto library = greetingsLibrary();
  const std::vector<TriggerEvent> events{{1.0, "hurray"}};
  EXPECT_EQ(runTriggerScript(library, nullptr, events, {.startClip = "sleeping"}).status().code(),
            StatusCode::NotFound);
  ScriptOptions positions{.startClip = "ready", .method = TransitionMethod::Spline};
  positions.animator.poseSpace = PoseSpace::Positions;
  EXPECT_FALSE(runTriggerScript(library, nullptr, events, positions).isOk());
  ScriptOptions nanThreshold{.startClip = "ready"};
  nanThreshold.transition.threshold = std::nan("");
  EXPECT_FALSE(runTriggerScript(library, nullptr, events, nanThreshold).isOk());
  ScriptOptions nanWeight{.startClip = "ready"};
  nanWeight.transition.minimumBlendWeight = std::nan("");
  EXPECT_FALSE(runTriggerScript(library, nullptr, events, nanWeight).isOk());
  const std::vector<TriggerEvent> unknown{{1.0, "dance"}};
  EXPECT_EQ(runTriggerScript(library, nullptr, unknown, {.startClip = "ready"}).status().code(),
            StatusCode::NotFound);
}

TEST(FootContact, FeetOnTheFloorArePlantedAndSlidingIsMeasured) {
  // Two upper-body clips standing 30 cm apart: each alone keeps its feet planted; a cross-fade
  // between them drags the feet sideways by the distance between the stands.
  auto rig = test::sharedRig(JointSet::kinectV1());
  std::vector<std::shared_ptr<const Clip>> clips{
      test::swingClip("left", rig, 3.0, {.seed = 1, .upperBodyOnly = true}),
      test::swingClip(
          "right", rig, 3.0,
          {.seed = 2, .root = Eigen::Vector3f(0.3F, 0.0F, 2.5F), .upperBodyOnly = true})};
  auto library = std::make_shared<const ClipLibrary>(ClipLibrary::fromClips(rig, clips).value());
  const FootContact feet(*library, ArtifactParameters{});
  ASSERT_EQ(feet.footCount(), 2);
  EXPECT_LT((feet.up() - Eigen::Vector3f(0, -1, 0)).norm(), 0.05F);  // the spine sways
  for (double t : {0.0, 1.0, 2.9}) {
    EXPECT_TRUE(feet.planted(0, t, 0));
    EXPECT_TRUE(feet.planted(1, t, 1));
  }
  const std::vector<TriggerEvent> events{{1.0, "right"}};
  const auto result = runTriggerScript(
      library, nullptr, events, {.startClip = "left", .method = TransitionMethod::CrossFade});
  ASSERT_TRUE(result.isOk());
  const ArtifactMetrics& m = result->transitions[0].metrics;
  EXPECT_GT(m.plantedSamples, 0);
  // Both feet travel the 0.3 m between the stands (plus the stands' small sway).
  EXPECT_NEAR(m.footSliding, 0.6, 0.08);
}

TEST(ClipLibrary, MapsJointSetsOrRefusesClearly) {
  auto make = [](const JointSet& set, int frames) {
    const Rig rig = test::kinectLikeRig(set);
    SkeletonTrack track("truth", TrackRole::GroundTruth, sharedJointSet(set));
    test::FixtureRandom random(3);
    const std::vector<TrackingState> states(static_cast<std::size_t>(set.size()),
                                            TrackingState::Tracked);
    const std::vector<float> confidence(static_cast<std::size_t>(set.size()), 1.0F);
    for (int f = 0; f < frames; ++f) {
      track.appendFrame(f / 30.0, rig.toPositions(test::randomPose(random, set.size(), 0.5F)),
                        states, confidence);
    }
    return track;
  };
  const SkeletonTrack v1 = make(JointSet::kinectV1(), 20);
  const SkeletonTrack v2 = make(JointSet::kinectV2(), 20);
  // A Kinect v2 clip joins a Kinect v1 library: every v1 joint has a v2 landmark.
  const std::vector<ClipSource> mapped{{.name = "a", .track = &v1}, {.name = "b", .track = &v2}};
  const auto library = ClipLibrary::build(mapped);
  ASSERT_TRUE(library.isOk()) << library.status().describe();
  EXPECT_EQ(library->rig().jointSet().name(), "kinect_v1");
  EXPECT_EQ(library->clip(1).frameCount(), 20);
  // The other way round is refused, naming the joints v1 lacks.
  const std::vector<ClipSource> refused{{.name = "b", .track = &v2}, {.name = "a", .track = &v1}};
  const auto bad = ClipLibrary::build(refused);
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.status().describe().find("clip 'a'"), std::string::npos) << bad.status().describe();
  EXPECT_NE(bad.status().describe().find("Neck"), std::string::npos);
  // A one-frame clip has no length.
  const SkeletonTrack single = make(JointSet::kinectV1(), 1);
  const std::vector<ClipSource> zero{{.name = "a", .track = &v1},
                                     {.name = "still", .track = &single}};
  const auto empty = ClipLibrary::build(zero);
  ASSERT_FALSE(empty.isOk());
  EXPECT_NE(empty.status().describe().find("'still'"), std::string::npos)
      << empty.status().describe();
  // Duplicate names are refused.
  const std::vector<ClipSource> twice{{.name = "a", .track = &v1}, {.name = "a", .track = &v1}};
  EXPECT_FALSE(ClipLibrary::build(twice).isOk());
}

TEST(ClipLibrary, FillsUntrackedSamplesAndResamples) {
  const Rig rig = test::kinectLikeRig(JointSet::kinectV1());
  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  test::FixtureRandom random(5);
  std::vector<std::vector<Eigen::Vector3f>> truth;
  for (int f = 0; f < 9; ++f) {
    truth.push_back(rig.toPositions(test::randomPose(random, 20, 0.3F)));
    std::vector<TrackingState> states(20, TrackingState::Tracked);
    std::vector<Eigen::Vector3f> seen = truth.back();
    if (f == 4) {
      states[7] = TrackingState::NotTracked;  // HandLeft lost for a frame
      seen[7] = Eigen::Vector3f::Zero();
    }
    // Every other frame of a 30 fps stream (timestamps 1/15 s apart).
    track.appendFrame(f / 15.0, seen, states, std::vector<float>(20, 1.0F));
  }
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::uint8_t> usable;
  ASSERT_TRUE(resampleTrack(track, JointSet::kinectV1(), 30.0, 0, -1, positions, usable).isOk());
  ASSERT_EQ(positions.size(), 17U * 20U);  // 0 .. 8/15 s at 30 fps
  // Frame 8 (t = 4/15 s) is the lost sample: filled halfway between its neighbours.
  const Eigen::Vector3f expected = 0.5F * (truth[3][7] + truth[5][7]);
  EXPECT_LT((positions[8 * 20 + 7] - expected).norm(), 1e-6F);
  EXPECT_EQ(usable[8 * 20 + 7], 0);
  EXPECT_EQ(usable[8 * 20 + 6], 2);
  // Frame 1 (t = 1/30 s) lies between source frames 0 and 1.
  EXPECT_LT((positions[1 * 20 + 3] - 0.5F * (truth[0][3] + truth[1][3])).norm(), 1e-6F);
  EXPECT_FALSE(resampleTrack(track, JointSet::kinectV1(), 30.0, 5, 2, positions, usable).isOk());
}

TEST(TransitionScript, ANumberBeyondTheDoubleRangeIsMalformedWithItsLine) {
  const auto events =
      parseTriggerScript("[\n  {\"time\": 1e999, \"clip\": \"hurray\"}\n]", "s.json");
  ASSERT_FALSE(events.isOk());
  EXPECT_EQ(events.status().code(), StatusCode::Malformed);
  EXPECT_NE(events.status().describe().find("s.json, line 2"), std::string::npos)
      << events.status().describe();
  EXPECT_NE(events.status().message().find("1e999 is beyond the range"), std::string::npos);
}

}  // namespace
}  // namespace segue
