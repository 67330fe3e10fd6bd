// segue transition and segue transition-lab, run as a user would: on native captures written
// from procedural motions, checking files, determinism and the exit codes of bad input.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../core/animation/AnimationFixtures.h"
#include "CliRun.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

using test::readText;
using test::shellQuoted;

class TransitionCommand : public ::testing::Test {
 protected:
  // Three captures of procedural motion (truth tracks, 30 fps) with two repetition markers each:
  // the clips are the frames between the markers.
  void SetUp() override {
    const Rig rig = test::kinectLikeRig(JointSet::kinectV1());
    const char* names[] = {"ready", "greeting", "hurray"};
    for (int c = 0; c < 3; ++c) {
      const auto poses = test::swingPoses(
          rig, 4.0, 30.0,
          {.amplitude = 0.3F + 0.2F * c, .seed = static_cast<std::uint64_t>(c + 1)});
      Capture capture(names[c], 30.0);
      SkeletonTrack track("truth", TrackRole::GroundTruth, sharedJointSet(JointSet::kinectV1()));
      for (std::size_t f = 0; f < poses.size(); ++f) {
        track.appendFrame(static_cast<double>(f) / 30.0, rig.toPositions(poses[f]),
                          std::vector<TrackingState>(20, TrackingState::Tracked),
                          std::vector<float>(20, 1.0F));
      }
      capture.addTrack(std::move(track));
      capture.markers().push_back({15, "repetition"});
      capture.markers().push_back({90, "repetition"});
      const auto folder = scratch_ / names[c];
      ASSERT_TRUE(writeNativeCapture(capture, folder).isOk());
      captures_ += " " + shellQuoted(folder.string());
    }
    std::ofstream(scratch_ / "events.json") << R"([{"time": 1.0, "clip": "hurray"},
                                                   {"time": 2.5, "clip": "greeting"}])";
  }

  test::CliRunResult run(const std::string& arguments) const {
    return test::runSegue(arguments, scratch_.path());
  }

  std::string transition(const std::string& script, const std::string& stem,
                         const std::string& extra = "") const {
    return "transition" + captures_ + " --script " + shellQuoted((scratch_ / script).string()) +
           " --start ready --out " + shellQuoted((scratch_ / (stem + ".bvh")).string()) +
           " --csv " + shellQuoted((scratch_ / (stem + ".csv")).string()) + " --metrics " +
           shellQuoted((scratch_ / (stem + ".json")).string()) + " " + extra;
  }

  test::ScratchDir scratch_{"cli-transition"};
  std::string captures_;
};

TEST_F(TransitionCommand, WritesTheAnimationAndItsMetrics) {
  const test::CliRunResult result = run(transition("events.json", "a"));
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.out.find("ready -> hurray"), std::string::npos) << result.out;
  const auto metrics = nlohmann::json::parse(readText(scratch_ / "a.json"));
  ASSERT_EQ(metrics["transitions"].size(), 2U);
  // The clips are frames 15..89: 2.467 s. At t = 1 s, s = 0.405 -> blend.
  EXPECT_EQ(metrics["transitions"][0]["applied"], "blend");
  EXPECT_NEAR(metrics["transitions"][0]["s"].get<double>(), 1.0 / (74.0 / 30.0), 1e-9);
  EXPECT_EQ(metrics["clips"][0]["frames"], 75);
  EXPECT_LT(metrics["transitions"][1]["metrics"]["boneLengthError"].get<double>(), 1e-5);
  const std::string bvh = readText(scratch_ / "a.bvh");
  EXPECT_EQ(bvh.rfind("HIERARCHY\nROOT HipCenter", 0), 0U);
  // 2.5 s + 2.467 s of greeting at 30 fps: frames 0 .. 149.
  EXPECT_NE(bvh.find("Frames: 150\n"), std::string::npos);
  EXPECT_NE(readText(scratch_ / "a.csv").find("weight_hurray"), std::string::npos);
}

