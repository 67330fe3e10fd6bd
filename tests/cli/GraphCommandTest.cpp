// `segue graph` run as a user would: captures in, graph files and a stitched walk out.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "CliRun.h"
#include "MotionTestClips.h"
#include "TestPaths.h"
#include "segue/analysis/MotionGraphExport.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

using test::readText;
using test::shellQuoted;

class GraphCommand : public ::testing::Test {
 protected:
  // Two takes of one motion with sensor jitter: "first" plays motion time 0..8 s, "second"
  // plays 4..8 s then 0..4 s, so transitions exist both ways and form cycles.
  void SetUp() override {
    const auto [first, second] = test::twoTakesOfOneMotion();
    for (const auto& [name, track] :
         {std::pair{"first", &first},
          std::pair{"second", static_cast<const SkeletonTrack*>(&second)}}) {
      Capture capture(name, 30.0);
      capture.addTrack(*track);
      ASSERT_TRUE(writeNativeCapture(capture, scratch_ / name).isOk());
    }
  }

  test::CliRunResult run(const std::string& arguments) const {
    return test::runSegue("graph " + arguments, scratch_.path());
  }

  std::string captures() const {
    return shellQuoted(scratch_ / "first") + " " + shellQuoted(scratch_ / "second");
  }

  test::ScratchDir scratch_{"cli-graph"};
};

TEST_F(GraphCommand, WritesTheGraphInEveryFormatAndAStitchedWalk) {
  const auto graphFile = scratch_ / "graph.json";
  const test::CliRunResult result = run(
      captures() + " --all-minima --radius 10 --threshold 0.15 --no-loops -q --out " +
      shellQuoted(graphFile) + " --graphml " + shellQuoted(scratch_ / "graph.graphml") + " --dot " +
      shellQuoted(scratch_ / "graph.dot") + " --walk 4 --seed 2 --smooth-frames 3 --stitched " +
      shellQuoted(scratch_ / "walk") + " --walk-report " + shellQuoted(scratch_ / "walk.json") +
      " --glb " + shellQuoted(scratch_ / "walk.glb"));
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.out.find("2 clips; 0 self-loops"), std::string::npos) << result.out;

  auto graph = readMotionGraphJson(graphFile);
  ASSERT_TRUE(graph.isOk()) << graph.status().describe();
  EXPECT_FALSE(graph->empty());
  EXPECT_GT(graph->edgeCount(EdgeKind::Transition), 0);
  EXPECT_EQ(graph->clips()[0].name, "first");
  EXPECT_EQ(std::get<double>(graph->parameters().at("threshold")), 0.15);
  EXPECT_EQ(std::get<std::string>(graph->parameters().at("transition_mode")), "all_local_minima");
  EXPECT_NE(readText(scratch_ / "graph.graphml").find("<graphml"), std::string::npos);
  EXPECT_NE(readText(scratch_ / "graph.dot").find("digraph motion_graph"), std::string::npos);
  // The smoothed walk as glTF: a binary glTF with the walk's animation (core's tests check its
  // structure and replay it).
  const std::string glb = readText(scratch_ / "walk.glb");
  ASSERT_GT(glb.size(), 1000U);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_NE(glb.find("\"animations\""), std::string::npos);

  const auto report = nlohmann::json::parse(readText(scratch_ / "walk.json"));
  EXPECT_EQ(report["segments"].size(), 4U);
  EXPECT_EQ(report["seams"].size(), 3U);
  auto walk = readNativeCapture(scratch_ / "walk");
  ASSERT_TRUE(walk.isOk()) << walk.status().describe();
  ASSERT_EQ(walk->tracks().size(), 1U);
  EXPECT_EQ(walk->tracks()[0].frameCount(), report["frames"].get<std::int64_t>());
  EXPECT_EQ(walk->tracks()[0].jointCount(), 20);
  // True matches of one motion: every seam is about as smooth as the motion itself.
  for (const auto& seam : report["seams"]) {
    EXPECT_LT(seam["jump_raw_m"].get<double>(), 3.0 * report["typical_step_m"].get<double>());
  }
}

