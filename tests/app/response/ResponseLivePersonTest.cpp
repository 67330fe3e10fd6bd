// The Response panel with a live person: a depth camera (Segue's virtual camera, through the
// real OpenNI2 library) plays a synthetic person greeting; OpenNI2 gives no skeleton, so one is
// fitted to each depth frame as it arrives and fed to the recogniser at its rate, and what it
// recognises starts the character's transitions. The gestures are learnt from the session's
// captures, marked by hand at the frames their hands are highest. How many greetings are
// recognised depends on how fast the fit runs beside everything else (docs/recognition.md): it
// is printed, and what is recognised must be right.

#include <gtest/gtest.h>

#include <QDockWidget>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "response/ResponsePanel.h"
#include "segue/capture/NativeFormat.h"

namespace segue::app {
namespace {

using test::waitUntil;

// Per repetition (between the capture's "repetition" markers), the frame at which `joint` is
// highest (y points down in the camera's frame): a greeting's wave, a hurray's V.
std::vector<std::int64_t> highestFrames(const Capture& capture, Anatomy joint) {
  const SkeletonTrack& truth = *capture.track(TrackRole::GroundTruth);
  const int j = *truth.jointSet().indexOf(joint);
  std::vector<std::int64_t> starts;
  for (const FrameMarker& marker : capture.markers())
    if (marker.label == "repetition") starts.push_back(marker.frame);
  starts.push_back(truth.frameCount());
  std::vector<std::int64_t> frames;
  for (std::size_t r = 0; r + 1 < starts.size(); ++r) {
    std::int64_t best = starts[r];
    for (std::int64_t f = starts[r]; f < starts[r + 1]; ++f)
      if (truth.position(f, j).y() < truth.position(best, j).y()) best = f;
    frames.push_back(best);
  }
  return frames;
}

// Mean distance of a pose to the nearest pose of `truth` (the live stream loops the capture, so
// which frame it is at is not known exactly).
double distanceToNearestTruePose(std::span<const Eigen::Vector3f> pose,
                                 const SkeletonTrack& truth) {
  double best = std::numeric_limits<double>::infinity();
  for (std::int64_t f = 0; f < truth.frameCount(); ++f) {
    double sum = 0.0;
    for (std::size_t j = 0; j < pose.size(); ++j)
      sum += static_cast<double>((pose[j] - truth.position(f, static_cast<int>(j))).norm());
    best = std::min(best, sum / static_cast<double>(pose.size()));
  }
  return best;
}

TEST(ResponseLivePerson, ADepthCameraPlaysThePersonFittedFrameByFrameIntoTheRecogniser) {
  test::ScratchDir scratch("response-live");
  // The session: four greetings and four hurrays (their periods are 3.2 s and 2.6 s) to learn
  // from. The person: another take of the greeting, which the camera plays in a loop at half a
  // Kinect's resolution and frame rate (the recogniser's frames between are filled in).
  const auto sessionFile = test::writeSyntheticSession(
      scratch.path() / "session", {{.motion = "greeting", .seconds = 12.8, .seed = 5},
                                   {.motion = "hurray", .seconds = 10.4, .seed = 6}});
  ASSERT_TRUE(sessionFile.isOk()) << sessionFile.status().describe();
  const auto personFile = test::writeSyntheticSession(
      scratch.path() / "person",
      {{.motion = "greeting", .seconds = 9.6, .seed = 7, .width = 320, .fps = 15.0}});
  ASSERT_TRUE(personFile.isOk()) << personFile.status().describe();
  const auto greetingFolder = personFile->parent_path() / "greeting";
  auto greeting = readNativeCapture(greetingFolder);
  ASSERT_TRUE(greeting.isOk()) << greeting.status().describe();
  const SkeletonTrack& truth = *greeting->track(TrackRole::GroundTruth);

  auto window = test::makeTestWindow();
  ResponsePanel& panel = window->response();
  ASSERT_TRUE(test::openAndSettle(*window, *sessionFile, 2, [&] {
    return panel.library() != nullptr && panel.library()->library != nullptr;
  }));
  window->findChild<QDockWidget*>(QStringLiteral("responseDock"))->raise();

  // The live person first, so that no capture of the session is left out of the vocabulary.
  const QString source =
      QString::fromStdString("openni2://segue-virtual://" + greetingFolder.string());
  panel.setLiveSource(source);
  ASSERT_TRUE(panel.liveSelected());
  QString error;
  const auto mark = [&](int capture, Anatomy hand, const char* name) {
    for (std::int64_t frame : highestFrames(*window->session().capture(capture), hand)) {
      window->session().setPrimary({.capture = capture, .frame = frame});
      ASSERT_TRUE(panel.addExample(QString::fromLatin1(name), &error)) << error.toStdString();
    }
  };
  mark(0, Anatomy::HandRight, "greet");
  mark(1, Anatomy::HandLeft, "hurray");
  ASSERT_TRUE(panel.buildVocabularyFromSession(&error)) << error.toStdString();
  std::vector<std::string> names;
  for (const GestureClass& gesture : panel.vocabulary()->gestures())
    names.push_back(gesture.name);
  // The synthetic captures' own markers (each repetition's start) are learnt too.
  ASSERT_EQ(names, (std::vector<std::string>{"greet", "hurray", "repetition"}));
  const ClipLibrary& clips = *panel.library()->library;
  const int hurrayClip = *clips.find("hurray");
  panel.setClipOfGesture(0, hurrayClip);  // a greeting makes the character cheer
  panel.setClipOfGesture(2, -1);
  ASSERT_NE(panel.response(), nullptr) << panel.statusText().toStdString();
  ASSERT_TRUE(panel.response()->live());
  EXPECT_TRUE(panel.statusText().contains(QStringLiteral("live")))
      << panel.statusText().toStdString();

  // The fit starts once the floor and the person's build are measured (the device's frames
  // meanwhile wait or are dropped); from then on one loop of the recording and a bit.
  panel.setPlaying(true);
  ASSERT_TRUE(
      waitUntil([&] { return !panel.response()->personPose().empty() || !panel.playing(); }, 90000))
      << panel.statusText().toStdString();
  const double fitFrom = panel.response()->time();
  ASSERT_TRUE(waitUntil(
      [&] { return panel.response()->time() >= fitFrom + 10.5 || !panel.playing(); }, 90000))
      << panel.statusText().toStdString();
  ASSERT_TRUE(panel.playing()) << panel.statusText().toStdString();
  EXPECT_TRUE(panel.liveFeed().fitting()) << "OpenNI2 gives no skeleton: it is fitted";
  // The person as a fitted skeleton with their cloud, whenever a frame has one.
  ASSERT_TRUE(waitUntil([&] { return !panel.response()->personPose().empty(); }, 20000));
  EXPECT_GT(panel.personScene().skeletonJointCount(), 0);
  ASSERT_TRUE(waitUntil([&] { return panel.personCloudPoints().size() > 100; }, 5000));
  EXPECT_TRUE(panel.statusText().contains(QStringLiteral("Live from")))
      << panel.statusText().toStdString();

  if (const char* shots = std::getenv("SEGUE_TEST_SCREENSHOTS")) {
    window->grab().save(QString::fromLocal8Bit(shots) + QStringLiteral("/response-live.png"));
  }

  // Space pauses and releases the device; the clock stops.
  QTest::keyClick(&panel, Qt::Key_Space);
  EXPECT_FALSE(panel.playing());
  EXPECT_FALSE(panel.liveFeed().running());
  const double paused = panel.response()->time();
  QTest::qWait(300);
  EXPECT_EQ(panel.response()->time(), paused);

  // The recogniser was fed at its own 30 frames/s from the first frame on, the camera's 15
  // filled in, and what it was fed is kept as a track.
  const ResponseSession& response = *panel.response();
  EXPECT_GE(static_cast<double>(response.frameTimes().size()), 29.0 * paused);
  EXPECT_EQ(response.leads().size(), response.frameTimes().size() * 3);
  const SkeletonTrack& fed = *response.liveTrack();
  ASSERT_EQ(fed.frameCount(), static_cast<std::int64_t>(response.frameTimes().size()));
  // Its skeletons lie near the person's true poses (which frame is not known: the camera loops
  // and may drop frames): the median over the frames with one.
  std::vector<double> offs;
  for (std::int64_t f = 0; f < fed.frameCount(); f += 3) {
    if (!fed.hasSkeleton(f)) continue;
    offs.push_back(distanceToNearestTruePose(fed.positions(f), truth));
  }
  ASSERT_GE(offs.size(), static_cast<std::size_t>(fed.frameCount() / 3 / 4))
      << "a skeleton in at least a quarter of the frames fed";
  std::nth_element(offs.begin(), offs.begin() + static_cast<std::ptrdiff_t>(offs.size() / 2),
                   offs.end());
  const double medianOff = offs[offs.size() / 2];
  EXPECT_LT(medianOff, 0.06) << "median joint distance to the nearest true pose, m";

  // What is recognised is right: greetings start the mapped clip, and no hurray fires.
  int greets = 0, hurrays = 0, answered = 0;
  for (const ResponseLogEntry& entry : response.log()) {
    if (entry.gesture == QStringLiteral("greet")) {
      ++greets;
      if (entry.decision && entry.decision->targetClip == hurrayClip) ++answered;
    }
    if (entry.gesture == QStringLiteral("hurray")) ++hurrays;
  }
  std::cout << greets << " greetings recognised live in " << paused << " s (the fit from "
            << fitFrom << " s), " << hurrays << " hurrays; skeletons in " << offs.size() * 3
            << " of " << fed.frameCount() << " frames fed, median " << medianOff
            << " m from a true pose; " << panel.liveFeed().framesRead() << " device frames, "
            << panel.liveFeed().framesDropped() << " dropped\n";
  EXPECT_EQ(hurrays, 0);
  EXPECT_EQ(answered, greets);
  EXPECT_EQ(panel.logRows(), static_cast<int>(response.log().size()));

  // A device that is not there: a clear message, nothing playing, nothing crashed.
  panel.setLiveSource(QStringLiteral("openni2://segue-virtual:///no/such/capture"));
  panel.setPlaying(true);
  ASSERT_TRUE(waitUntil([&] { return !panel.playing(); }, 30000));
  EXPECT_TRUE(panel.statusText().contains(QStringLiteral("Live person stopped")))
      << panel.statusText().toStdString();
}

}  // namespace
}  // namespace segue::app
