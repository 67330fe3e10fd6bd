// The transition preview drives core's transition engine: the pose it plays is the Animator's
// for the same commands, the metrics it shows are runTriggerScript's, keys 1-9 trigger at the
// moment of playback, a motion-graph edge enters its target at the edge's frame, and the
// exports write what they say (PNG frames of the stated size, a video, a BVH that reads back).
#include <gtest/gtest.h>

#include <QDoubleSpinBox>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include <QElapsedTimer>

#include "AppTestSupport.h"
#include "MainWindow.h"
#include "SyntheticSession.h"
#include "TestPaths.h"
#include "WorkbenchWindow.h"
#include "capture/TimelinePanel.h"
#include "segue/animation/Bvh.h"
#include "segue/render/AnimationExport.h"
#include "session/ParametersPanel.h"
#include "transition/TransitionCurves.h"
#include "transition/TransitionPreviewPanel.h"

namespace segue::app {
namespace {

using test::waitUntil;

class TransitionPreviewPanelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto written = test::cachedSyntheticSession(
        "transition-preview",
        {{.motion = "greeting", .seconds = 3.5, .seed = 11},
         {.motion = "hurray", .seconds = 3.0, .seed = 12},
         {.motion = "handshake", .seconds = 3.5, .seed = 13, .colour = true}});
    ASSERT_TRUE(written.isOk()) << written.status().describe();
    sessionFile_ = *written;
  }

  void SetUp() override {
    window_ = test::makeTestWindow();
    ASSERT_TRUE(test::openAndSettle(
        *window_, sessionFile_, 3,
        [this] {
          return panel().library() != nullptr && panel().library()->library != nullptr &&
                 panel().preview() != nullptr;
        },
        300000));
    ASSERT_EQ(panel().library()->library->size(), 3);
  }

  TransitionPreviewPanel& panel() { return window_->transitionPreview(); }
  // A preview is computed on a worker; this waits for the newest one to arrive.
  void waitForPreview() {
    ASSERT_TRUE(waitUntil([this] { return !panel().previewJob().running(); }));
  }
  const ClipLibrary& clips() { return *panel().library()->library; }

  // What core's trigger-script player gives for the panel's current inputs.
  ScriptResult engineResult() {
    const PlayedPreview& played = *panel().preview();
    ScriptOptions options;
    options.startClip = clips().clip(played.request.sourceClip).name();
    options.method = played.request.method;
    options.transition = played.request.transition;
    auto result = runTriggerScript(panel().library()->library, panel().library()->similarity,
                                   played.request.triggers, options);
    EXPECT_TRUE(result.isOk()) << result.status().describe();
    return std::move(result).value();
  }

  // Positions of an animator at `time`.
  static std::vector<Eigen::Vector3f> positionsAt(const Animator& animator, double time) {
    std::vector<Eigen::Vector3f> out(static_cast<std::size_t>(animator.rig().jointCount()));
    AnimatorScratch scratch = animator.makeScratch();
    animator.samplePositions(time, out, scratch);
    return out;
  }

  static float largestDifference(const std::vector<Eigen::Vector3f>& a,
                                 const std::vector<Eigen::Vector3f>& b) {
    EXPECT_EQ(a.size(), b.size());
    float largest = 0.0F;
    for (std::size_t j = 0; j < std::min(a.size(), b.size()); ++j)
      largest = std::max(largest, (a[j] - b[j]).norm());
    return largest;
  }

  static std::filesystem::path sessionFile_;
  std::unique_ptr<MainWindow> window_;
};

std::filesystem::path TransitionPreviewPanelTest::sessionFile_;

