// segue recognize, run as a user would on MSRC-12's development people
// (../shared/data/msrc12_dev): a vocabulary built from people 1-5 recognises person 6, whom it
// has never seen; the events become a trigger script; leave-one-person-out prints the protocol's
// table; bad input gets exit codes and messages that name the problem.

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "CliRun.h"
#include "TestPaths.h"
#include "segue/animation/TransitionScript.h"
#include "segue/capture/Msrc12Reader.h"

namespace segue {
namespace {

using test::readText;
using test::shellQuoted;

class RecognizeCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = test::sharedDataDir() / "msrc12_dev";
    if (!std::filesystem::exists(folder_)) GTEST_SKIP() << "shared data not present: " << folder_;
    for (const auto& entry : std::filesystem::directory_iterator(folder_)) {
      if (entry.path().extension() == ".csv") files_.push_back(entry.path());
    }
    std::sort(files_.begin(), files_.end());
  }

  // The quoted files of the people `keep` accepts.
  template <typename Keep>
  std::string filesOf(Keep keep) const {
    std::string list;
    for (const auto& file : files_) {
      const auto name = parseMsrc12Name(file.stem().string());
      if (name && keep(*name)) list += " " + shellQuoted(file);
    }
    return list;
  }

  test::CliRunResult run(const std::string& arguments) const {
    return test::runSegue("recognize " + arguments, scratch_.path());
  }

  // Precision, recall and F1 of the table's "all" row.
  static std::array<double, 3> totalRow(const std::string& out) {
    const std::regex row(R"(\nall\s+([0-9.]+)\s+([0-9.]+)\s+([0-9.]+))");
    std::smatch match;
    if (!std::regex_search(out, match, row)) return {-1.0, -1.0, -1.0};
    return {std::stod(match[1]), std::stod(match[2]), std::stod(match[3])};
  }

  std::filesystem::path folder_;
  std::vector<std::filesystem::path> files_;
  test::ScratchDir scratch_{"recognize_command"};
};

TEST_F(RecognizeCommand, AVocabularyOfFivePeopleRecognisesTheSixthAndWritesTriggers) {
  const auto vocabulary = scratch_ / "vocabulary.json";
  const auto built = run("--build -q --vocabulary " + shellQuoted(vocabulary) +
                         filesOf([](const Msrc12Name& n) { return n.person != 6; }));
  ASSERT_EQ(built.exitCode, 0) << built.err;
  EXPECT_NE(built.out.find("12 gestures"), std::string::npos) << built.out;
  const nlohmann::json file = nlohmann::json::parse(readText(vocabulary));
  EXPECT_EQ(file["gestures"].size(), 12U);
  EXPECT_EQ(file["metric"], "discriminant");

  // Person 6 against the markers: the table of the protocol.
  const std::string person6 = filesOf([](const Msrc12Name& n) { return n.person == 6; });
  const auto measured = run("--evaluate -q --vocabulary " + shellQuoted(vocabulary) + person6);
  ASSERT_EQ(measured.exitCode, 0) << measured.err;
  const auto [precision, recall, f1] = totalRow(measured.out);
  std::cout << measured.out;
  EXPECT_GE(precision, 0.65);  // measured 0.746
  EXPECT_GE(f1, 0.6);          // measured 0.702
  EXPECT_NE(measured.out.find("operating point for precision 0.80"), std::string::npos);

  // One recording of "lift outstretched arms" (G1): its events, and a trigger script from them.
  const auto csv = folder_ / "P1_1_1_p06.csv";
  ASSERT_TRUE(std::filesystem::exists(csv));
  const auto events = scratch_ / "events.json";
  const auto script = scratch_ / "triggers.json";
  const auto recognised = run("-q --vocabulary " + shellQuoted(vocabulary) + " " +
                              shellQuoted(csv) + " --out " + shellQuoted(events) + " --script " +
                              shellQuoted(script) + " --map G1=hurray --map G2=duck");
  ASSERT_EQ(recognised.exitCode, 0) << recognised.err;
  const nlohmann::json report = nlohmann::json::parse(readText(events));
  EXPECT_EQ(report["format"], "segue.gesture_events");
  ASSERT_EQ(report["captures"].size(), 1U);
  const nlohmann::json& list = report["captures"][0]["events"];
  int g1 = 0;
  for (const nlohmann::json& event : list) {
    g1 += event["gesture"] == "G1" ? 1 : 0;
    EXPECT_GE(event["confidence"].get<double>(), 0.0);
    EXPECT_LE(event["matched_frame"].get<std::int64_t>(), event["frame"].get<std::int64_t>());
  }
  const int tagged = static_cast<int>(readMsrc12(csv)->markers().size());
  EXPECT_GE(g1, tagged - 3) << list.dump();
  // Measured 15 events for 9 actions: some repetitions give two dips 20 frames apart (the
  // refractory time), one of them outside the tolerance.
  EXPECT_LE(static_cast<int>(list.size()), 2 * tagged);
  Result<std::vector<TriggerEvent>> triggers = readTriggerScript(script);
  ASSERT_TRUE(triggers.isOk()) << triggers.status().describe();
  EXPECT_EQ(
      static_cast<int>(triggers->size()),
      g1 + static_cast<int>(std::count_if(list.begin(), list.end(), [](const nlohmann::json& e) {
        return e["gesture"] == "G2";
      })));
  for (std::size_t i = 0; i < triggers->size(); ++i) {
    EXPECT_TRUE((*triggers)[i].clip == "hurray" || (*triggers)[i].clip == "duck");
    if (i > 0) {
      EXPECT_GT((*triggers)[i].time, (*triggers)[i - 1].time);
    }
  }
}