TEST_F(TransitionCommand, ReplaysBitIdentically) {
  for (const char* method : {"policy", "inertialization", "spline"}) {
    const std::string option = std::string("--method ") + method;
    ASSERT_EQ(run(transition("events.json", "first", option)).exitCode, 0);
    ASSERT_EQ(run(transition("events.json", "second", option)).exitCode, 0);
    for (const char* extension : {".bvh", ".csv", ".json"}) {
      EXPECT_EQ(readText(scratch_ / (std::string("first") + extension)),
                readText(scratch_ / (std::string("second") + extension)))
          << method << extension;
    }
  }
}

TEST_F(TransitionCommand, BadInputFailsClearlyAndWritesNothing) {
  auto expectFailure = [&](const std::string& script, const std::string& extra, int code,
                           const char* fragment) {
    const test::CliRunResult result = run(transition(script, "bad", extra));
    EXPECT_EQ(result.exitCode, code) << result.err;
    EXPECT_NE(result.err.find(fragment), std::string::npos) << result.err;
    for (const char* extension : {".bvh", ".csv", ".json"}) {
      EXPECT_FALSE(std::filesystem::exists(scratch_ / (std::string("bad") + extension)))
          << fragment;
    }
  };
  std::ofstream(scratch_ / "unknown.json") << R"([{"time": 1.0, "clip": "hurra"}])";
  expectFailure("unknown.json", "", 1, "unknown clip 'hurra'");
  std::ofstream(scratch_ / "order.json")
      << R"([{"time": 2.0, "clip": "hurray"}, {"time": 1.0, "clip": "ready"}])";
  expectFailure("order.json", "", 1, "increasing time order");
  std::ofstream(scratch_ / "broken.json") << "[{\"time\": 1.0,\n \"clip\": }]";
  expectFailure("broken.json", "", 1, "line 2");
  expectFailure("events.json", "--threshold nan", 1, "threshold");
  expectFailure("events.json", "--min-weight nan", 1, "blend weights");
  expectFailure("events.json", "--method teleport", 2, "teleport");
  expectFailure("events.json", "--pose-space positions --method spline", 1, "local rotations");
  expectFailure("missing.json", "", 1, "cannot open");
  // A one-frame clip has no length.
  Capture still("still", 30.0);
  SkeletonTrack track("truth", TrackRole::GroundTruth, sharedJointSet(JointSet::kinectV1()));
  track.appendFrame(
      0.0, test::kinectLikeRig(JointSet::kinectV1()).toPositions(LocalPose::identity(20)),
      std::vector<TrackingState>(20, TrackingState::Tracked), std::vector<float>(20, 1.0F));
  still.addTrack(std::move(track));
  ASSERT_TRUE(writeNativeCapture(still, scratch_ / "still").isOk());
  const test::CliRunResult zero =
      run(transition("events.json", "bad", shellQuoted((scratch_ / "still").string())));
  EXPECT_EQ(zero.exitCode, 1);
  EXPECT_NE(zero.err.find("'still'"), std::string::npos) << zero.err;
  // An output folder that does not exist: nothing is written anywhere.
  const test::CliRunResult folder = run(
      "transition" + captures_ + " --script " + shellQuoted((scratch_ / "events.json").string()) +
      " --start ready --out " + shellQuoted((scratch_ / "nowhere" / "a.bvh").string()) + " --csv " +
      shellQuoted((scratch_ / "bad.csv").string()));
  EXPECT_EQ(folder.exitCode, 1);
  EXPECT_FALSE(std::filesystem::exists(scratch_ / "bad.csv"));
}