TEST_F(TransitionPreviewPanelTest, PlaysTheAnimatorsPoseForTheSameCommands) {
  panel().setClips(0, 2);
  waitForPreview();
  panel().setMethod(TransitionMethod::Blend);
  waitForPreview();
  panel().setTriggerFraction(0.4);
  waitForPreview();
  const double trigger = 0.4 * clips().clip(0).length();
  ASSERT_EQ(panel().preview()->request.triggers.size(), 1U);
  EXPECT_NEAR(panel().preview()->request.triggers[0].time, trigger, 1e-12);

  // The same commands on an animator of the test's own.
  Animator animator(panel().library()->library);
  ASSERT_TRUE(animator.play(0.0, 0).isOk());
  const TransitionPolicy policy(TransitionParameters{}, panel().library()->similarity);
  const auto decision = policy.trigger(animator, trigger, 2, TransitionMethod::Blend);
  ASSERT_TRUE(decision.isOk());
  EXPECT_EQ(decision->applied, AppliedTransition::Blend);
  for (const double t : {0.1, trigger + 0.1, trigger + 0.5, panel().preview()->duration() - 0.1}) {
    panel().seek(t);
    EXPECT_EQ(panel().time(), t);
    EXPECT_EQ(largestDifference(panel().shownPose(), positionsAt(animator, t)), 0.0F) << t;
    // The scene shows that pose: every joint as a skeleton point, the body as 18 primitives.
    EXPECT_EQ(panel().scene().skeletonJointCount(), clips().rig().jointCount());
    EXPECT_EQ(panel().scene().bodyPrimitiveCount(), kBodyPrimitiveCount);
  }
  // Mid-blend the pose is neither clip's alone.
  Animator sourceOnly(panel().library()->library);
  ASSERT_TRUE(sourceOnly.play(0.0, 0).isOk());
  EXPECT_GT(largestDifference(positionsAt(animator, trigger + 0.5),
                              positionsAt(sourceOnly, trigger + 0.5)),
            0.01F);
}

TEST_F(TransitionPreviewPanelTest, TheCloudIsThePersonPosedOntoThePoseShown) {
  panel().setClips(0, 2);
  waitForPreview();
  panel().setShowCloud(true);
  ASSERT_TRUE(waitUntil([this] { return !panel().cloudJob().running(); }, 120000));
  const double trigger = panel().preview()->request.triggers.front().time;
  ASSERT_GT(panel().preview()->duration() - 0.1, trigger + 1.0);  // the last frame is clip 2's
  for (const double t : {0.1, trigger + 0.3, panel().preview()->duration() - 0.1}) {
    panel().seek(t);
    const auto& cloud = panel().cloudPoints();
    ASSERT_GT(cloud.size(), 100U) << t;
    // The cloud stands where the pose does (its flesh around the skeleton), whichever clip
    // it came from, and replaces the synthetic body.
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (const Eigen::Vector3f& p : cloud)
      centre += p;
    centre /= static_cast<float>(cloud.size());
    const Eigen::Vector3f spine = panel().shownPose()[1];
    EXPECT_LT((centre - spine).head<2>().norm(), 0.25F) << t;
    EXPECT_FALSE(panel().scene().bodyVisible()) << t;
    // The handshake (clip 2, which ends the preview) has colour registered to its depth: its
    // cloud takes the camera's colours; the greeting's, coloured by depth, cannot.
    if (t < trigger) {
      EXPECT_FALSE(panel().cloudInCameraColour()) << t;
    } else if (t > trigger + 1.0) {
      EXPECT_TRUE(panel().cloudInCameraColour()) << t;
    }
    if (const char* folder = std::getenv("SEGUE_TEST_GRABS")) {
      panel().grab().save(QString::fromLocal8Bit(folder) +
                          QStringLiteral("/preview-cloud-%1.png").arg(t, 0, 'f', 1));
    }
  }
  panel().setShowCloud(false);
  EXPECT_TRUE(panel().cloudPoints().empty());
  EXPECT_TRUE(panel().scene().bodyVisible());
}

