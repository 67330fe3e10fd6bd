// `segue corpus` run as a user would: a folder of clips with broken files mixed in, every output
// written, a run killed with SIGKILL resumed to the same result, and (built with MPI) the same
// result from 1, 2 and 3 ranks.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "CliRun.h"
#include "MotionTestClips.h"
#include "TestPaths.h"
#include "segue/analysis/MotionGraphExport.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

namespace fs = std::filesystem;
using test::readText;
using test::shellQuoted;

int countLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

std::size_t checkpointFiles(const fs::path& folder) {
  std::error_code error;
  std::size_t count = 0;
  for (fs::directory_iterator it(folder, error); !error && it != fs::directory_iterator();
       it.increment(error)) {
    if (it->path().extension() == ".bin" && it->path().filename().string().front() != '.') ++count;
  }
  return count;
}

class CorpusCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const test::ArticulatedMotion motion(7);
    // Six good clips in nested folders: takes of one motion at different phases.
    for (int k = 0; k < 6; ++k) {
      const SkeletonTrack track =
          test::sampleMotion(motion, "sensor", 150 + 20 * k, 31.0 * k, 30.0, 0.002, 10 + k);
      Capture capture("take" + std::to_string(k), 30.0);
      capture.addTrack(track);
      const fs::path folder =
          corpus() / (k < 3 ? "first" : "second/deeper") / ("take" + std::to_string(k));
      ASSERT_TRUE(writeNativeCapture(capture, folder).isOk());
    }
    // Unusable ones: too short, no skeleton, a broken capture.json, a truncated BVH.
    Capture shortClip("short", 30.0);
    shortClip.addTrack(test::sampleMotion(motion, "sensor", 6));
    ASSERT_TRUE(writeNativeCapture(shortClip, corpus() / "broken" / "short").isOk());
    Capture empty("empty", 30.0);
    ASSERT_TRUE(writeNativeCapture(empty, corpus() / "broken" / "no-skeleton").isOk());
    fs::create_directories(corpus() / "broken" / "garbled");
    std::ofstream(corpus() / "broken" / "garbled" / "capture.json") << "{\"format\": 1e999";
    std::ofstream(corpus() / "broken" / "cut.bvh") << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0";
    std::ofstream(corpus() / "README.md") << "not a clip\n";
  }

  fs::path corpus() const { return scratch_ / "corpus"; }

  test::CliRunResult run(const std::string& arguments) const {
    return test::runSegue("corpus " + arguments, scratch_.path());
  }

  test::ScratchDir scratch_{"cli-corpus"};
};

TEST_F(CorpusCommand, SkipsUnusableClipsWithTheirReasonAndWritesEveryOutput) {
  const fs::path out = scratch_ / "out";
  const auto result = run(shellQuoted(corpus()) + " --out " + shellQuoted(out) + " -q");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const auto report = nlohmann::json::parse(readText(out / "corpus.json"));
  EXPECT_EQ(report["format"], "segue.corpus");
  ASSERT_EQ(report["clips"].size(), 6U) << report.dump(1);
  EXPECT_EQ(report["clips"][0]["name"], "first/take0");
  EXPECT_EQ(report["clips"][5]["name"], "second/deeper/take5");
  EXPECT_EQ(report["frames"], 150 + 170 + 190 + 210 + 230 + 250);
  EXPECT_EQ(report["ignored_files"], 1);  // README.md
  ASSERT_EQ(report["skipped"].size(), 4U) << report.dump(1);
  std::map<std::string, std::string> reasons;
  for (const auto& skipped : report["skipped"])
    reasons[fs::path(skipped["file"].get<std::string>()).filename().string()] = skipped["reason"];
  EXPECT_NE(reasons["short"].find("needs at least 11"), std::string::npos) << reasons["short"];
  EXPECT_NE(reasons["no-skeleton"].find("no skeleton"), std::string::npos);
  EXPECT_NE(reasons["garbled"].find("capture.json"), std::string::npos) << reasons["garbled"];
  EXPECT_NE(reasons["cut.bvh"].find("cut.bvh"), std::string::npos) << reasons["cut.bvh"];
  // Each skipped file is named on stderr as well when not quiet.
  const auto loud = run(shellQuoted(corpus()) + " --out " + shellQuoted(scratch_ / "loud"));
  EXPECT_NE(loud.err.find("skipped"), std::string::npos);
  EXPECT_NE(loud.out.find("6 clips"), std::string::npos) << loud.out;

  auto graph = readMotionGraphJson(out / "graph.json");
  ASSERT_TRUE(graph.isOk()) << graph.status().describe();
  EXPECT_EQ(graph->clips().size(), 6U);
  EXPECT_GT(report["transition_candidates"].get<int>(), 5);
  EXPECT_EQ(countLines(readText(out / "transitions.csv")),
            report["transition_candidates"].get<int>() + 1);
  EXPECT_EQ(countLines(readText(out / "loops.csv")), 7);
  EXPECT_GT(report["connectivity"]["scc_frames"].get<int>(), 0);
  EXPECT_GT(fs::file_size(out / "overview.png"), 10000U);
  EXPECT_GT(fs::file_size(out / "overview.npy"), 1000U);
  EXPECT_EQ(report["blocks"]["computed"], report["blocks"]["total"]);

  // The same command again computes nothing: every block is checkpointed.
  const auto again = run(shellQuoted(corpus()) + " --out " + shellQuoted(out) + " -q");
  ASSERT_EQ(again.exitCode, 0) << again.err;
  const auto second = nlohmann::json::parse(readText(out / "corpus.json"));
  EXPECT_EQ(second["blocks"]["computed"], 0);
  EXPECT_EQ(second["blocks"]["resumed"], report["blocks"]["total"]);
}