// A session's policy.threshold is the T both commands play with, unless --threshold says
// otherwise: at t = 1 s the source has played s = 0.405 of its clip, which blends under the
// paper's T = 0.6 and cross-fades under the session's T = 0.3.
TEST_F(TransitionCommand, BothCommandsTakeTheirThresholdFromTheSession) {
  std::ofstream(scratch_ / "policy.segue.json") << R"({"format": "segue-session", "version": 1,
    "name": "policy", "captures": [{"name": "ready", "path": "ready"},
    {"name": "greeting", "path": "greeting"}, {"name": "hurray", "path": "hurray"}],
    "parameters": {"policy.threshold": 0.3}})";
  const std::string session = " " + shellQuoted((scratch_ / "policy.segue.json").string());
  const std::string play = " --script " + shellQuoted((scratch_ / "events.json").string()) +
                           " --start ready --out " + shellQuoted((scratch_ / "s.bvh").string()) +
                           " --metrics " + shellQuoted((scratch_ / "s.json").string()) + " -q";
  ASSERT_EQ(run("transition" + session + play).exitCode, 0);
  auto metrics = nlohmann::json::parse(readText(scratch_ / "s.json"));
  EXPECT_DOUBLE_EQ(metrics["parameters"]["threshold"].get<double>(), 0.3);
  EXPECT_EQ(metrics["transitions"][0]["applied"], "crossfade");

  ASSERT_EQ(run("transition" + session + play + " --threshold 0.6").exitCode, 0);
  metrics = nlohmann::json::parse(readText(scratch_ / "s.json"));
  EXPECT_EQ(metrics["transitions"][0]["applied"], "blend");

  const auto out = scratch_ / "session-lab";
  ASSERT_EQ(run("transition-lab" + session + " --out " + shellQuoted(out.string()) +
                " --fractions 0.5 --methods policy --no-plots -q")
                .exitCode,
            0);
  const auto summary = nlohmann::json::parse(readText(out / "transition-lab.json"));
  EXPECT_DOUBLE_EQ(summary["parameters"]["threshold"].get<double>(), 0.3);
}

TEST_F(TransitionCommand, LabWritesItsTables) {
  const auto out = scratch_ / "lab";
  const test::CliRunResult result =
      run("transition-lab" + captures_ + " --out " + shellQuoted(out.string()) +
          " --fractions 0.3,0.9 --methods crossfade,blend,immediate --no-plots -q");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const std::string table = readText(out / "transition-lab.csv");
  // 6 ordered pairs x 2 fractions x 3 methods, plus the header.
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 1 + 36);
  const auto summary = nlohmann::json::parse(readText(out / "transition-lab.json"));
  EXPECT_EQ(summary["crossovers"].size(), 6U);
  EXPECT_EQ(summary["meansOverPairs"]["crossfade"]["bounce"].size(), 2U);
  EXPECT_TRUE(std::filesystem::exists(out / "transition-lab-summary.csv"));
  const test::CliRunResult unknown =
      run("transition-lab" + captures_ + " --out " + shellQuoted(out.string()) + " --methods warp");
  EXPECT_EQ(unknown.exitCode, 1);
  EXPECT_NE(unknown.err.find("unknown method 'warp'"), std::string::npos);
}

// The plots need no display: with DISPLAY unset, every metric's figure is written in the asked
// format and nothing mentions X.
TEST_F(TransitionCommand, LabDrawsItsPlotsWithoutADisplay) {
  ::unsetenv("DISPLAY");
  for (const char* format : {"png", "pdf"}) {
    SCOPED_TRACE(format);
    const auto out = scratch_ / (std::string("lab-") + format);
    const test::CliRunResult result =
        run("transition-lab" + captures_ + " --out " + shellQuoted(out.string()) +
            " --fractions 0.3,0.9 --methods crossfade,blend --plot-format " + format + " -q");
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_EQ(result.err.find("display"), std::string::npos) << result.err;
    for (const char* metric : {"bounce", "jerkEnergy", "footSliding", "naturalnessMax"}) {
      const std::string figure = readText(out / "plots" / (std::string(metric) + "." + format));
      ASSERT_GT(figure.size(), 100U) << metric;
      EXPECT_EQ(figure.substr(1, 3), std::string(format) == "png" ? "PNG" : "PDF") << metric;
    }
  }
}

}  // namespace
}  // namespace segue
