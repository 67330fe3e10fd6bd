#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "CliRun.h"
#include "RandomCapture.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"
#include "segue/synth/SynthRecipe.h"

namespace segue {
namespace {

using test::readText;
using test::shellQuoted;

class InfoCommand : public ::testing::Test {
 protected:
  // A capture whose statistics are known by hand: 3 frames of 20 joints; frames 0 and 1 fully
  // tracked, frame 2 with 6 joints inferred and 3 not tracked. Sensor: 51 of 60 samples
  // tracked (85%), 6 inferred (10%), 3 not tracked (5%), 2 of 3 frames fully tracked.
  void SetUp() override {
    test::RandomCaptureSpec spec;
    spec.name = "stretching_arms";
    spec.frames = 3;
    spec.width = 8;
    spec.height = 6;
    Capture capture = test::makeRandomCapture(spec);
    for (SkeletonTrack& track : capture.tracks()) {
      for (std::int64_t f = 0; f < 3; ++f) {
        for (auto& state : track.states(f))
          state = TrackingState::Tracked;
      }
    }
    SkeletonTrack& sensor = capture.tracks()[0];
    for (int j = 0; j < 6; ++j)
      sensor.states(2)[static_cast<std::size_t>(j)] = TrackingState::Inferred;
    for (int j = 6; j < 9; ++j) {
      sensor.states(2)[static_cast<std::size_t>(j)] = TrackingState::NotTracked;
    }
    ASSERT_TRUE(writeNativeCapture(capture, capturePath_).isOk());
  }

  test::CliRunResult run(const std::string& arguments) const {
    return test::runSegue(arguments, scratch_.path());
  }

  void writeSessionFile() const {
    std::ofstream(scratch_ / "session.segue.json") << R"({"format": "segue-session", "version": 1,
      "name": "gymnastics",
      "captures": [{"name": "stretching_arms", "path": "captures/stretching_arms"}],
      "parameters": {"fit.threshold_m": 0.1, "similarity.window": 5,
                     "graph.features": ["Head", "HandLeft"]},
      "results": {}})";
  }

  test::ScratchDir scratch_{"cli-info"};
  std::filesystem::path capturePath_ = scratch_ / "captures" / "stretching_arms";
};

TEST_F(InfoCommand, PrintsTheCountsOfACapture) {
  const test::CliRunResult result = run("info " + shellQuoted(capturePath_.string()));
  ASSERT_EQ(result.exitCode, 0) << result.err;
  for (const char* expected :
       {"capture stretching_arms\n", "  frames      3\n", "  fps         30\n",
        "  duration    0.100 s\n", "  joint set   kinect_v1 (20 joints)\n",
        "  depth       8x6, fx 36.25 fy 36.5 cx 3.5 cy 2.75\n", "  tracks      2\n",
        "    sensor (sensor, kinect_v1): tracked 85.0%, inferred 10.0%, not tracked 5.0%; 2 of 3 "
        "frames fully tracked\n",
        "    truth (truth, kinect_v1): tracked 100.0%, inferred 0.0%, not tracked 0.0%; 3 of 3 "
        "frames fully tracked\n",
        "  markers     2\n", "  segments    1\n"}) {
    EXPECT_NE(result.out.find(expected), std::string::npos) << expected << "in:\n" << result.out;
  }
}

