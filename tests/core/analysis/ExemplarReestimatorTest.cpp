#include "segue/analysis/ExemplarReestimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ReestimationScene.h"

namespace segue {
namespace {

// The scene's body puts its surface 0.10-0.11 m from the true joints on average (a torso is
// thick): the paper's 0.1 m would pass almost nothing, so the tests use 0.12 m.
constexpr double kThreshold = 0.12;

ReestimationResult runOrFail(const ExemplarReestimatorOptions& options,
                             std::span<const ReestimationInput> inputs) {
  auto result = ExemplarReestimator(options).run(inputs);
  EXPECT_TRUE(result.isOk()) << result.status().describe();
  return result.isOk() ? std::move(result).value() : ReestimationResult{};
}

void expectSameChoices(const ReestimationResult& a, const ReestimationResult& b) {
  ASSERT_EQ(a.captures.size(), b.captures.size());
  for (std::size_t c = 0; c < a.captures.size(); ++c) {
    ASSERT_EQ(a.captures[c].frames.size(), b.captures[c].frames.size());
    for (std::size_t f = 0; f < a.captures[c].frames.size(); ++f) {
      const auto& x = a.captures[c].frames[f];
      const auto& y = b.captures[c].frames[f];
      ASSERT_EQ(x.exemplarCapture, y.exemplarCapture) << "capture " << c << " frame " << f;
      ASSERT_EQ(x.exemplarFrame, y.exemplarFrame) << "capture " << c << " frame " << f;
      ASSERT_EQ(x.status, y.status) << "capture " << c << " frame " << f;
      if (!std::isnan(x.fitAfter)) {
        ASSERT_EQ(x.fitAfter, y.fitAfter);
      }
    }
  }
}

class ReestimationOnScene : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::makeScene(test::SceneOptions{
        .frames = 300, .pointsPerFrame = 500, .errorRunProbability = 0.03, .seed = 11});
    views_ = scene_.views();
    input_ = {"arms", &scene_.sensor, views_, &scene_.truth};
  }
  test::Scene scene_;
  std::vector<PointSetView> views_;
  ReestimationInput input_;
};

TEST_F(ReestimationOnScene, ValidFractionRisesAndSkeletonsMoveTowardTheTruth) {
  const auto result = runOrFail({.thresholdMetres = kThreshold}, std::span(&input_, 1));
  ASSERT_EQ(result.captures.size(), 1U);
  const auto& capture = result.captures[0];
  const auto& s = capture.summary;
  EXPECT_EQ(s.frames, 300);
  EXPECT_EQ(s.valid + s.exemplar + s.reestimated + s.rejected, s.frames);
  EXPECT_GT(s.reestimated, 0);
  EXPECT_GT(s.fractionValidAfter(), s.fractionValidBefore() + 0.05);
  // The truth itself passes (the body model fits its skeleton within the threshold) and the
  // corrupted sensor frames fail: the scene exercises what the method is for.
  std::int64_t corruptedFailing = 0, corrupted = 0;
  for (std::size_t f = 0; f < capture.frames.size(); ++f) {
    if (!scene_.corrupted[f]) continue;
    ++corrupted;
    corruptedFailing += capture.frames[f].fitBefore > kThreshold ? 1 : 0;
  }
  EXPECT_GT(corruptedFailing, corrupted / 2);
  ASSERT_TRUE(capture.truth.has_value());
  const TruthComparison& truth = *capture.truth;
  EXPECT_LT(truth.reestimatedAccepted.overallMetres, truth.sensorAccepted.overallMetres);
  EXPECT_LT(truth.reestimatedChanged.overallMetres, 0.6 * truth.sensorChanged.overallMetres);
  // The re-estimated track: role, frames, rejected frames untracked.
  EXPECT_EQ(capture.track.role(), TrackRole::Reestimated);
  EXPECT_EQ(capture.track.frameCount(), 300);
  EXPECT_TRUE(capture.track.validate().isOk());
  for (std::size_t f = 0; f < capture.frames.size(); ++f) {
    const auto& frame = capture.frames[f];
    if (frame.status == FrameStatus::Reestimated) {
      EXPECT_LE(frame.fitAfter, kThreshold);
      EXPECT_GE(frame.exemplarFrame, 0);
      EXPECT_EQ(capture.frames[static_cast<std::size_t>(frame.exemplarFrame)].status,
                FrameStatus::Exemplar);
      EXPECT_EQ(capture.track.position(static_cast<std::int64_t>(f), 7),
                scene_.sensor.position(frame.exemplarFrame, 7));
    }
    if (frame.status == FrameStatus::Rejected) {
      EXPECT_EQ(capture.track.states(static_cast<std::int64_t>(f))[0], TrackingState::NotTracked);
    }
  }
  std::printf(
      "valid before %.3f after %.3f rejected %.3f; joint error sensor %.4f reestimated %.4f "
      "(changed frames %.4f -> %.4f); exact scores %lld of %lld pairs\n",
      s.fractionValidBefore(), s.fractionValidAfter(), s.fractionRejected(),
      truth.sensorAccepted.overallMetres, truth.reestimatedAccepted.overallMetres,
      truth.sensorChanged.overallMetres, truth.reestimatedChanged.overallMetres,
      static_cast<long long>(result.search.exactScores),
      static_cast<long long>(result.search.poolPairs));
}