TEST_F(CorpusCommand, ListFilesPatternsAndMissingInputs) {
  std::ofstream(scratch_ / "clips.txt") << "# the first folder and one more take\ncorpus/first\n"
                                           "corpus/second/deeper/take4\n\n";
  const auto listed = run("--list " + shellQuoted(scratch_ / "clips.txt") + " --out " +
                          shellQuoted(scratch_ / "listed") + " -q");
  ASSERT_EQ(listed.exitCode, 0) << listed.err;
  EXPECT_EQ(nlohmann::json::parse(readText(scratch_ / "listed" / "corpus.json"))["clips"].size(),
            4U);
  const auto pattern = run(shellQuoted(corpus().string() + "/**/take[135]") + " --out " +
                           shellQuoted(scratch_ / "pattern") + " -q");
  ASSERT_EQ(pattern.exitCode, 0) << pattern.err;
  EXPECT_EQ(nlohmann::json::parse(readText(scratch_ / "pattern" / "corpus.json"))["clips"].size(),
            3U);
  const auto missing =
      run(shellQuoted(scratch_ / "nowhere") + " --out " + shellQuoted(scratch_ / "x") + " -q");
  EXPECT_EQ(missing.exitCode, 1);
  EXPECT_NE(missing.err.find("nowhere"), std::string::npos) << missing.err;
  const auto onlyBroken =
      run(shellQuoted(corpus() / "broken") + " --out " + shellQuoted(scratch_ / "y") + " -q");
  EXPECT_EQ(onlyBroken.exitCode, 1);
  EXPECT_NE(onlyBroken.err.find("no usable clip among 4 files"), std::string::npos)
      << onlyBroken.err;
  EXPECT_EQ(run("--out " + shellQuoted(scratch_ / "z")).exitCode, 2);
}

TEST_F(CorpusCommand, SearchFindsWhereTheCorpusPlaysTheQuery) {
  const fs::path out = scratch_ / "out";
  ASSERT_EQ(run(shellQuoted(corpus()) + " --out " + shellQuoted(out) + " -q").exitCode, 0);
  ASSERT_TRUE(fs::exists(out / "search-index.bin"));
  // Frames 20..79 of take 2 play motion frames 82..141 (take k starts at 31 k): take 3 (from
  // 93) plays them from its frame -11, so not whole; take 4 (from 124) neither; take 1 (from
  // 31) from frame 51, take 0 from frame 82.
  const fs::path json = scratch_ / "matches.json";
  const auto found = test::runSegue("search " + shellQuoted(out) + " --query " +
                                        shellQuoted(corpus() / "first" / "take2") +
                                        " --frames 20:79 -k 3 --json " + shellQuoted(json),
                                    scratch_.path());
  ASSERT_EQ(found.exitCode, 0) << found.err;
  EXPECT_NE(found.out.find("searched in"), std::string::npos) << found.out;
  const auto matches = nlohmann::json::parse(readText(json))["matches"];
  ASSERT_EQ(matches.size(), 3U) << matches.dump(1);
  EXPECT_EQ(matches[0]["clip"], "first/take2");
  EXPECT_EQ(matches[0]["first_frame"], 20);
  EXPECT_EQ(matches[0]["last_frame"], 79);
  EXPECT_LT(matches[0]["distmotion"].get<double>(), 1e-6);
  std::set<std::pair<std::string, int>> others;
  for (int i = 1; i < 3; ++i)
    others.insert({matches[i]["clip"].get<std::string>(), matches[i]["first_frame"].get<int>()});
  EXPECT_TRUE(others.count({"first/take1", 51}) == 1 && others.count({"first/take0", 82}) == 1)
      << matches.dump(1);

  const auto badFrames =
      test::runSegue("search " + shellQuoted(out) + " --query " +
                         shellQuoted(corpus() / "first" / "take2") + " --frames 50:20",
                     scratch_.path());
  EXPECT_EQ(badFrames.exitCode, 2);
  {
    std::fstream damaged(out / "search-index.bin", std::ios::in | std::ios::out | std::ios::binary);
    damaged.seekp(100);
    damaged.put('\x5a');
  }
  const auto badIndex = test::runSegue(
      "search " + shellQuoted(out) + " --query " + shellQuoted(corpus() / "first" / "take2"),
      scratch_.path());
  EXPECT_EQ(badIndex.exitCode, 1);
  EXPECT_NE(badIndex.err.find("search-index.bin"), std::string::npos) << badIndex.err;
}