TEST_F(InfoCommand, JsonReportHasTheSameNumbers) {
  const test::CliRunResult result = run("info --json " + shellQuoted(capturePath_.string()));
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["kind"], "capture");
  EXPECT_EQ(report["frames"], 3);
  EXPECT_EQ(report["fps"], 30.0);
  EXPECT_EQ(report["depth"]["width"], 8);
  EXPECT_EQ(report["depth"]["frames"], 3);
  EXPECT_EQ(report["joint_set"]["joints"], 20);
  ASSERT_EQ(report["tracks"].size(), 2U);
  const auto& sensor = report["tracks"][0];
  EXPECT_EQ(sensor["role"], "sensor");
  EXPECT_DOUBLE_EQ(sensor["tracked_percent"].get<double>(), 85.0);
  EXPECT_DOUBLE_EQ(sensor["inferred_percent"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(sensor["not_tracked_percent"].get<double>(), 5.0);
  EXPECT_EQ(sensor["frames_fully_tracked"], 2);
  EXPECT_EQ(report["markers"], 2);
}

TEST_F(InfoCommand, PrintsASessionWithItsParametersAndCaptures) {
  writeSessionFile();
  for (const std::string& target :
       {(scratch_ / "session.segue.json").string(), scratch_.path().string()}) {
    const test::CliRunResult result = run("info " + shellQuoted(target));
    ASSERT_EQ(result.exitCode, 0) << result.err;
    for (const char* expected :
         {"session gymnastics\n", "  captures    1\n", "  parameters  3\n",
          "    fit.threshold_m = 0.1\n", "    graph.features = [Head, HandLeft]\n",
          "    similarity.window = 5\n", "capture stretching_arms\n", "  frames      3\n",
          "2 of 3 frames fully tracked"}) {
      EXPECT_NE(result.out.find(expected), std::string::npos) << expected << "in:\n" << result.out;
    }
  }
  const test::CliRunResult json =
      run("info --json " + shellQuoted((scratch_ / "session.segue.json").string()));
  ASSERT_EQ(json.exitCode, 0) << json.err;
  const auto report = nlohmann::json::parse(json.out);
  EXPECT_EQ(report["kind"], "session");
  EXPECT_EQ(report["captures"][0]["frames"], 3);
  EXPECT_EQ(report["parameters"]["similarity.window"], 5);
}

TEST_F(InfoCommand, MissingPathIsADataError) {
  const test::CliRunResult result = run("info " + shellQuoted((scratch_ / "nowhere").string()));
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.err.find("segue info: "), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("nowhere"), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty());
}

TEST_F(InfoCommand, DamagedCaptureNamesTheFileAndLine) {
  std::ofstream(capturePath_ / "truth.csv", std::ios::app) << "3,9,oops\n";
  const test::CliRunResult result = run("info " + shellQuoted(capturePath_.string()));
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.err.find("truth.csv, line 5"), std::string::npos) << result.err;
}

TEST_F(InfoCommand, BadCommandLinesAreUsageErrors) {
  EXPECT_EQ(run("info --bogus " + shellQuoted(capturePath_.string())).exitCode, 2);
  EXPECT_EQ(run("info").exitCode, 2);
  EXPECT_EQ(run("info a b").exitCode, 2);
}

TEST_F(InfoCommand, HelpDescribesTheCommand) {
  const test::CliRunResult result = run("info --help");
  EXPECT_EQ(result.exitCode, 0);
  EXPECT_NE(result.out.find("--json"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("session"), std::string::npos);
}

}  // namespace
}  // namespace segue