TEST(Reestimation, PrunedSearchPicksTheBruteForceExemplarForEveryFrame) {
  const auto scene = test::makeScene(test::SceneOptions{
      .frames = 240, .pointsPerFrame = 300, .errorRunProbability = 0.04, .seed = 12});
  const auto views = scene.views();
  const ReestimationInput input{"arms", &scene.sensor, views, &scene.truth};
  for (FitMeasure measure : {FitMeasure::NearestJoint, FitMeasure::NearestBone}) {
    for (bool align : {false, true}) {
      ExemplarReestimatorOptions options{
          .measure = measure, .thresholdMetres = kThreshold, .alignTranslation = align};
      const auto pruned = runOrFail(options, std::span(&input, 1));
      options.search = ExemplarSearch::BruteForce;
      const auto brute = runOrFail(options, std::span(&input, 1));
      SCOPED_TRACE(std::string(toString(measure)) + (align ? " aligned" : ""));
      expectSameChoices(pruned, brute);
      EXPECT_GT(pruned.search.queries, 0);
      EXPECT_LT(pruned.search.exactScores, brute.search.exactScores);
    }
  }
}

TEST(Reestimation, SessionPoolDrawsOnEveryCaptureAndMatchesBruteForce) {
  const auto a = test::makeScene(test::SceneOptions{
      .frames = 150, .pointsPerFrame = 400, .errorRunProbability = 0.08, .seed = 3});
  const auto b = test::makeScene(
      test::SceneOptions{.frames = 100, .pointsPerFrame = 300, .personDistance = 2.8, .seed = 4});
  const auto va = a.views(), vb = b.views();
  const std::vector<ReestimationInput> inputs{{"a", &a.sensor, va, &a.truth},
                                              {"b", &b.sensor, vb, &b.truth}};
  ExemplarReestimatorOptions options{
      .thresholdMetres = kThreshold, .pool = ExemplarPool::Session, .alignTranslation = true};
  const auto pruned = runOrFail(options, inputs);
  options.search = ExemplarSearch::BruteForce;
  const auto brute = runOrFail(options, inputs);
  expectSameChoices(pruned, brute);
  bool crossCapture = false;
  for (const auto& frame : pruned.captures[0].frames)
    crossCapture = crossCapture || frame.exemplarCapture == 1;
  for (const auto& frame : pruned.captures[1].frames)
    crossCapture = crossCapture || frame.exemplarCapture == 0;
  EXPECT_TRUE(crossCapture);
}

