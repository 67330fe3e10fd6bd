// `segue reestimate` on a generated sample session: the fast exemplar search picks exactly the
// exemplar the brute-force reference picks, frame by frame, on real rendered depth segmented
// into person clouds, and scores far fewer pairs exactly.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "CliRun.h"
#include "TestPaths.h"
#include "segue/synth/SynthRecipe.h"

namespace segue {
namespace {

nlohmann::json reestimate(const std::filesystem::path& session, const std::string& flags,
                          const test::ScratchDir& scratch, const std::string& name) {
  const auto report = scratch / (name + ".json");
  const auto result = test::runSegue("reestimate " + test::shellQuoted(session) + " " + flags +
                                         " --report " + test::shellQuoted(report) + " -q",
                                     scratch.path());
  EXPECT_EQ(result.exitCode, 0) << result.err;
  return nlohmann::json::parse(test::readText(report));
}

TEST(ReestimateOnSamples, FastSearchPicksTheBruteForceExemplarForEveryFrame) {
  const auto folder = test::sampleSessionsDir() / "gymnastics";
  auto recipe = readSynthRecipe(folder / "recipe.json");
  ASSERT_TRUE(recipe.isOk()) << recipe.status().describe();
  if (!recipeIsUpToDate(*recipe, folder / "captures")) {
    GTEST_SKIP() << "sample frames not generated (build the sample_sessions target)";
  }
  test::ScratchDir scratch("cli-reestimate-samples");
  // The paper's threshold and exemplar pool (the frame's own capture).
  const std::string flags = "--threshold 0.1 --pool capture";
  const auto fast = reestimate(folder, flags, scratch, "fast");
  const auto brute = reestimate(folder, flags + " --brute-force", scratch, "brute");
  ASSERT_EQ(fast["captures"].size(), 4U);
  ASSERT_EQ(fast["captures"].size(), brute["captures"].size());
  int reestimated = 0;
  for (std::size_t c = 0; c < fast["captures"].size(); ++c) {
    const auto& a = fast["captures"][c];
    const auto& b = brute["captures"][c];
    SCOPED_TRACE(a["name"].get<std::string>());
    EXPECT_EQ(a["frames_detail"]["exemplar"], b["frames_detail"]["exemplar"]);
    EXPECT_EQ(a["frames_detail"]["status"], b["frames_detail"]["status"]);
    EXPECT_EQ(a["frames_detail"]["fit_after_m"], b["frames_detail"]["fit_after_m"]);
    reestimated += a["reestimated"].get<int>();
  }
  EXPECT_GT(reestimated, 100);  // the comparison covers many real searches
  const auto& search = fast["search"];
  // Most pairs are ruled out by the lower bounds (about 37 % remain on this session).
  EXPECT_LT(search["exact_scores"].get<double>(), 0.6 * search["pool_pairs"].get<double>());
}

// A session's fit.threshold is the threshold reestimate uses, unless --threshold says otherwise;
// and a looser threshold passes more frames with their own skeleton.
TEST(ReestimateOnSamples, TakesTheFitThresholdFromTheSession) {
  const auto folder = test::sampleSessionsDir() / "gymnastics";
  auto recipe = readSynthRecipe(folder / "recipe.json");
  ASSERT_TRUE(recipe.isOk()) << recipe.status().describe();
  if (!recipeIsUpToDate(*recipe, folder / "captures")) {
    GTEST_SKIP() << "sample frames not generated (build the sample_sessions target)";
  }
  test::ScratchDir scratch("cli-reestimate-session-threshold");
  const auto session = scratch / "loose.segue.json";
  std::ofstream(session) << R"({"format": "segue-session", "version": 1, "name": "loose",
    "captures": [{"name": "stretching_arms", "path": ")"
                         << (folder / "captures" / "stretching_arms").string() << R"("}],
    "parameters": {"fit.threshold": 0.2}})";
  const auto loose = reestimate(session, "", scratch, "loose");
  EXPECT_DOUBLE_EQ(loose["parameters"]["threshold_m"].get<double>(), 0.2);
  const auto paper = reestimate(session, "--threshold 0.1", scratch, "paper");
  EXPECT_DOUBLE_EQ(paper["parameters"]["threshold_m"].get<double>(), 0.1);
  EXPECT_GT(loose["captures"][0]["valid"].get<int>(), paper["captures"][0]["valid"].get<int>());

  // One floor plane for the whole capture: no frame keeps floor in its person cluster (frame
  // 75 did, fitting at 0.53 m with a skeleton that lies on the truth), so no fit spikes.
  const auto& fits = paper["captures"][0]["frames_detail"]["fit_before_m"];
  ASSERT_EQ(fits.size(), 600U);
  EXPECT_LT(fits[75].get<double>(), 0.15);
  double worst = 0.0;
  for (const auto& fit : fits) {
    if (fit.is_number()) worst = std::max(worst, fit.get<double>());
  }
  EXPECT_LT(worst, 0.2);
  EXPECT_EQ(paper["captures"][0]["implausible_segmentation"], 0);
}

}  // namespace
}  // namespace segue