TEST_F(TransitionPreviewPanelTest, TriggerAndMethodChangeTheMetricsToTheEngines) {
  panel().setClips(0, 1);
  waitForPreview();
  std::vector<double> bounces;
  std::vector<double> jumpAtTrigger;  // the largest speed jump within a frame of the trigger
  for (const TransitionMethod method :
       {TransitionMethod::Policy, TransitionMethod::Immediate, TransitionMethod::CrossFade}) {
    for (const double s : {0.3, 0.7}) {
      panel().setMethod(method);
      waitForPreview();
      QElapsedTimer clock;
      clock.start();
      panel().setTriggerFraction(s);
      waitForPreview();
      // What one preview costs (on a worker; reported, not asserted: speed is for benchmarks).
      std::cout << "[ info     ] " << toString(method) << " s = " << s << ": preview computed in "
                << clock.elapsed() << " ms\n";
      const PlayedPreview& played = *panel().preview();
      ASSERT_EQ(played.request.method, method);
      ASSERT_EQ(played.result.transitions.size(), 1U);
      const ScriptResult engine = engineResult();
      const ArtifactMetrics& shown = played.result.transitions[0].metrics;
      const ArtifactMetrics& expected = engine.transitions[0].metrics;
      EXPECT_EQ(shown.bounce, expected.bounce);
      EXPECT_EQ(shown.jerkEnergy, expected.jerkEnergy);
      EXPECT_EQ(shown.boneLengthError, expected.boneLengthError);
      EXPECT_EQ(shown.footSliding, expected.footSliding);
      EXPECT_EQ(shown.naturalnessMean, expected.naturalnessMean);
      EXPECT_EQ(shown.windowStart, expected.windowStart);
      EXPECT_EQ(shown.samples, expected.samples);
      // The readout prints them.
      panel().seek(played.request.triggers[0].time + 0.05);
      EXPECT_TRUE(panel().metricsText().contains(shortNumber(expected.bounce)))
          << panel().metricsText().toStdString();
      // The speed-jump curve's largest value in the window is the bounce.
      const auto& curve = panel().curves().lanes().at(0).values;
      const auto first = static_cast<std::size_t>(std::llround(shown.windowStart * 30.0));
      const auto last = first + static_cast<std::size_t>(shown.samples) - 1;
      ASSERT_LT(last, curve.size());
      const double peak = *std::max_element(curve.begin() + static_cast<std::ptrdiff_t>(first) + 2,
                                            curve.begin() + static_cast<std::ptrdiff_t>(last) + 1);
      EXPECT_NEAR(peak, shown.bounce, 1e-9);
      bounces.push_back(shown.bounce);
      const auto k = static_cast<std::size_t>(std::llround(played.request.triggers[0].time * 30.0));
      jumpAtTrigger.push_back(
          *std::max_element(curve.begin() + static_cast<std::ptrdiff_t>(k) - 1,
                            curve.begin() + static_cast<std::ptrdiff_t>(k) + 3));
    }
  }
  // The policy blends at s = 0.3 and cross-fades at 0.7 (T = 0.6); with T = 0.2 it fades at 0.3.
  panel().setMethod(TransitionMethod::Policy);
  waitForPreview();
  panel().setTriggerFraction(0.3);
  waitForPreview();
  EXPECT_EQ(panel().preview()->result.transitions[0].decision.applied, AppliedTransition::Blend);
  panel().setThreshold(0.2);
  waitForPreview();
  EXPECT_EQ(panel().preview()->result.transitions[0].decision.applied,
            AppliedTransition::CrossFade);
  EXPECT_EQ(panel().preview()->result.transitions[0].metrics.bounce,
            engineResult().transitions[0].metrics.bounce);
  // Moving the trigger changes the numbers; at the trigger a plain switch jumps where a
  // cross-fade does not (elsewhere in the window the sensor's own jitter may dominate).
  EXPECT_NE(bounces[0], bounces[1]);
  EXPECT_GT(jumpAtTrigger[2], jumpAtTrigger[4]);
  EXPECT_GT(jumpAtTrigger[3], jumpAtTrigger[5]);

  // The sweep over trigger times runs off the GUI thread and holds the engine's bounce per s.
  ASSERT_TRUE(waitUntil([this] { return !panel().sweepJob().running(); }));
  ASSERT_EQ(panel().sweep().size(), 21U);
  const auto swept = sweepTrigger(*panel().library(), 0, 1, TransitionMethod::Policy,
                                  TransitionParameters{.threshold = 0.2}, sweepFractions(21));
  ASSERT_TRUE(swept.isOk());
  for (std::size_t k = 0; k < swept->size(); ++k)
    EXPECT_EQ(panel().sweep()[k].bounce, (*swept)[k].bounce) << k;
}

TEST_F(TransitionPreviewPanelTest, TheParametersPanelsTIsThePreviewsAndUndoable) {
  panel().setClips(0, 1);
  waitForPreview();
  const QString key = QStringLiteral("policy.threshold");
  ASSERT_DOUBLE_EQ(window_->parameters().value(key), 0.6);  // the paper's T
  // From the parameters panel to the preview.
  QDoubleSpinBox* spin = window_->parametersPanel().spinBox(key);
  ASSERT_NE(spin, nullptr);
  spin->setValue(0.25);
  EXPECT_DOUBLE_EQ(panel().threshold(), 0.25);
  waitForPreview();
  EXPECT_DOUBLE_EQ(panel().preview()->request.transition.threshold, 0.25);
  // From the preview's own box to the parameters.
  auto* box = panel().findChild<QDoubleSpinBox*>(QStringLiteral("policyThreshold"));
  ASSERT_NE(box, nullptr);
  box->setValue(0.8);
  EXPECT_DOUBLE_EQ(window_->parameters().value(key), 0.8);
  EXPECT_DOUBLE_EQ(spin->value(), 0.8);
  // Consecutive edits of one parameter are one undo step (as a slider drag is).
  window_->undoStack().undo();
  EXPECT_DOUBLE_EQ(window_->parameters().value(key), 0.6);
  EXPECT_DOUBLE_EQ(panel().threshold(), 0.6);
  waitForPreview();
  EXPECT_DOUBLE_EQ(panel().preview()->request.transition.threshold, 0.6);
}