namespace segue {
namespace {

// The generated sample sessions, as a user first meets them: `segue info --json` on each gives
// every capture with its frames, depth stream and both tracks.
TEST(InfoCommandOnSamples, EachSampleSessionReportsItsCapturesAndCounts) {
  const struct {
    const char* name;
    std::size_t captures;
    int frames;
  } samples[] = {{"gymnastics", 4, 600}, {"greetings", 4, 450}};
  for (const auto& sample : samples) {
    SCOPED_TRACE(sample.name);
    const auto folder = test::sampleSessionsDir() / sample.name;
    auto recipe = readSynthRecipe(folder / "recipe.json");
    ASSERT_TRUE(recipe.isOk()) << recipe.status().describe();
    if (!recipeIsUpToDate(*recipe, folder / "captures")) {
      GTEST_SKIP() << "sample frames not generated (build the sample_sessions target)";
    }
    test::ScratchDir scratch("cli-info-samples");
    const auto result = test::runSegue("info --json " + test::shellQuoted(folder), scratch.path());
    ASSERT_EQ(result.exitCode, 0) << result.err;
    const auto report = nlohmann::json::parse(result.out);
    EXPECT_EQ(report["kind"], "session");
    EXPECT_EQ(report["name"], sample.name);
    ASSERT_EQ(report["captures"].size(), sample.captures);
    for (const auto& capture : report["captures"]) {
      EXPECT_EQ(capture["frames"], sample.frames) << capture["name"];
      EXPECT_EQ(capture["fps"], 30.0);
      EXPECT_EQ(capture["depth"]["frames"], sample.frames);
      EXPECT_EQ(capture["depth"]["width"], 640);
      EXPECT_EQ(capture["depth"]["height"], 480);
      EXPECT_EQ(capture["joint_set"]["joints"], 20);
      EXPECT_GE(capture["markers"].get<int>(), 2);  // repetitions
      ASSERT_EQ(capture["tracks"].size(), 2U);
      for (const auto& track : capture["tracks"]) {
        EXPECT_EQ(track["frames"], sample.frames);
        if (track["role"] == "truth") {
          EXPECT_EQ(track["tracked_percent"], 100.0);
        } else {  // the simulated sensor infers or loses some joints, as a Kinect does
          EXPECT_EQ(track["role"], "sensor");
          EXPECT_LT(track["tracked_percent"].get<double>(), 100.0);
        }
      }
    }
  }
}

// A small synthetic capture whose capture.json gives `fps` as the text `value`.
void writeCaptureWithFps(const std::filesystem::path& capture, const std::string& value,
                         const test::ScratchDir& scratch) {
  ASSERT_EQ(test::runSegue("synth --motion ready --duration 1 --width 64 --height 48 --out " +
                               test::shellQuoted(capture) + " -q",
                           scratch.path())
                .exitCode,
            0);
  std::string json = test::readText(capture / "capture.json");
  const std::string written = "\"fps\": 30.0";
  const std::size_t fps = json.find(written);
  ASSERT_NE(fps, std::string::npos);
  json.replace(fps, written.size(), "\"fps\": " + value);
  std::ofstream(capture / "capture.json", std::ios::binary) << json;
}

TEST(InfoCommandOnBadNumbers, ANumberBeyondTheDoubleRangeInCaptureOrSessionIsAnErrorNotACrash) {
  test::ScratchDir scratch("info-range");
  const auto capture = scratch / "C";
  ASSERT_NO_FATAL_FAILURE(writeCaptureWithFps(capture, "1e400", scratch));
  const test::CliRunResult info =
      test::runSegue("info " + test::shellQuoted(capture), scratch.path());
  EXPECT_EQ(info.exitCode, 1) << info.err;
  EXPECT_NE(info.err.find("capture.json, line"), std::string::npos) << info.err;
  EXPECT_NE(info.err.find("1e400 is beyond the range of a double"), std::string::npos) << info.err;

  const auto session = scratch / "s.segue.json";
  std::ofstream(session, std::ios::binary)
      << "{\n  \"format\": \"segue-session\",\n  \"version\": 1,\n  \"parameters\": "
         "{\"fit.threshold\": 1e400}\n}\n";
  const test::CliRunResult opened =
      test::runSegue("info " + test::shellQuoted(session), scratch.path());
  EXPECT_EQ(opened.exitCode, 1) << opened.err;
  EXPECT_NE(opened.err.find("beyond the range of a double"), std::string::npos) << opened.err;
}

// A rate no recording has (1e308 frames per second) is refused where it is read: accepted, the
// loop search and the graph sized their buffers from it and aborted.
TEST(InfoCommandOnBadNumbers, AnAbsurdFrameRateIsRefusedWhereItIsRead) {
  test::ScratchDir scratch("info-absurd-rate");
  const auto capture = scratch / "C";
  ASSERT_NO_FATAL_FAILURE(writeCaptureWithFps(capture, "1e308", scratch));
  const std::string commands[] = {
      "info ", "similarity --loops --out " + test::shellQuoted(scratch / "m.npy") + " "};
  for (const std::string& command : commands) {
    const test::CliRunResult run =
        test::runSegue(command + test::shellQuoted(capture), scratch.path());
    EXPECT_EQ(run.exitCode, 1) << command << run.err;
    EXPECT_NE(run.err.find("capture.json"), std::string::npos) << command << run.err;
    EXPECT_NE(run.err.find("fps must lie in (0, 10000]"), std::string::npos) << command << run.err;
  }
}

}  // namespace
}  // namespace segue
