// Gesture recognition on real people: a vocabulary of MSRC-12 people 1-5 (every tagged action
// of ../shared/data/msrc12_dev) recognises person 6, whom it has never seen, streamed frame by
// frame at the default operating point. The full leave-one-person-out figures are in
// docs/recognition.md (benchmarks/evaluation/evaluate_recognition).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <vector>

#include "TestPaths.h"
#include "segue/analysis/GestureEvaluation.h"
#include "segue/analysis/GestureRecognition.h"
#include "segue/capture/Msrc12Reader.h"

namespace segue {
namespace {

TEST(Msrc12Recognition, AVocabularyOfFivePeopleRecognisesTheSixth) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev", folder);
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Capture> captures;
  std::vector<int> people;
  captures.reserve(files.size());
  for (const auto& file : files) {
    Result<Capture> capture = readMsrc12(file);
    ASSERT_TRUE(capture.isOk()) << capture.status().describe();
    captures.push_back(std::move(*capture));
    people.push_back(parseMsrc12Name(file.stem().string())->person);
  }
  const auto actionsOf = [](const Capture& capture) {
    std::vector<std::pair<std::int64_t, std::string>> actions;
    for (const FrameMarker& marker : capture.markers())
      actions.emplace_back(marker.frame, marker.label);
    return actions;
  };
  std::vector<TaggedTrack> training;
  for (std::size_t i = 0; i < captures.size(); ++i) {
    if (people[i] != 6)
      training.push_back(
          {files[i].stem().string(), &captures[i].tracks()[0], actionsOf(captures[i])});
  }
  Result<GestureVocabulary> vocabulary =
      GestureVocabulary::fromTagged(training, GestureFeatureSpec{});
  ASSERT_TRUE(vocabulary.isOk()) << vocabulary.status().describe();
  EXPECT_EQ(vocabulary->gestures().size(), 12U);

  std::vector<GestureScore> scores;
  for (std::size_t i = 0; i < captures.size(); ++i) {
    if (people[i] != 6) continue;
    Result<GestureTrace> trace = scoreTrack(*vocabulary, captures[i].tracks()[0]);
    ASSERT_TRUE(trace.isOk()) << trace.status().describe();
    const std::vector<GestureEvent> events = detectEvents(*trace, GestureDetectorOptions{});
    scoreEvents(*vocabulary, events, actionsOf(captures[i]), 10, scores);
  }
  const GestureScore total = totalScore(scores);
  std::cout << "person 6: precision " << total.precision() << ", recall " << total.recall()
            << ", F1 " << total.f1() << " (" << total.actions << " actions, " << total.detections
            << " detections)\n";
  EXPECT_GE(total.actions, 190);
  EXPECT_GE(total.precision(), 0.65);  // measured 0.746
  EXPECT_GE(total.f1(), 0.6);          // measured 0.702 (recall 0.663)
  for (const std::int64_t latency : total.latencies)
    EXPECT_LE(std::abs(latency), 10);
}

// Margins per gesture, searched by a leave-one-person-out among people 1-5 alone, against the
// default margin for every gesture on person 6.
TEST(Msrc12Recognition, PerGestureMarginsChosenOnFivePeopleRecogniseTheSixth) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev", folder);
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Capture> captures;
  captures.reserve(files.size());
  for (const auto& file : files) {
    Result<Capture> capture = readMsrc12(file);
    ASSERT_TRUE(capture.isOk()) << capture.status().describe();
    captures.push_back(std::move(*capture));
  }
  std::vector<GroupedTrack> training;
  std::vector<GroupedTrack> person6;
  for (std::size_t i = 0; i < captures.size(); ++i) {
    GroupedTrack grouped{{files[i].stem().string(), &captures[i].tracks()[0], {}},
                         performerOf(files[i].stem().string())};
    for (const FrameMarker& marker : captures[i].markers())
      grouped.tagged.actions.emplace_back(marker.frame, marker.label);
    (grouped.group == "p6" ? person6 : training).push_back(std::move(grouped));
  }
  GestureEvaluationOptions options;
  Result<std::vector<double>> margins = chooseGestureMargins(training, options);
  ASSERT_TRUE(margins.isOk()) << margins.status().describe();
  ASSERT_EQ(margins->size(), 12U);