TEST_F(TransitionPreviewPanelTest, KeyTwoDuringPlaybackTransitionsToClipTwoThen) {
  panel().setClips(0, 2);
  waitForPreview();
  panel().setMethod(TransitionMethod::Policy);
  waitForPreview();
  panel().setTriggerFraction(0.95);
  waitForPreview();
  panel().seek(0.0);
  panel().setFocus();
  QTest::keyClick(&panel(), Qt::Key_Space);
  ASSERT_TRUE(panel().playing());
  EXPECT_FALSE(window_->timeline().playing());  // space went to the panel, not the timeline
  ASSERT_TRUE(waitUntil([this] { return panel().time() > 0.4; }, 10000));
  const double pressed = panel().time();
  QTest::keyClick(&panel(), Qt::Key_2);
  waitForPreview();
  const PlayedPreview& played = *panel().preview();
  // The slider's later trigger is overtaken: one trigger, clip 2 (index 1), at that moment.
  ASSERT_EQ(played.request.triggers.size(), 1U);
  EXPECT_EQ(played.request.triggers[0].time, pressed);
  EXPECT_EQ(played.request.triggers[0].clip, clips().clip(1).name());
  const TransitionDecision& decision = played.result.transitions[0].decision;
  EXPECT_EQ(decision.sourceClip, 0);
  EXPECT_EQ(decision.targetClip, 1);
  EXPECT_NEAR(decision.normalizedTime, pressed / clips().clip(0).length(), 1e-12);
  EXPECT_EQ(panel().targetClip(), 1);
  EXPECT_TRUE(panel().playing());

  // Key 3 a moment later interrupts with clip 3 and keeps the first trigger.
  ASSERT_TRUE(waitUntil([&] { return panel().time() > pressed + 0.2; }, 10000));
  const double second = panel().time();
  QTest::keyClick(&panel(), Qt::Key_3);
  waitForPreview();
  ASSERT_EQ(panel().preview()->request.triggers.size(), 2U);
  EXPECT_EQ(panel().preview()->request.triggers[1].time, second);
  EXPECT_EQ(panel().preview()->result.transitions[1].decision.targetClip, 2);
  QTest::keyClick(&panel(), Qt::Key_Space);
  EXPECT_FALSE(panel().playing());

  // What is shown is the Animator's for those commands.
  Animator animator(panel().library()->library);
  ASSERT_TRUE(animator.play(0.0, 0).isOk());
  const TransitionPolicy policy(TransitionParameters{}, panel().library()->similarity);
  ASSERT_TRUE(policy.trigger(animator, pressed, 1, TransitionMethod::Policy).isOk());
  ASSERT_TRUE(policy.trigger(animator, second, 2, TransitionMethod::Policy).isOk());
  const double t = second + 0.3;
  panel().seek(t);
  EXPECT_EQ(largestDifference(panel().shownPose(), positionsAt(animator, t)), 0.0F);
}

TEST_F(TransitionPreviewPanelTest, PreviewConnectionEntersTheTargetAtTheEdgesFrame) {
  panel().setMethod(TransitionMethod::Immediate);
  waitForPreview();
  panel().previewConnection(0, 40, 2, 25);
  // Graph edges address whole captures: the clips are rebuilt first.
  ASSERT_TRUE(waitUntil([this] {
    return panel().settled() && panel().library()->frames == ClipFrames::Whole &&
           panel().preview() != nullptr && panel().preview()->request.triggers.size() == 1 &&
           panel().preview()->request.triggers[0].clipTime > 0.0;
  }));
  const double fps = clips().clip(2).fps();
  const TriggerEvent& trigger = panel().preview()->request.triggers[0];
  EXPECT_NEAR(trigger.time, 40.0 / clips().clip(0).fps(), 1e-9);
  EXPECT_NEAR(trigger.clipTime, 25.0 / fps, 1e-9);
  EXPECT_EQ(panel().sourceClip(), 0);
  EXPECT_EQ(panel().targetClip(), 2);
  EXPECT_EQ(panel().preview()->result.transitions[0].decision.targetClipTime, trigger.clipTime);

  // An immediate switch shows the target's own frame 25 + 6 a fifth of a second later.
  Animator target(panel().library()->library);
  ASSERT_TRUE(target.play(0.0, 2, PlayOptions{.clipTime = 31.0 / fps}).isOk());
  panel().seek(trigger.time + 6.0 / fps);
  EXPECT_LT(largestDifference(panel().shownPose(), positionsAt(target, 0.0)), 1e-5F);
  // Changing the method keeps the edge's entry frame.
  QElapsedTimer clock;
  clock.start();
  panel().setMethod(TransitionMethod::CrossFade);
  waitForPreview();
  std::cout << "[ info     ] whole-capture preview computed in " << clock.elapsed() << " ms\n";
  EXPECT_NEAR(panel().preview()->request.triggers[0].clipTime, 25.0 / fps, 1e-9);
  EXPECT_EQ(panel().preview()->result.transitions[0].decision.applied,
            AppliedTransition::CrossFade);
}

