// `segue animate` on a small synthetic session: the person's clouds along a walk as a PLY
// sequence PCL reads back, a report of every seam's jump against the clip's own motion and, with
// the session's recipe, against the true body; bad inputs are refused by name.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "CliRun.h"
#include "ReadText.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"
#include "segue/cloud/PointCloudFile.h"
#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

class AnimateCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = std::make_unique<test::ScratchDir>("cli-animate");
    session_ =
        test::writeSyntheticSession(
            scratch_->path() / "session",
            {{.motion = "swinging_arms", .seconds = 5.0, .seed = 3, .width = 160, .colour = true}})
            .value();
    // The recipe that makes the same capture: truth errors become available.
    std::ofstream(scratch_->path() / "session" / "recipe.json")
        << R"({"format": "segue-synth-recipe", "version": 1, "captures": [)"
        << R"({"name": "swinging_arms", "motion": "swinging_arms", "seed": 3, "duration": 5,)"
        << R"( "width": 160, "height": 120}]})";
  }
  static void TearDownTestSuite() { scratch_.reset(); }
  static std::unique_ptr<test::ScratchDir> scratch_;
  static std::filesystem::path session_;
};
std::unique_ptr<test::ScratchDir> AnimateCommandTest::scratch_;
std::filesystem::path AnimateCommandTest::session_;

TEST_F(AnimateCommandTest, AWalkBecomesAPlySequenceWithSeamAndTruthMeasures) {
  const auto out = *scratch_ / "animation";
  const auto result = test::runSegue("animate " + test::shellQuoted(session_.parent_path()) +
                                         " --walk 4 --out " + test::shellQuoted(out) + " -q",
                                     scratch_->path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const auto report = nlohmann::json::parse(test::readText(out / "report.json"));
  const auto frames = report["frames"].get<std::int64_t>();
  ASSERT_GT(frames, 100);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out))
    files += entry.path().extension() == ".ply" ? 1 : 0;
  EXPECT_EQ(files, frames);
  for (const std::int64_t f : {std::int64_t{0}, frames / 2, frames - 1}) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06lld.ply", static_cast<long long>(f));
    const auto cloud = readPointCloudFile(out / name);
    ASSERT_TRUE(cloud) << cloud.status().describe();
    EXPECT_GT(cloud->points.size(), 100U) << name;
  }
  EXPECT_EQ(report["held_frames"].get<int>(), 0);
  // The capture's colour is registered to its depth: every frame keeps the camera's colours.
  EXPECT_EQ(report["coloured_frames"].get<std::int64_t>(), frames);
  EXPECT_EQ(report["bindings"][0]["bound_frames"].get<int>(), 150);
  ASSERT_FALSE(report["seams"].empty());
  EXPECT_EQ(report["truth"], "synthetic body") << report["truth_note"];
  const double withinP95 = report["naive"]["within_clip_jump_p95_m"].get<double>();
  for (const auto& seam : report["seams"]) {
    EXPECT_GT(seam["jump_m"].get<double>(), 0.0);
    // The clouds of a motion graph's seam move no more than the clip itself does.
    EXPECT_LE(seam["jump_naive_m"].get<double>(), 1.5 * withinP95);
    EXPECT_LT(seam["truth_surface_m"].get<double>(), 0.03);
  }
  EXPECT_NE(result.out.find("within-clip jump"), std::string::npos) << result.out;
}

TEST_F(AnimateCommandTest, TheCachedBindingIsReused) {
  const auto first =
      test::runSegue("animate " + test::shellQuoted(session_.parent_path()) + " --walk 2 --out " +
                         test::shellQuoted(*scratch_ / "again-1"),
                     scratch_->path());
  ASSERT_EQ(first.exitCode, 0) << first.err;
  // Stretching bones poses the same bound clouds: the binding is still the cached one.
  const auto second = test::runSegue("animate " + test::shellQuoted(session_.parent_path()) +
                                         " --walk 2 --stretch-bones --out " +
                                         test::shellQuoted(*scratch_ / "again-2"),
                                     scratch_->path());
  ASSERT_EQ(second.exitCode, 0) << second.err;
  EXPECT_NE(second.err.find("(cached)"), std::string::npos) << second.err;
  const auto report = nlohmann::json::parse(test::readText(*scratch_ / "again-2" / "report.json"));
  EXPECT_TRUE(report["stretch_bones"].get<bool>());
  EXPECT_FALSE(
      nlohmann::json::parse(test::readText(*scratch_ / "again-1" / "report.json"))["stretch_bones"]
          .get<bool>());
}