// The outputs that must not depend on how the blocks were computed.
std::string results(const fs::path& out) {
  return readText(out / "graph.json") + readText(out / "transitions.csv") +
         readText(out / "loops.csv") + readText(out / "overview.npy");
}

TEST_F(CorpusCommand, AKilledRunResumesToTheResultOfAnUninterruptedOne) {
  // Forty short takes, a block per clip pair: hundreds of checkpoints to be killed among.
  const test::ArticulatedMotion motion(3);
  const fs::path many = scratch_ / "many";
  for (int k = 0; k < 40; ++k) {
    Capture capture("take" + std::to_string(k), 30.0);
    capture.addTrack(test::sampleMotion(motion, "sensor", 100 + k, 17.0 * k, 30.0, 0.002, k));
    ASSERT_TRUE(writeNativeCapture(capture, many / ("take" + std::to_string(k))).isOk());
  }
  const std::string small = " --block-pairs 1e3 -q";
  const fs::path whole = scratch_ / "whole";
  ASSERT_EQ(run(shellQuoted(many) + " --out " + shellQuoted(whole) + small).exitCode, 0);
  const std::string reference = results(whole);
  EXPECT_EQ(nlohmann::json::parse(readText(whole / "corpus.json"))["blocks"]["total"], 820);

  const fs::path killed = scratch_ / "killed";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl(SEGUE_CLI_BINARY, SEGUE_CLI_BINARY, "corpus", many.c_str(), "--out", killed.c_str(),
            "--block-pairs", "1e3", "-q", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // SIGKILL once some blocks are on disk (or at once, if it is faster than this loop).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (checkpointFiles(killed / "checkpoints") < 20 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  const std::size_t kept = checkpointFiles(killed / "checkpoints");
  EXPECT_GE(kept, 20U);

  const auto resumed = run(shellQuoted(many) + " --out " + shellQuoted(killed) + small);
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  const auto report = nlohmann::json::parse(readText(killed / "corpus.json"));
  EXPECT_EQ(report["blocks"]["resumed"].get<std::size_t>(), kept);
  EXPECT_EQ(results(killed), reference);

  // A damaged checkpoint is found by its checksum and computed again, to the same result.
  {
    std::fstream file(killed / "checkpoints" / "block-3.bin",
                      std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(30);
    file.put('\x55');
  }
  const auto repaired =
      run(shellQuoted(many) + " --out " + shellQuoted(killed) + " --block-pairs 1e3");
  ASSERT_EQ(repaired.exitCode, 0) << repaired.err;
  EXPECT_NE(repaired.err.find("1 damaged checkpoint"), std::string::npos) << repaired.err;
  EXPECT_EQ(nlohmann::json::parse(readText(killed / "corpus.json"))["blocks"]["computed"], 1);
  EXPECT_EQ(results(killed), reference);

  // Other options make other blocks: the old ones are replaced, not mixed in.
  const auto other =
      run(shellQuoted(many) + " --out " + shellQuoted(killed) + small + " --threshold 0.4");
  ASSERT_EQ(other.exitCode, 0) << other.err;
  EXPECT_EQ(nlohmann::json::parse(readText(killed / "corpus.json"))["blocks"]["resumed"], 0);
}

#ifdef SEGUE_MPIRUN
TEST_F(CorpusCommand, AnyNumberOfMpiRanksGivesTheSingleProcessResult) {
  const fs::path single = scratch_ / "single";
  ASSERT_EQ(run(shellQuoted(corpus()) + " --out " + shellQuoted(single) + " --block-pairs 1e4 -q")
                .exitCode,
            0);
  const std::string reference = results(single);
  for (const int ranks : {1, 2, 3}) {
    const fs::path out = scratch_ / ("ranks" + std::to_string(ranks));
    const std::string command =
        "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 " +
        shellQuoted(SEGUE_MPIRUN) + " --oversubscribe -np " + std::to_string(ranks) + " " +
        shellQuoted(SEGUE_CLI_BINARY) + " corpus " + shellQuoted(corpus()) + " --out " +
        shellQuoted(out) + " --block-pairs 1e4 -q >" + shellQuoted(scratch_ / "mpi.out") + " 2>" +
        shellQuoted(scratch_ / "mpi.err");
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << ranks << " ranks: " << readText(scratch_ / "mpi.err");
    const auto report = nlohmann::json::parse(readText(out / "corpus.json"));
    EXPECT_EQ(report["ranks"], ranks);
    EXPECT_EQ(report["blocks"]["computed"], report["blocks"]["total"]);
    EXPECT_EQ(results(out), reference) << ranks << " ranks";
  }
}
#endif

}  // namespace
}  // namespace segue
