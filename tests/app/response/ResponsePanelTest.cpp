// The Response panel, as a researcher uses it: a session of real MSRC-12 recordings
// (../shared/data/msrc12_dev: three gestures of people 1-3 and 6), gestures learnt from the
// session's other captures' tags, one of person 6's recordings played as the person. The
// character answers each recognised repetition with the clip it is mapped to, the log says what
// started, the strip holds the scores, keys trigger by hand, and a bad vocabulary file is
// refused in the status line.

#include <gtest/gtest.h>

#include <QDockWidget>
#include <QTest>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "response/ResponsePanel.h"

namespace segue::app {
namespace {

using test::waitUntil;

class ResponsePanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::filesystem::path data = test::sharedDataDir() / "msrc12_dev";
    if (!std::filesystem::exists(data)) GTEST_SKIP() << "shared data not present: " << data;
    // G1 (lift outstretched arms), G3 (push right) and G12 (kick) of four people.
    nlohmann::json captures = nlohmann::json::array();
    for (const char* stem :
         {"P1_1_1_p06", "P1_1_12_p06", "P2_1_1_p03", "P2_1_3_p03", "P2_1_12_p03", "P3_1_1_p01",
          "P3_1_3_p01", "P3_1_12_p01", "P3_2_1_p02", "P3_2_3_p02", "P3_2_12_p02"}) {
      captures.push_back(
          {{"name", stem}, {"path", (data / (std::string(stem) + ".csv")).string()}});
    }
    const nlohmann::json session = {{"format", "segue-session"},
                                    {"version", 1},
                                    {"name", "msrc12"},
                                    {"captures", captures},
                                    {"parameters", nlohmann::json::object()}};
    sessionFile_ = scratch_ / "session.segue.json";
    std::ofstream(sessionFile_) << session.dump(1);
    window_ = test::makeTestWindow();
    ASSERT_TRUE(test::openAndSettle(*window_, sessionFile_, 11, [this] {
      return panel().library() != nullptr && panel().library()->library != nullptr;
    }));
    window_->findChild<QDockWidget*>(QStringLiteral("responseDock"))->raise();
  }

  ResponsePanel& panel() { return window_->response(); }

  test::ScratchDir scratch_{"response_panel"};
  std::filesystem::path sessionFile_;
  std::unique_ptr<MainWindow> window_;
};

TEST_F(ResponsePanelTest, TheCharacterAnswersEachRecognisedRepetitionOfTheFirstRecording) {
  panel().setPerson(1);  // P1_1_12_p06: person 6 kicks, 10 tagged repetitions
  QString error;
  ASSERT_TRUE(panel().buildVocabularyFromSession(&error)) << error.toStdString();
  ASSERT_NE(panel().vocabulary(), nullptr);
  ASSERT_EQ(panel().vocabulary()->gestures().size(), 3U);  // G1, G12, G3 (sorted by name)
  // Each gesture starts the clip of its own first recording: G12 -> P2_1_12_p03 (capture 4).
  const ClipLibrary& clips = *panel().library()->library;
  const int kickClip = *clips.find("P2_1_12_p03");
  panel().setClipOfGesture(1, kickClip);
  ASSERT_NE(panel().response(), nullptr) << panel().statusText().toStdString();
  EXPECT_TRUE(panel().statusText().contains(QStringLiteral("P1_1_12_p06")));

  const ResponseSession& response = *panel().response();
  const auto tagged = static_cast<int>(response.taggedActions().size());
  ASSERT_GE(tagged, 8);
  panel().advanceTo(response.duration());
  int kicks = 0;
  int answered = 0;
  for (const ResponseLogEntry& entry : response.log()) {
    if (entry.gesture != QStringLiteral("G12")) continue;
    ++kicks;
    if (entry.decision && entry.decision->targetClip == kickClip) ++answered;
  }
  std::cout << kicks << " kicks recognised of " << tagged << " tagged, " << response.log().size()
            << " events in all\n";
  // Person 6 is not in the vocabulary (people 1-3 and the person's other recording are).
  EXPECT_GE(kicks, tagged - 3);
  EXPECT_LE(kicks, tagged + 2);
  EXPECT_EQ(answered, kicks);
  EXPECT_EQ(panel().logRows(), static_cast<int>(response.log().size()));
  EXPECT_TRUE(panel().logRow(0).contains(QStringLiteral("G12"))) << panel().logRow(0).toStdString();
  // The strip's data: a lead per gesture for every frame fed.
  EXPECT_EQ(response.leads().size(), response.frameTimes().size() * 3);
  EXPECT_EQ(response.frameTimes().size(),
            static_cast<std::size_t>(response.personTrack()->frameCount()));
  // The character is posed with the body, the person as a skeleton.
  EXPECT_GT(panel().characterScene().bodyPrimitiveCount(), 0);
  EXPECT_GT(panel().personScene().skeletonJointCount(), 0);

  // Keys 1-9 trigger by hand: key 3 starts clip 2.
  panel().setFocus();
  QTest::keyClick(&panel(), Qt::Key_3);
  ASSERT_FALSE(response.log().empty());
  EXPECT_TRUE(response.log().back().gesture.isEmpty());
  ASSERT_TRUE(response.log().back().decision.has_value());
  EXPECT_EQ(response.log().back().decision->targetClip, 2);

  if (const char* shots = std::getenv("SEGUE_TEST_SCREENSHOTS")) {
    window_->grab().save(QString::fromLocal8Bit(shots) + QStringLiteral("/response-window.png"));
  }
}