  std::vector<TaggedTrack> tagged;
  for (const GroupedTrack& track : training)
    tagged.push_back(track.tagged);
  Result<GestureVocabulary> vocabulary = GestureVocabulary::fromTagged(tagged, options.spec);
  ASSERT_TRUE(vocabulary.isOk()) << vocabulary.status().describe();
  std::vector<const GroupedTrack*> tests;
  for (const GroupedTrack& track : person6)
    tests.push_back(&track);
  GestureDetectorOptions perGesture = options.detector;
  perGesture.gestureMargins = *margins;
  const std::vector<GestureScore> global =
      scoreVocabulary(*vocabulary, tests, options.detector, options.tolerance).value();
  const std::vector<GestureScore> chosen =
      scoreVocabulary(*vocabulary, tests, perGesture, options.tolerance).value();
  const auto recallOf = [&](const std::vector<GestureScore>& scores, const std::string& name) {
    for (const GestureScore& score : scores) {
      if (score.name == name) return score.recall();
    }
    return -1.0;
  };
  const GestureScore before = totalScore(global);
  const GestureScore after = totalScore(chosen);
  std::cout << "person 6, default margin: precision " << before.precision() << ", recall "
            << before.recall() << ", G6 " << recallOf(global, "G6") << ", G11 "
            << recallOf(global, "G11") << "\nper-gesture margins: precision " << after.precision()
            << ", recall " << after.recall() << ", G6 " << recallOf(chosen, "G6") << ", G11 "
            << recallOf(chosen, "G11") << "\n";
  // Measured: the default gives precision 0.746, recall 0.663, G6 0, G11 0.10; the margins
  // searched on people 1-5 give precision 0.715, recall 0.719, G6 0.14, G11 0.10.
  EXPECT_LE(recallOf(global, "G6"), 0.05);
  EXPECT_GE(recallOf(chosen, "G6"), 0.1);
  EXPECT_GE(recallOf(chosen, "G11"), recallOf(global, "G11"));
  EXPECT_GE(after.recall(), before.recall() + 0.03);
  EXPECT_GE(after.precision(), 0.68);
  for (const std::int64_t latency : after.latencies)
    EXPECT_LE(std::abs(latency), 10);
}

// The subsequence-DTW baseline (SPRING against every example of people 1-5) on person 6 at its
// operating point: well below the default method's precision, as docs/recognition.md reports.
TEST(Msrc12Recognition, TheSubsequenceDtwBaselineOnTheSixthPerson) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev", folder);
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Capture> captures;
  std::vector<GroupedTrack> training;
  std::vector<GroupedTrack> person6;
  captures.reserve(files.size());
  for (const auto& file : files) {
    Result<Capture> capture = readMsrc12(file);
    ASSERT_TRUE(capture.isOk()) << capture.status().describe();
    captures.push_back(std::move(*capture));
    GroupedTrack grouped{{file.stem().string(), &captures.back().tracks()[0], {}},
                         performerOf(file.stem().string())};
    for (const FrameMarker& marker : captures.back().markers())
      grouped.tagged.actions.emplace_back(marker.frame, marker.label);
    (grouped.group == "p6" ? person6 : training).push_back(std::move(grouped));
  }
  std::vector<TaggedTrack> tagged;
  for (const GroupedTrack& track : training)
    tagged.push_back(track.tagged);
  GestureFeatureSpec spec;
  spec.metric = GestureMetric::Dtw;
  Result<GestureVocabulary> vocabulary = GestureVocabulary::fromTagged(tagged, spec);
  ASSERT_TRUE(vocabulary.isOk()) << vocabulary.status().describe();
  EXPECT_EQ(vocabulary->dtwTemplates().templateCount(),
            static_cast<int>(vocabulary->exampleCount()));
  std::vector<const GroupedTrack*> tests;
  for (const GroupedTrack& track : person6)
    tests.push_back(&track);
  const GestureDetectorOptions detector = defaultDetectorOptions(GestureMetric::Dtw);
  const GestureScore total = totalScore(scoreVocabulary(*vocabulary, tests, detector, 10).value());
  std::cout << "person 6, subsequence DTW: precision " << total.precision() << ", recall "
            << total.recall() << ", F1 " << total.f1() << " (" << total.actions << " actions, "
            << total.detections << " detections)\n";
  EXPECT_GE(total.actions, 190);
  EXPECT_GE(total.precision(), 0.30);  // measured 0.390 (recall 0.487)
  EXPECT_LE(total.precision(), 0.50);  // below the default method's 0.746 on this person
  EXPECT_GE(total.f1(), 0.36);         // measured 0.433
  for (const std::int64_t latency : total.latencies)
    EXPECT_LE(std::abs(latency), 10);
}

}  // namespace
}  // namespace segue