TEST(Reestimation, TiesGoToTheLowestPoolIndexInBothSearches) {
  // Frames 0..9 identical and passing; frames 10..19 have the arm collapsed: every exemplar
  // scores the same, so the first one must win.
  auto scene = test::makeScene(
      test::SceneOptions{.frames = 20, .errorRunProbability = 0.0, .jitterMetres = 0.0});
  for (std::int64_t f = 1; f < 20; ++f) {
    for (int j = 0; j < 20; ++j)
      scene.sensor.position(f, j) = scene.sensor.position(0, j);
    scene.clouds[static_cast<std::size_t>(f)] = scene.clouds[0];
  }
  for (std::int64_t f = 10; f < 20; ++f)
    scene.sensor.position(f, 0) += Eigen::Vector3f(0.8F, 0, 0);
  for (std::int64_t f = 10; f < 20; ++f) {
    for (int j = 4; j < 12; ++j)
      scene.sensor.position(f, j) += Eigen::Vector3f(0.6F, 0.3F, 0);
  }
  const auto views = scene.views();
  const ReestimationInput input{"ties", &scene.sensor, views, nullptr};
  for (ExemplarSearch search : {ExemplarSearch::Pruned, ExemplarSearch::BruteForce}) {
    const auto result =
        runOrFail({.thresholdMetres = kThreshold, .search = search}, std::span(&input, 1));
    for (std::size_t f = 10; f < 20; ++f) {
      EXPECT_EQ(result.captures[0].frames[f].status, FrameStatus::Reestimated);
      EXPECT_EQ(result.captures[0].frames[f].exemplarFrame, 0)
          << toString(search) << " frame " << f;
    }
  }
}

TEST(Reestimation, AllUntrackedCaptureRejectsEveryFrameWithAReason) {
  auto scene = test::makeScene(test::SceneOptions{.frames = 40, .lostProbability = 1.0});
  const auto views = scene.views();
  const ReestimationInput input{"lost", &scene.sensor, views, &scene.truth};
  const auto result = runOrFail({.thresholdMetres = kThreshold}, std::span(&input, 1));
  const auto& s = result.captures[0].summary;
  EXPECT_EQ(s.rejected, 40);
  EXPECT_EQ(s.noSensorSkeleton, 40);
  EXPECT_EQ(s.exemplarCandidates, 0);
  EXPECT_EQ(s.fractionValidAfter(), 0.0);
  for (const auto& frame : result.captures[0].frames) {
    EXPECT_EQ(frame.reason, RejectReason::NoExemplars);
    EXPECT_EQ(frame.sensorProblem, FitProblem::NoUsableJoints);
    EXPECT_TRUE(std::isnan(frame.fitBefore));
  }
}

TEST(Reestimation, BadInputIsAStatusNamingWhatIsWrong) {
  auto scene = test::makeScene(test::SceneOptions{.frames = 30});
  auto views = scene.views();
  const ExemplarReestimator reestimator({});
  EXPECT_FALSE(reestimator.run({}).isOk());

  ReestimationInput shortInput{"short", &scene.sensor, std::span(views).first(10), nullptr};
  auto result = reestimator.run(std::span(&shortInput, 1));
  ASSERT_FALSE(result.isOk());
  EXPECT_NE(result.status().describe().find("30 frames but 10"), std::string::npos);

  scene.clouds[5].y[3] = NAN;
  ReestimationInput nanInput{"nan", &scene.sensor, views, nullptr};
  result = reestimator.run(std::span(&nanInput, 1));
  ASSERT_FALSE(result.isOk());
  EXPECT_EQ(result.status().where().frame, 5);

  ReestimationInput noSensor{"none", nullptr, views, nullptr};
  EXPECT_FALSE(reestimator.run(std::span(&noSensor, 1)).isOk());
  EXPECT_FALSE(ExemplarReestimator({.thresholdMetres = 0.0}).run(std::span(&noSensor, 1)).isOk());

  // A session pool refuses captures of different joint sets.
  scene.clouds[5].y[3] = 0.0F;
  SkeletonTrack v2 = SkeletonTrack::zeros("sensor", TrackRole::Sensor,
                                          sharedJointSet(JointSet::kinectV2()), 30, 30.0);
  const std::vector<ReestimationInput> mixed{{"v1", &scene.sensor, views, nullptr},
                                             {"v2", &v2, views, nullptr}};
  result = ExemplarReestimator({.pool = ExemplarPool::Session}).run(mixed);
  ASSERT_FALSE(result.isOk());
  EXPECT_NE(result.status().message().find("one joint set"), std::string::npos);
  // ... which a per-capture pool accepts (the v2 capture has no tracked joints: all rejected).
  result = ExemplarReestimator({}).run(mixed);
  ASSERT_TRUE(result.isOk()) << result.status().describe();
  EXPECT_EQ(result->captures[1].summary.rejected, 30);
}

}  // namespace
}  // namespace segue