TEST_F(RecognizeCommand, EvaluatesLeaveOnePersonOut) {
  // Three people, so that each fold's vocabulary still holds every gesture from two of them.
  const auto evaluated =
      run("--evaluate -q" + filesOf([](const Msrc12Name& n) { return n.person <= 3; }));
  ASSERT_EQ(evaluated.exitCode, 0) << evaluated.err;
  std::cout << evaluated.out;
  EXPECT_NE(evaluated.out.find("leave-one-person-out"), std::string::npos);
  for (int g = 1; g <= 12; ++g)
    EXPECT_NE(evaluated.out.find("\nG" + std::to_string(g) + " "), std::string::npos) << g;
  // Two people per vocabulary: weaker than five (measured precision 0.667, F1 0.427).
  const auto [precision, recall, f1] = totalRow(evaluated.out);
  EXPECT_GE(precision, 0.55);
  EXPECT_GE(f1, 0.35);
  EXPECT_NE(evaluated.out.find("(in use)"), std::string::npos);
}

TEST_F(RecognizeCommand, RefusesBadInputNamingTheProblem) {
  const std::string one = " " + shellQuoted(folder_ / "P1_1_1_p06.csv");
  const auto missing = run("--vocabulary " + shellQuoted(scratch_ / "none.json") + one);
  EXPECT_EQ(missing.exitCode, 1);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos) << missing.err;

  const auto noMap = run("--vocabulary v.json --script s.json" + one);
  EXPECT_EQ(noMap.exitCode, 2);
  EXPECT_NE(noMap.err.find("--map"), std::string::npos) << noMap.err;

  const auto noVocabulary = run(one);
  EXPECT_EQ(noVocabulary.exitCode, 2);

  const auto onePerson = run("--evaluate -q" + one);
  EXPECT_EQ(onePerson.exitCode, 1);
  EXPECT_NE(onePerson.err.find("at least two people"), std::string::npos) << onePerson.err;

  // A vocabulary file that is not one.
  const auto bad = scratch_ / "bad.json";
  std::ofstream(bad) << R"({"format": "segue.gesture_vocabulary", "version": 1,
    "joint_set": "robot", "landmarks": [], "window_samples": 12, "sample_stride": 4,
    "detection_offset": 0, "gestures": []})";
  const auto unknownJoints = run("--vocabulary " + shellQuoted(bad) + one);
  EXPECT_EQ(unknownJoints.exitCode, 1);
  EXPECT_NE(unknownJoints.err.find("unknown joint set 'robot'"), std::string::npos)
      << unknownJoints.err;
}

}  // namespace
}  // namespace segue