TEST_F(AnimateCommandTest, AVideoFromAnOrbitingCameraIsWritten) {
  const auto video = *scratch_ / "walk.mp4";
  const auto result =
      test::runSegue("animate " + test::shellQuoted(session_.parent_path()) + " --walk 2 --video " +
                         test::shellQuoted(video) + " --orbit 180 --out " +
                         test::shellQuoted(*scratch_ / "video") + " -q",
                     scratch_->path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  ASSERT_TRUE(std::filesystem::exists(video));
  EXPECT_GT(std::filesystem::file_size(video), 10000U);
  // An MP4 file begins with its 'ftyp' box (frame count and codec: AnimationExport tests).
  EXPECT_EQ(test::readText(video).substr(4, 4), "ftyp");
}

TEST_F(AnimateCommandTest, PngFramesTakeTheCamerasColoursUnlessAskedForDepth) {
  std::string frames[2];
  for (int byDepth = 0; byDepth < 2; ++byDepth) {
    const auto folder = *scratch_ / (byDepth ? "png-depth" : "png-camera");
    const auto result = test::runSegue(
        "animate " + test::shellQuoted(session_.parent_path()) + " --walk 2 --png " +
            test::shellQuoted(folder) + (byDepth ? " --video-by-depth" : "") + " --out " +
            test::shellQuoted(*scratch_ / (byDepth ? "png-depth-ply" : "png-camera-ply")) + " -q",
        scratch_->path());
    ASSERT_EQ(result.exitCode, 0) << result.err;
    frames[byDepth] = test::readText(folder / "frame_00000.png");
    ASSERT_GT(frames[byDepth].size(), 1000U);
  }
  // The capture's colour is registered: the same frame, seen by the same camera, is drawn in
  // other colours.
  EXPECT_NE(frames[0], frames[1]);
}

TEST_F(AnimateCommandTest, BadInputsAreRefusedByName) {
  const auto avi = test::runSegue("animate " + test::shellQuoted(session_.parent_path()) +
                                      " --walk 2 --video walk.avi --out " +
                                      test::shellQuoted(*scratch_ / "bad") + " -q",
                                  scratch_->path());
  EXPECT_EQ(avi.exitCode, 2);
  EXPECT_NE(avi.err.find("H.264 (.mp4) or Theora (.ogv)"), std::string::npos) << avi.err;
  const auto blend = test::runSegue("animate " + test::shellQuoted(session_.parent_path()) +
                                        " --walk 2 --blend sideways --out " +
                                        test::shellQuoted(*scratch_ / "bad") + " -q",
                                    scratch_->path());
  EXPECT_EQ(blend.exitCode, 2);
  EXPECT_NE(blend.err.find("--blend must be none, dissolve or morph"), std::string::npos)
      << blend.err;
  const auto walk = test::runSegue("animate " + test::shellQuoted(session_.parent_path()) +
                                       " --walk nowhere:1-2 --out " +
                                       test::shellQuoted(*scratch_ / "bad") + " -q",
                                   scratch_->path());
  EXPECT_NE(walk.exitCode, 0);
  EXPECT_NE(walk.err.find("--walk"), std::string::npos) << walk.err;
  EXPECT_FALSE(std::filesystem::exists(*scratch_ / "bad" / "report.json"));

  // A capture of skeletons alone has no cloud to animate.
  SynthSpec spec;
  spec.motion = "swinging_arms";
  spec.durationSeconds = 5.0;
  spec.seed = 3;
  SyntheticCapture made = makeSyntheticCapture(spec).value();
  made.capture.setDepthSource(nullptr);
  const auto skeletons = *scratch_ / "skeletons-only";
  ASSERT_TRUE(writeNativeCapture(made.capture, skeletons).isOk());
  const auto noDepth =
      test::runSegue("animate " + test::shellQuoted(skeletons) + " --walk 2 --out " +
                         test::shellQuoted(*scratch_ / "bad") + " -q",
                     scratch_->path());
  EXPECT_EQ(noDepth.exitCode, 1);
  EXPECT_NE(noDepth.err.find("capture 'swinging_arms' has no depth frames"), std::string::npos)
      << noDepth.err;
  EXPECT_FALSE(std::filesystem::exists(*scratch_ / "bad" / "report.json"));
}

}  // namespace
}  // namespace segue