TEST_F(ResponsePanelTest, PlaysInRealTimeAndRestartsFromTheBeginning) {
  panel().setPerson(0);  // P1_1_1_p06
  QString error;
  ASSERT_TRUE(panel().buildVocabularyFromSession(&error)) << error.toStdString();
  ASSERT_NE(panel().response(), nullptr);
  panel().setPlaying(true);
  EXPECT_TRUE(panel().playing());
  ASSERT_TRUE(waitUntil([this] { return panel().response()->time() >= 0.5; }, 10000));
  QTest::keyClick(&panel(), Qt::Key_Space);  // pause
  EXPECT_FALSE(panel().playing());
  const double paused = panel().response()->time();
  QTest::qWait(200);
  EXPECT_EQ(panel().response()->time(), paused);
  panel().restart();
  EXPECT_EQ(panel().response()->time(), 0.0);
  EXPECT_EQ(panel().logRows(), 0);
}

// A person recorded with depth is shown as their cloud beside the skeleton: the depth points
// around it, the frame the skeleton is at; a skeleton-only recording has none.
TEST_F(ResponsePanelTest, APersonWithDepthIsShownAsTheirCloudAroundTheSkeleton) {
  const auto written = test::writeSyntheticSession(scratch_.path() / "depth",
                                                   {{.motion = "swinging_arms", .seconds = 1.0}});
  ASSERT_TRUE(written.isOk()) << written.status().describe();
  window_->session().openCapture(written->parent_path() / "swinging_arms");
  // The panel's clip library (not every panel's work on the new capture) is what it needs.
  ASSERT_TRUE(waitUntil(
      [this] {
        return window_->session().captureCount() == 12 && panel().settled() &&
               panel().library() != nullptr && panel().library()->library != nullptr &&
               panel().library()->library->size() == 12;
      },
      120000));
  panel().setPerson(11);
  QString error;
  ASSERT_TRUE(panel().buildVocabularyFromSession(&error)) << error.toStdString();
  ASSERT_NE(panel().response(), nullptr) << panel().statusText().toStdString();
  panel().advanceTo(0.5);
  const std::span<const Eigen::Vector3f> pose = panel().response()->personPose();
  ASSERT_FALSE(pose.empty());
  Eigen::AlignedBox3f near;
  for (const Eigen::Vector3f& joint : pose)
    if (joint.allFinite()) near.extend(joint);
  near.min() -= Eigen::Vector3f::Constant(0.26F);
  near.max() += Eigen::Vector3f::Constant(0.26F);
  const std::vector<Eigen::Vector3f>& cloud = panel().personCloudPoints();
  EXPECT_GT(cloud.size(), 200U);
  for (const Eigen::Vector3f& point : cloud)
    ASSERT_TRUE(near.contains(point));
  // Most of them on the body: within 0.15 m of the skeleton's box, not the floor around it.
  near.min() += Eigen::Vector3f::Constant(0.11F);
  near.max() -= Eigen::Vector3f::Constant(0.11F);
  const auto onBody = std::count_if(cloud.begin(), cloud.end(),
                                    [&near](const Eigen::Vector3f& p) { return near.contains(p); });
  EXPECT_GT(onBody, static_cast<long>(cloud.size() * 7 / 10));
  panel().setCloudShown(false);
  EXPECT_TRUE(panel().personCloudPoints().empty());
  panel().setCloudShown(true);
  EXPECT_EQ(panel().personCloudPoints().size(), cloud.size());
  // A skeleton-only recording (MSRC-12) shows no cloud.
  panel().setPerson(1);
  ASSERT_NE(panel().response(), nullptr);
  panel().advanceTo(0.5);
  EXPECT_TRUE(panel().personCloudPoints().empty());
}