TEST_F(GraphCommand, StitchedCsvIsTheNativeTrackCsv) {
  const test::CliRunResult result =
      run(captures() + " --all-minima --radius 10 --threshold 0.15 -q --out " +
          shellQuoted(scratch_ / "g.json") + " --walk 3 --stitched " +
          shellQuoted(scratch_ / "walk.csv"));
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const std::string csv = readText(scratch_ / "walk.csv");
  EXPECT_EQ(csv.rfind("frame,timestamp,HipCenter_x,HipCenter_y,HipCenter_z,HipCenter_state", 0),
            0U);
  // Only the CSV is left: the capture it came from is gone.
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(scratch_.path())) {
    entries += entry.path().filename().string().rfind(".walk.csv", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(entries, 0);
}

// Progress written to a log (stderr not a terminal) is one bar that only rises, though the
// command reads captures first and its self-loop search reports from parallel tiles.
TEST_F(GraphCommand, ProgressToALogOnlyRises) {
  test::CliRunResult result = run(captures() + " --out " + shellQuoted(scratch_ / "p.json"));
  ASSERT_EQ(result.exitCode, 0) << result.err;
  std::istringstream lines(result.err);
  int previous = -1;
  int reports = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("[", 0) != 0 || line.find("%]") == std::string::npos) continue;
    const int percent = std::stoi(line.substr(1, line.find('%') - 1));
    EXPECT_GE(percent, previous) << line;
    previous = percent;
    ++reports;
  }
  EXPECT_GE(reports, 2);
  EXPECT_EQ(previous, 100);
}

TEST_F(GraphCommand, BadArgumentsAndUnusableDataGiveTheirExitCodes) {
  const auto out = shellQuoted(scratch_ / "g.json");
  test::CliRunResult negative = run(captures() + " --threshold -1 -q --out " + out);
  EXPECT_EQ(negative.exitCode, 2);
  EXPECT_NE(negative.err.find("threshold"), std::string::npos) << negative.err;

  test::CliRunResult walkless = run(captures() + " -q --out " + out + " --stitched x.csv");
  EXPECT_EQ(walkless.exitCode, 2);
  EXPECT_NE(walkless.err.find("need --walk"), std::string::npos) << walkless.err;

  test::CliRunResult missing = run(shellQuoted(scratch_ / "nothing") + " -q --out " + out);
  EXPECT_EQ(missing.exitCode, 1);
  EXPECT_NE(missing.err.find("nothing"), std::string::npos) << missing.err;

  test::CliRunResult badWalk = run(captures() + " --threshold 0.15 --all-minima -q --out " + out +
                                   " --walk first:0-10,second:50-60");
  EXPECT_EQ(badWalk.exitCode, 2);
  EXPECT_NE(badWalk.err.find("--walk"), std::string::npos) << badWalk.err;

  // A walk longer than memory can hold is refused before it is stitched (under `ulimit -v`,
  // so that the answer does not depend on the machine's memory), the flag that shortens it named.
  // AddressSanitizer reserves terabytes of shadow address space, which no such limit allows.
#ifndef __SANITIZE_ADDRESS__
  const std::string longWalk =
      "bash -c \"ulimit -v 3000000; exec " + shellQuoted(SEGUE_CLI_BINARY) + " graph " +
      captures() + " -q --out " + out + " --walk 2000000 --stitched " +
      shellQuoted(scratch_ / "long.csv") + "\" 2>" + shellQuoted(scratch_ / "long.txt");
  EXPECT_EQ(WEXITSTATUS(std::system(longWalk.c_str())), 1);
  const std::string refused = test::readText(scratch_ / "long.txt");
  EXPECT_NE(refused.find("GB of memory"), std::string::npos) << refused;
  EXPECT_NE(refused.find("--walk N"), std::string::npos) << refused;
  EXPECT_FALSE(std::filesystem::exists(scratch_ / "long.csv"));
#endif

  // Nothing below a tiny threshold and no loops: the graph files are written (empty) and the
  // command says why it cannot go on.
  test::CliRunResult empty = run(captures() + " --threshold 0.0001 --no-loops -q --out " + out);
  EXPECT_EQ(empty.exitCode, 1);
  EXPECT_NE(empty.err.find("no cycle"), std::string::npos) << empty.err;
  auto graph = readMotionGraphJson(scratch_ / "g.json");
  ASSERT_TRUE(graph.isOk());
  EXPECT_TRUE(graph->empty());
}

}  // namespace
}  // namespace segue