TEST_F(TransitionPreviewPanelTest, ExportsPngSequenceVideoAndBvh) {
  panel().setClips(1, 0);
  waitForPreview();
  panel().setTriggerFraction(0.5);
  waitForPreview();
  const ScriptResult& result = panel().preview()->result;
  const std::int64_t frames = result.frameCount();
  ASSERT_GT(frames, 30);
  test::ScratchDir scratch("transition-preview-export");
  const std::filesystem::path folder = scratch.path() / "frames";
  QString error;
  ASSERT_TRUE(panel().exportPngSequence(QString::fromStdString(folder.string()), 160, 120, &error))
      << error.toStdString();
  bool finished = false;
  bool succeeded = false;
  QObject::connect(&panel(), &TransitionPreviewPanel::exportFinished, &panel(),
                   [&](bool ok, const QString&) {
                     finished = true;
                     succeeded = ok;
                   });
  ASSERT_TRUE(waitUntil([&] { return finished; }, 300000));
  EXPECT_TRUE(succeeded);
  int written = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".png") ++written;
  }
  EXPECT_EQ(written, frames);
  const QImage first(
      QString::fromStdString(render::sequenceFramePath(folder, "frame", 0).string()));
  const QImage last(
      QString::fromStdString(render::sequenceFramePath(folder, "frame", frames - 1).string()));
  EXPECT_EQ(first.size(), QSize(160, 120));
  EXPECT_EQ(last.size(), QSize(160, 120));
  // The character is drawn and moves: the first and last frames differ.
  EXPECT_GT(test::compareImages(first, last).fractionDifferent, 0.001);

  // Video: Ogg Theora (Debian's VTK has no FFMPEG writer).
  finished = false;
  const std::filesystem::path video = scratch.path() / "preview.ogv";
  ASSERT_TRUE(panel().exportVideo(QString::fromStdString(video.string()), 160, 120, &error))
      << error.toStdString();
  ASSERT_TRUE(waitUntil([&] { return finished; }, 300000));
  EXPECT_TRUE(succeeded);
  ASSERT_TRUE(std::filesystem::exists(video));
  EXPECT_GT(std::filesystem::file_size(video), 1000U);
  EXPECT_EQ(test::readText(video).substr(0, 4), "OggS");

  // BVH: reads back with every frame and every joint of the rig.
  const std::filesystem::path bvh = scratch.path() / "preview.bvh";
  ASSERT_TRUE(panel().exportBvh(QString::fromStdString(bvh.string()), &error))
      << error.toStdString();
  auto document = readBvh(bvh);
  ASSERT_TRUE(document.isOk()) << document.status().describe();
  EXPECT_EQ(document->frameCount, frames);
  EXPECT_EQ(static_cast<int>(document->joints.size()), clips().rig().jointCount());
  EXPECT_NEAR(document->frameTime, 1.0 / result.sampleRate, 1e-6);
  // glTF: a file whose animation has a key per frame of the preview.
  const std::filesystem::path glb = scratch.path() / "preview.glb";
  ASSERT_TRUE(panel().exportGltf(QString::fromStdString(glb.string()), &error))
      << error.toStdString();
  const std::string glbBytes = test::readText(glb);
  ASSERT_GT(glbBytes.size(), 1000U);
  EXPECT_EQ(glbBytes.substr(0, 4), "glTF");
  EXPECT_NE(glbBytes.find("\"name\":\"transition\""), std::string::npos);
  // A bad size is refused, nothing started.
  EXPECT_FALSE(
      panel().exportPngSequence(QString::fromStdString(folder.string()), 161, 120, &error));
  EXPECT_FALSE(panel().exporting());
}

}  // namespace
}  // namespace segue::app