TEST_F(ResponsePanelTest, ExamplesMarkedAtTheTimelinesFrameBecomeAGestureAndSaveAsAVocabulary) {
  panel().setPerson(0);
  QString error;
  // Nothing to mark in the person's own capture, nor without a name.
  window_->session().setPrimary({.capture = 0, .frame = 100});
  EXPECT_FALSE(panel().addExample(QStringLiteral("lift"), &error));
  EXPECT_TRUE(error.contains(QStringLiteral("person's own capture"))) << error.toStdString();
  // Three action points of P2_1_1_p03 (capture 2): its first three tags, as "lift".
  const std::shared_ptr<const Capture> other = window_->session().capture(2);
  ASSERT_GE(other->markers().size(), 3U);
  for (int k = 0; k < 3; ++k) {
    window_->session().setPrimary({.capture = 2, .frame = other->markers()[k].frame});
    EXPECT_FALSE(panel().addExample(QString(), &error));
    ASSERT_TRUE(panel().addExample(QStringLiteral("lift"), &error)) << error.toStdString();
  }
  EXPECT_EQ(panel().markedActions().size(), 3U);
  EXPECT_TRUE(panel().statusText().contains(QStringLiteral("example 3")))
      << panel().statusText().toStdString();
  ASSERT_TRUE(panel().buildVocabularyFromSession(&error)) << error.toStdString();
  const auto& gestures = panel().vocabulary()->gestures();
  const auto lift = std::find_if(gestures.begin(), gestures.end(),
                                 [](const GestureClass& g) { return g.name == "lift"; });
  ASSERT_NE(lift, gestures.end());
  EXPECT_EQ(lift->examples.size(), 3U);
  EXPECT_EQ(lift->examples.front().source, "P2_1_1_p03");

  const auto file = scratch_ / "marked.json";
  ASSERT_TRUE(panel().saveVocabulary(QString::fromStdString(file.string()), &error))
      << error.toStdString();
  Result<GestureVocabulary> read = GestureVocabulary::read(file);
  ASSERT_TRUE(read.isOk()) << read.status().describe();
  EXPECT_EQ(read->toJson(), panel().vocabulary()->toJson());
}

TEST_F(ResponsePanelTest, ABadVocabularyFileIsRefusedInTheStatusLine) {
  const auto bad = scratch_ / "bad.json";
  std::ofstream(bad) << R"({"format": "segue.gesture_vocabulary", "version": 7})";
  QString error;
  EXPECT_FALSE(panel().loadVocabulary(QString::fromStdString(bad.string()), &error));
  EXPECT_TRUE(error.contains(QStringLiteral("version 7"))) << error.toStdString();
  EXPECT_EQ(panel().vocabulary(), nullptr);
  // A session whose other captures have no tags cannot teach gestures.
  EXPECT_FALSE(
      panel().loadVocabulary(QString::fromStdString((scratch_ / "none.json").string()), &error));
  EXPECT_TRUE(error.contains(QStringLiteral("none.json"))) << error.toStdString();
}

}  // namespace
}  // namespace segue::app
