// Self-loops on every MSRC-12 development sequence (people 1-6, ../shared/data/msrc12_dev): a
// loop spans one repetition when its length is within 20 % of the median tag interval. The
// defaults were chosen leave-one-person-out on these people (benchmarks/evaluation,
// docs/motion-graph.md): 117 of 118 with the defaults, 115 held out.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <vector>

#include "TestPaths.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/capture/Msrc12Reader.h"

namespace segue {
namespace {

struct Loaded {
  Capture capture;
  PoseFeatures features;
  double interval = 0.0;
};

Loaded load(const std::filesystem::path& csv) {
  Result<Capture> capture = readMsrc12(csv);
  EXPECT_TRUE(capture.isOk()) << capture.status().describe();
  Result<PoseFeatures> features = PoseFeatures::extract(capture->tracks()[0], FeatureSpec{});
  EXPECT_TRUE(features.isOk()) << features.status().describe();
  const double interval = medianMarkerInterval(capture->markers()).value_or(0.0);
  return {std::move(*capture), std::move(*features), interval};
}

TEST(Msrc12Dev, DefaultLoopsSpanOneRepetitionInNearlyEverySequenceOfEveryPerson) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev", folder);
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  ASSERT_GE(files.size(), 100U);
  int hits = 0;
  std::map<int, std::pair<int, int>> byPerson;  // hits, sequences
  for (const auto& file : files) {
    const auto name = parseMsrc12Name(file.stem().string());
    ASSERT_TRUE(name) << file;
    const Loaded sequence = load(file);
    ASSERT_GT(sequence.interval, 0.0) << file;
    Result<SelfLoop> loop =
        detectSelfLoop(sequence.features, sequence.capture.fps(), SelfLoopOptions{});
    bool hit = false;
    if (loop) {
      hit = std::abs(static_cast<double>(loop->length) / sequence.interval - 1.0) <= 0.2;
      EXPECT_LT(loop->cost, loop->parameters.threshold);
    } else {
      // Every miss says why in words a user can act on.
      EXPECT_EQ(loop.status().code(), StatusCode::NotFound) << file;
      EXPECT_FALSE(loop.status().message().empty());
    }
    hits += hit ? 1 : 0;
    byPerson[name->person].first += hit ? 1 : 0;
    ++byPerson[name->person].second;
  }
  const double share = static_cast<double>(hits) / static_cast<double>(files.size());
  std::cout << hits << " of " << files.size() << " loops span one repetition\n";
  EXPECT_GE(share, 0.95);  // measured 117 of 118 (99.2 %)
  for (const auto& [person, count] : byPerson)
    EXPECT_GE(count.first, count.second - 2) << "person " << person;
}

TEST(Msrc12Dev, RepetitionsBeyondTheLongestPeriodAreNamedAsSuch) {
  // Person 2 pauses between lifts: tags 294-695 frames (10-23 s) apart, median 12.8 s.
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P3_2_1_p02.csv", csv);
  const Loaded sequence = load(csv);
  SelfLoopOptions tenSeconds;
  tenSeconds.maxPeriodSeconds = 10.0;
  Result<SelfLoop> none = detectSelfLoop(sequence.features, sequence.capture.fps(), tenSeconds);
  ASSERT_EQ(none.status().code(), StatusCode::NotFound);
  EXPECT_NE(none.status().message().find("beyond the longest period"), std::string::npos)
      << none.status().message();
  EXPECT_NE(none.status().message().find("--max-period"), std::string::npos);

  Result<SelfLoop> found =
      detectSelfLoop(sequence.features, sequence.capture.fps(), SelfLoopOptions{});
  ASSERT_TRUE(found.isOk()) << found.status().describe();
  EXPECT_NEAR(static_cast<double>(found->length), sequence.interval, 0.2 * sequence.interval);
}

TEST(Msrc12Dev, AnAmbiguousPeriodGivesBothCandidates) {
  // Person 6 speeds up from 170 to 85 frames per repetition: the profile is lowest at 172 frames
  // (two of the later repetitions) and nearly as low at 84; the shorter is taken, with a note.
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P1_1_3_p06.csv", csv);
  const Loaded sequence = load(csv);
  Result<SelfLoop> loop =
      detectSelfLoop(sequence.features, sequence.capture.fps(), SelfLoopOptions{});
  ASSERT_TRUE(loop.isOk()) << loop.status().describe();
  EXPECT_NE(loop->note.find("ambiguous period"), std::string::npos) << loop->note;
  EXPECT_NE(loop->note.find(std::to_string(static_cast<long long>(loop->periodFrames))),
            std::string::npos);
  EXPECT_LT(loop->periodFrames, 100.0);  // not the two-repetition lag
  EXPECT_NE(loop->note.find("172"), std::string::npos) << loop->note;
}

TEST(Msrc12Names, FileNamesGiveGesturePersonAndInstruction) {
  const auto plain = parseMsrc12Name("P3_2_12_p02");
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->gesture, 12);
  EXPECT_EQ(plain->person, 2);
  EXPECT_EQ(plain->instruction, "3_2");
  const auto two = parseMsrc12Name("P1_1_8A_p06");
  ASSERT_TRUE(two);
  EXPECT_EQ(two->gesture, 8);
  EXPECT_EQ(two->person, 6);
  EXPECT_EQ(two->instruction, "1_1A");
  for (const char* bad : {"", "P1_1_8", "P1_1_13_p01", "Q1_1_8_p01", "P1_1_x_p01", "P1_1_8_p"})
    EXPECT_FALSE(parseMsrc12Name(bad)) << bad;
}

TEST(MedianMarkerInterval, IsTheMiddleGapOrTheMeanOfTheTwoMiddleOnes) {
  const std::vector<FrameMarker> odd{{0, "G"}, {10, "G"}, {30, "G"}, {33, "G"}};
  EXPECT_DOUBLE_EQ(*medianMarkerInterval(odd), 10.0);  // gaps 10, 20, 3
  const std::vector<FrameMarker> even{{0, "G"}, {10, "G"}, {30, "G"}};
  EXPECT_DOUBLE_EQ(*medianMarkerInterval(even), 15.0);
  EXPECT_FALSE(medianMarkerInterval(std::vector<FrameMarker>{{4, "G"}}));
}

}  // namespace
}  // namespace segue
