// `segue analyze` on a small synthetic session with ground truth: the report holds what the
// pipeline found, its figures are real files, and bad input is refused with a message.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "CliRun.h"
#include "SyntheticSession.h"
#include "TestPaths.h"

namespace segue {
namespace {

using test::readText;
using test::shellQuoted;

class AnalyzeCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto written = test::cachedSyntheticSession(
        "cli-analyze", {{.motion = "stretching_arms", .seconds = 8.0, .seed = 5},
                        {.motion = "swinging_arms", .seconds = 6.0, .seed = 6}});
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    sessionFile_ = *written;
  }

  test::CliRunResult run(const std::string& arguments) const {
    return test::runSegue("analyze " + arguments, scratch_.path());
  }

  static inline std::filesystem::path sessionFile_;
  test::ScratchDir scratch_{"cli-analyze"};
};

TEST_F(AnalyzeCommand, ReportHoldsThePipelineAndItsFigures) {
  const auto out = scratch_ / "report";
  // The figures need no X display (a server, a cluster node, CI without Xvfb).
  ::unsetenv("DISPLAY");
  // The paper's threshold (0.1 m): on the synthetic body few sensor skeletons pass it.
  const auto result = run(shellQuoted(sessionFile_) + " --out " + shellQuoted(out) + " -q");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_EQ(result.err.find("display"), std::string::npos) << result.err;
  EXPECT_NE(result.out.find("motion graph:"), std::string::npos) << result.out;

  const auto report = nlohmann::json::parse(readText(out / "report.json"));
  EXPECT_EQ(report["format"], "segue.analysis_report");
  EXPECT_DOUBLE_EQ(report["parameters"]["fit_threshold_m"].get<double>(), 0.1);
  EXPECT_EQ(report["parameters"]["graph_track"], "reestimated");
  ASSERT_EQ(report["captures"].size(), 2U);
  double sensorError = 0.0;
  double reestimatedError = 0.0;
  for (const auto& capture : report["captures"]) {
    SCOPED_TRACE(capture["name"].get<std::string>());
    const auto& r = capture["reestimation"];
    // As in the paper (10 % -> 50 %), exemplars raise the valid fraction well above the
    // sensor's own.
    EXPECT_GT(r["fraction_valid_after"].get<double>(),
              r["fraction_valid_before"].get<double>() + 0.1);
    ASSERT_GT(r["reestimated"].get<int>(), 0);
    sensorError += r["truth_error_m"]["sensor_on_reestimated_frames"].get<double>();
    reestimatedError += r["truth_error_m"]["reestimated_on_reestimated_frames"].get<double>();
    // The truth is smoother than the raw sensor track; so are its repair and the SDK's filter.
    const auto& s = capture["smoothness"];
    for (const char* track : {"raw", "reestimated", "holt", "truth"}) {
      ASSERT_TRUE(s[track].contains("mean_dist_motion_m")) << track;
    }
    // Fig. 4 compares the tracks on the same frames: the pairs every track defines (the
    // re-estimated track's holes are left out of all four means).
    for (const char* track : {"reestimated", "holt", "truth"}) {
      EXPECT_EQ(s[track]["pairs"], s["raw"]["pairs"]) << track;
    }
    EXPECT_GT(s["raw"]["skipped_pairs"].get<int>(), 0);
    const double raw = s["raw"]["mean_dist_motion_m"].get<double>();
    EXPECT_LT(s["truth"]["mean_dist_motion_m"].get<double>(), raw);
    EXPECT_LT(s["reestimated"]["mean_dist_motion_m"].get<double>(), raw);
    EXPECT_LT(s["holt"]["mean_dist_motion_m"].get<double>(), raw);
    EXPECT_TRUE(capture["self_loop"].contains("marked_repetition_s"));
  }
  // Averaged over the clips, the frames it replaced moved closer to the truth.
  EXPECT_LT(reestimatedError, sensorError);
  EXPECT_EQ(report["graph"]["clips"], 2);
  // A clip whose re-estimated track has too many holes may have no self-loop (the sensor's
  // track has one, see below); the report then says why.
  for (const auto& capture : report["captures"]) {
    const auto& loop = capture["self_loop"];
    EXPECT_TRUE(loop.contains("from_frame") ||
                (loop.contains("none") && !loop["none"].get<std::string>().empty()))
        << loop.dump();
  }

  // The Figure 4 table: a header and one row per capture, the common pair count and four
  // numbers each.
  const std::string csv = readText(out / "smoothness.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "capture,pairs,raw_m,reestimated_m,holt_m,truth_m");
  EXPECT_NE(readText(out / "graph.graphml").find("<graphml"), std::string::npos);
  EXPECT_NE(readText(out / "graph.dot").find("digraph"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(readText(out / "graph.json"))["format"], "segue.motion_graph");
  // The figures, as text (SVG) and image (PNG): the bar chart names every capture and series.
  const std::string svg = readText(out / "plots" / "smoothness.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  for (const char* text : {"stretching_arms", "swinging_arms", "Holt", "ground truth", "pairs)"}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
  const std::string png = readText(out / "plots" / "smoothness.png");
  ASSERT_GT(png.size(), 24U);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_TRUE(std::filesystem::exists(out / "plots" / "valid-fractions.svg"));
  EXPECT_TRUE(std::filesystem::exists(out / "plots" / "fit-stretching_arms.svg"));
}

// On the sensor's skeletons (the re-estimated ones have holes where frames were rejected) each
// clip's self-loop spans whole marked repetitions: one on the arm raise, one or two on the
// nearly symmetric swing, which matches itself best a repetition further on.
TEST_F(AnalyzeCommand, SelfLoopsOnTheSensorTrackSpanWholeRepetitions) {
  const auto out = scratch_ / "sensor";
  const auto result = run(shellQuoted(sessionFile_) + " --out " + shellQuoted(out) +
                          " --graph-track sensor --no-plots -q");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const auto report = nlohmann::json::parse(readText(out / "report.json"));
  EXPECT_EQ(report["parameters"]["graph_track"], "sensor");
  for (const auto& capture : report["captures"]) {
    SCOPED_TRACE(capture["name"].get<std::string>());
    const auto& loop = capture["self_loop"];
    ASSERT_TRUE(loop.contains("length_vs_marked")) << loop.dump();
    const double repetitions = loop["length_vs_marked"].get<double>();
    EXPECT_GE(std::round(repetitions), 1.0) << loop.dump();
    EXPECT_NEAR(repetitions, std::round(repetitions), 0.2) << loop.dump();
    if (capture["name"] == "stretching_arms") {
      EXPECT_NEAR(repetitions, 1.0, 0.2);
    }
  }
  EXPECT_EQ(report["graph"]["self_loops"], 2);
  EXPECT_FALSE(std::filesystem::exists(out / "plots"));
}

TEST_F(AnalyzeCommand, BadInputIsRefusedWithAMessage) {
  const auto out = shellQuoted(scratch_ / "bad");
  const auto missing = run(shellQuoted(scratch_ / "nowhere") + " --out " + out + " -q");
  EXPECT_EQ(missing.exitCode, 1);
  EXPECT_NE(missing.err.find("nowhere"), std::string::npos) << missing.err;
  const auto pool = run(shellQuoted(sessionFile_) + " --out " + out + " --pool everything -q");
  EXPECT_EQ(pool.exitCode, 2);
  EXPECT_NE(pool.err.find("--pool"), std::string::npos) << pool.err;
  const auto rule = run(shellQuoted(sessionFile_) + " --out " + out + " --loop-rule best -q");
  EXPECT_EQ(rule.exitCode, 2);
  std::filesystem::create_directories(scratch_ / "taken");
  const auto taken = run(shellQuoted(sessionFile_) + " --out " + shellQuoted(scratch_ / "taken") +
                         " --no-plots -q");
  EXPECT_EQ(taken.exitCode, 1);
  EXPECT_NE(taken.err.find("--force"), std::string::npos) << taken.err;
}

}  // namespace
}  // namespace segue
