// `segue parameters` and the session keys the analysis commands read: the table the command
// prints is the one docs/session-format.md holds, and a session's value of a key is what the
// command uses unless a flag says otherwise.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "CliRun.h"
#include "RandomWalkTrack.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

using test::readText;
using test::shellQuoted;

TEST(ParametersCommand, PrintsTheTableTheSessionFormatDocsHold) {
  test::ScratchDir scratch("cli-parameters");
  const test::CliRunResult result = test::runSegue("parameters --markdown", scratch.path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.out.find("| `transition.threshold` | number | 0.5 | m |"), std::string::npos)
      << result.out;
  const std::string docs = readText(test::sourceDir() / "docs" / "session-format.md");
  EXPECT_NE(docs.find(result.out), std::string::npos)
      << "docs/session-format.md does not hold the table `segue parameters --markdown` prints:\n"
      << result.out;
}

class SessionKeys : public ::testing::Test {
 protected:
  void SetUp() override {
    Capture capture("walk", 30.0);
    capture.addTrack(test::randomWalkTrack(120, 7));
    ASSERT_TRUE(writeNativeCapture(capture, scratch_ / "walk").isOk());
    std::ofstream(scratch_ / "window3.segue.json")
        << R"({"format": "segue-session", "version": 1, "name": "window3",
        "captures": [{"name": "walk", "path": "walk"}],
        "parameters": {"similarity.window": 3, "transition.threshold": 0.25,
                       "unknown.key": true}})";
    session_ = shellQuoted((scratch_ / "window3.segue.json").string());
  }

  test::CliRunResult run(const std::string& arguments) const {
    return test::runSegue(arguments, scratch_.path());
  }

  test::ScratchDir scratch_{"cli-session-keys"};
  std::string session_;
};

TEST_F(SessionKeys, SmoothnessUsesTheSessionsWindowUnlessTheFlagSaysOtherwise) {
  test::CliRunResult result = run("smoothness " + session_ + " --json");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_EQ(nlohmann::json::parse(result.out)[0]["window"], 3);
  result = run("smoothness " + session_ + " --json --window 7");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_EQ(nlohmann::json::parse(result.out)[0]["window"], 7);
}

TEST_F(SessionKeys, ParametersShowsWhatASessionSetsAgainstTheDefaults) {
  const test::CliRunResult result = run("parameters --session " + session_);
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.out.find("similarity.window = 3\n"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("transition.threshold = 0.25\n"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("selfloop.threshold = 0.5 (default)\n"), std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("unknown.key = true (not read by Segue)"), std::string::npos)
      << result.out;
  const test::CliRunResult missing =
      run("parameters --session " + shellQuoted((scratch_ / "nowhere").string()));
  EXPECT_EQ(missing.exitCode, 1);
  EXPECT_NE(missing.err.find("nowhere"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace segue
