// `segue fit` and `segue reestimate --refine` on a rendered synthetic capture: a depth-only
// capture (its skeleton tracks removed) gets a fitted track close to the truth it was rendered
// from; refinement turns rejected frames into refined ones; bad inputs are refused by name.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "CliRun.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"
#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

struct Written {
  std::filesystem::path withSkeletons, depthOnly;
  SkeletonTrack truth{"truth", TrackRole::GroundTruth, sharedJointSet(JointSet::kinectV1())};
};

// Two seconds of swinging arms at 320 x 240, written twice: as rendered, and with no skeleton.
const Written& written(const test::ScratchDir& scratch) {
  static Written files = [&] {
    SynthSpec spec;
    spec.motion = "swinging_arms";
    spec.durationSeconds = 2.0;
    spec.seed = 5;
    spec.camera.intrinsics =
        Intrinsics{.width = 320, .height = 240, .fx = 262.5, .fy = 262.5, .cx = 159.5, .cy = 119.5};
    SyntheticCapture made = makeSyntheticCapture(spec).value();
    Written w;
    w.withSkeletons = scratch / "with-skeletons";
    w.depthOnly = scratch / "depth-only";
    NativeWriteOptions options;
    options.pngCompressionLevel = 1;
    EXPECT_TRUE(writeNativeCapture(made.capture, w.withSkeletons, options).isOk());
    w.truth = *made.capture.track(TrackRole::GroundTruth);
    made.capture.tracks().clear();
    EXPECT_TRUE(writeNativeCapture(made.capture, w.depthOnly, options).isOk());
    return w;
  }();
  return files;
}

double meanJointError(const SkeletonTrack& track, const SkeletonTrack& truth) {
  double sum = 0.0;
  std::int64_t samples = 0;
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    for (int j = 0; j < track.jointCount(); ++j) {
      if (track.states(f)[static_cast<std::size_t>(j)] == TrackingState::NotTracked) continue;
      sum += static_cast<double>((track.position(f, j) - truth.position(f, j)).norm());
      ++samples;
    }
  }
  return samples > 0 ? sum / static_cast<double>(samples) : 1e9;
}

class FitCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scratch_ = std::make_unique<test::ScratchDir>("cli-fit"); }
  static void TearDownTestSuite() { scratch_.reset(); }
  static std::unique_ptr<test::ScratchDir> scratch_;
};
std::unique_ptr<test::ScratchDir> FitCommandTest::scratch_;

TEST_F(FitCommandTest, ADepthOnlyCaptureGetsAFittedTrackNearTheTruth) {
  const Written& w = written(*scratch_);
  const auto out = *scratch_ / "fitted";
  const auto report = *scratch_ / "fit.json";
  const auto result =
      test::runSegue("fit " + test::shellQuoted(w.depthOnly) + " --out " + test::shellQuoted(out) +
                         " --report " + test::shellQuoted(report) + " -q",
                     scratch_->path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.out.find("bones from the person's height"), std::string::npos) << result.out;
  const auto json = nlohmann::json::parse(test::readText(report));
  ASSERT_EQ(json["captures"].size(), 1U);
  EXPECT_EQ(json["captures"][0]["not_tracked"].get<int>(), 0);
  EXPECT_EQ(json["captures"][0]["frames_detail"]["status"].size(), 60U);
  const Capture fitted = readNativeCapture(out).value();
  const SkeletonTrack* track = fitted.track(TrackRole::Fitted);
  ASSERT_NE(track, nullptr);
  EXPECT_EQ(track->frameCount(), w.truth.frameCount());
  EXPECT_LT(meanJointError(*track, w.truth), 0.05);
}

TEST_F(FitCommandTest, WithASensorSkeletonItsBonesSizeTheBody) {
  const Written& w = written(*scratch_);
  const auto report = *scratch_ / "fit-sensor.json";
  const auto result = test::runSegue("fit " + test::shellQuoted(w.withSkeletons) + " --report " +
                                         test::shellQuoted(report) + " -q",
                                     scratch_->path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const auto json = nlohmann::json::parse(test::readText(report));
  const auto& entry = json["captures"][0];
  EXPECT_TRUE(entry["bones_from_sensor"].get<bool>());
  // Closer to the truth than the sensor's own skeleton.
  EXPECT_LT(entry["mean_joint_error_m"].get<double>(),
            entry["sensor_mean_joint_error_m"].get<double>());
}

TEST_F(FitCommandTest, RefinementTurnsRejectedFramesIntoRefinedOnes) {
  const Written& w = written(*scratch_);
  const auto report = *scratch_ / "refine.json";
  const auto result = test::runSegue("reestimate " + test::shellQuoted(w.withSkeletons) +
                                         " --refine --report " + test::shellQuoted(report) + " -q",
                                     scratch_->path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const auto json = nlohmann::json::parse(test::readText(report));
  const auto& capture = json["captures"][0];
  EXPECT_GT(json["refinement"]["refined"].get<int>(), 0);
  EXPECT_EQ(json["refinement"]["acceptance"], "body");
  EXPECT_EQ(capture["refined"].get<int>(), json["refinement"]["refined"].get<int>());
  EXPECT_GE(capture["fraction_valid_after"].get<double>(), 0.9);
  const auto& status = capture["frames_detail"]["status"];
  EXPECT_NE(std::find(status.begin(), status.end(), "refined"), status.end());
}

TEST_F(FitCommandTest, BadInputsAreRefusedByName) {
  const Written& w = written(*scratch_);
  // A capture of skeletons alone: nothing to fit to.
  const auto skeletonOnly = *scratch_ / "skeleton-only";
  {
    Capture capture("skeleton only", 30.0);
    capture.addTrack(w.truth);
    ASSERT_TRUE(writeNativeCapture(capture, skeletonOnly).isOk());
  }
  auto result = test::runSegue("fit " + test::shellQuoted(skeletonOnly) + " -q", scratch_->path());
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.err.find("no depth frames"), std::string::npos) << result.err;
  result =
      test::runSegue("fit " + test::shellQuoted(w.depthOnly) + " --seed 1,2 -q", scratch_->path());
  EXPECT_NE(result.exitCode, 0);
  EXPECT_NE(result.err.find("--seed must be x,y,z"), std::string::npos) << result.err;
  result = test::runSegue("fit " + test::shellQuoted(w.depthOnly) + " --bones knees -q",
                          scratch_->path());
  EXPECT_EQ(result.exitCode, 2);
  // A seed where nobody stands: no frame shows a person.
  result = test::runSegue("fit " + test::shellQuoted(w.depthOnly) + " --seed 3,0,1 --no-cache -q",
                          scratch_->path());
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.err.find("no frame shows a person"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace segue
