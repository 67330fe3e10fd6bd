// Walks of a synthetic capture's person clouds through its motion graph, against the true body
// surface at the walk's smoothed pose: posing and blending beat the naive cut, a seam's jump
// falls inside the clip's own frame-to-frame motion, and stretching bones to the skeleton's
// lengths changes little.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "segue/analysis/MotionGraphBuilder.h"
#include "segue/analysis/TemporalSmoothing.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/skinning/WalkCloudMetrics.h"
#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

struct SceneClip {
  SyntheticCapture made;
  PersonCloudSequence clouds;
  CloudBinding binding;
  const SkeletonTrack& truth() const { return *made.capture.track(TrackRole::GroundTruth); }
  const SkeletonTrack& sensor() const { return *made.capture.track(TrackRole::Sensor); }
};

struct WalkScene {
  std::vector<std::unique_ptr<SceneClip>> clips;
  MotionGraph graph;
  GraphWalk walk;
  std::optional<StitchedWalk> stitched;
  const SkeletonTrack& truth() const { return clips.front()->truth(); }
  std::vector<WalkCloudClip> cloudClips() const {
    std::vector<WalkCloudClip> out;
    for (std::size_t c = 0; c < clips.size(); ++c) {
      out.push_back(
          {"clip" + std::to_string(c), &clips[c]->clouds, &clips[c]->binding, &clips[c]->truth()});
    }
    return out;
  }
};

// Two takes of arm swinging (six seconds each at 320 x 240, without sensor noise so that the
// truth distance measures the method rather than the sensor), segmented with the sensor
// skeleton as seeds and bound to the true skeleton; a random walk of eight segments through
// their motion graph.
const WalkScene& scene() {
  static std::unique_ptr<WalkScene> made;
  if (made) return *made;
  auto s = std::make_unique<WalkScene>();
  std::vector<MotionGraphClipInput> inputs;
  for (const char* motion : {"ready", "handshake", "hurray"}) {
    SynthSpec spec;
    spec.motion = motion;
    spec.durationSeconds = 8.0;
    spec.seed = 77;
    spec.depthNoise.enabled = false;
    spec.camera.intrinsics =
        Intrinsics{.width = 320, .height = 240, .fx = 262.5, .fy = 262.5, .cx = 159.5, .cy = 119.5};
    auto clip = std::make_unique<SceneClip>(SceneClip{makeSyntheticCapture(spec).value(), {}, {}});
    clip->clouds =
        segmentCapture(clip->made.capture, clip->sensor(), PersonSegmenterOptions{}).value();
    clip->binding = bindCloudSequence(clip->clouds, clip->truth(), {}).value();
    s->clips.push_back(std::move(clip));
  }
  std::vector<const SkeletonTrack*> tracks;
  for (std::size_t c = 0; c < s->clips.size(); ++c) {
    inputs.push_back({"clip" + std::to_string(c), &s->clips[c]->truth(), 30.0});
    tracks.push_back(&s->clips[c]->truth());
  }
  MotionGraphBuildOptions build;
  build.targetCoverage = 0.9;
  build.transitions.threshold = 0.35;
  auto graph = buildMotionGraph(inputs, build).value();
  s->graph = graph.graph.largestStronglyConnectedComponent();
  s->walk = randomGraphWalk(s->graph, {.segments = 8, .seed = 3}).value();
  StitchOptions stitch;
  stitch.smoothing.replacedFrames = 3;
  s->stitched = stitchGraphWalk(s->walk, s->graph, tracks, stitch).value();
  made = std::move(s);
  return *made;
}

WalkCloudAnimation animate(const WalkCloudOptions& options) {
  const WalkScene& s = scene();
  return WalkCloudAnimation::create(s.walk, *s.stitched, s.cloudClips(), options).value();
}

WalkCloudMeasures measure(const WalkCloudAnimation& animation) {
  const WalkScene& s = scene();
  const SyntheticBodyClouds body(s.clips.front()->made.scene->body(),
                                 *s.clips.front()->made.capture.intrinsics(), 0.02);
  const TruthSource truth = [&](std::int64_t t) {
    return body.truthAt(s.stitched->smoothed.positions(t));
  };
  return measureWalkClouds(animation, truth).value();
}

TEST(WalkCloudsTest, PosedSeamsLieOnTheTrueBodyAndJumpNoMoreThanTheClipsOwnMotion) {
  const WalkScene& s = scene();
  const WalkCloudMeasures naive = measure(animate({.warp = false}));
  int smoothedSeams = 0;
  struct Variant {
    const char* name;
    WalkCloudOptions options;
  };
  for (const Variant& variant :
       {Variant{"none", {.blend = SeamBlend::None}},
        Variant{"none, stretched bones", {.blend = SeamBlend::None, .stretchBones = true}},
        Variant{"dissolve", {.blend = SeamBlend::Dissolve}},
        Variant{"morph", {.blend = SeamBlend::Morph}}}) {
    const WalkCloudMeasures posed = measure(animate(variant.options));
    ASSERT_EQ(posed.seams.size(), naive.seams.size());
    for (std::size_t i = 0; i < posed.seams.size(); ++i) {
      const SeamCloudMeasure& seam = posed.seams[i];
      const SeamCloudMeasure& cut = naive.seams[i];
      if (s.stitched->seams[i].replacedEachSide == 0) {
        // Nothing was smoothed there (a one-frame segment): the cut is shown as it is.
        EXPECT_DOUBLE_EQ(seam.surfaceMean, cut.surfaceMean);
        continue;
      }
      ++smoothedSeams;
      // The table of docs/cloud-animation.md.
      std::cout << variant.name << " seam " << seam.frame << ": surface " << seam.surfaceMean
                << " (cut " << cut.surfaceMean << "), Chamfer " << seam.truthMean << " (cut "
                << cut.truthMean << "), jump " << seam.jump << " (cut " << cut.jump
                << "), within-clip p95 " << naive.withinClipP95 << "\n";
      // Posed onto the smoothed skeleton the points lie on the body at that pose; the cut's
      // points lie where the body was before smoothing moved it (by a millimetre or more at
      // the seams with a real jump, where posing must halve the error at least).
      EXPECT_LT(seam.surfaceMean, cut.surfaceMean > 0.001 ? 0.5 * cut.surfaceMean : cut.surfaceMean)
          << variant.name << ", seam after walk frame " << seam.frame;
      EXPECT_LT(seam.surfaceMean, 0.001) << variant.name;
      EXPECT_LE(seam.jump, naive.withinClipP95)
          << variant.name << ", seam after walk frame " << seam.frame;
    }
  }
  EXPECT_GE(smoothedSeams, 8);
  EXPECT_EQ(naive.heldFrames, 0);
  // Captured frames are the truth itself here (no sensor noise): the floor of the measures.
  EXPECT_LT(naive.capturedSurfaceMean, 0.0005);
}

TEST(WalkCloudsTest, WithTheSensorSkeletonStretchingBonesChangesTheSeamsByLittle) {
  // Posed by the sensor's skeleton (smoothed over time, as `segue animate` poses), whose bone
  // lengths wander by centimetres from frame to frame: the truth's bones keep their lengths, so
  // stretching the flesh to the skeleton's follows the skeleton's errors as much as the body.
  const WalkScene& s = scene();
  std::vector<SkeletonTrack> sensor;
  std::vector<CloudBinding> bindings;
  for (const auto& clip : s.clips) {
    sensor.push_back(smoothTrackOverTime(clip->sensor(), kDefaultPoseSmoothingFrames).value());
    bindings.push_back(bindCloudSequence(clip->clouds, sensor.back(), {}).value());
  }
  std::vector<const SkeletonTrack*> tracks;
  std::vector<WalkCloudClip> clips = s.cloudClips();
  for (std::size_t c = 0; c < clips.size(); ++c) {
    tracks.push_back(&sensor[c]);
    clips[c].binding = &bindings[c];
    clips[c].skeleton = &sensor[c];
  }
  StitchOptions stitch;
  stitch.smoothing.replacedFrames = 3;
  const StitchedWalk posedWalk = stitchGraphWalk(s.walk, s.graph, tracks, stitch).value();
  const auto measureSensor = [&](bool stretchBones) {
    return measure(
        WalkCloudAnimation::create(s.walk, posedWalk, clips,
                                   {.blend = SeamBlend::None, .stretchBones = stretchBones})
            .value());
  };
  const WalkCloudMeasures rigid = measureSensor(false), stretched = measureSensor(true);
  int smoothedSeams = 0;
  for (std::size_t i = 0; i < rigid.seams.size(); ++i) {
    if (posedWalk.seams[i].replacedEachSide == 0) continue;
    ++smoothedSeams;
    const SeamCloudMeasure& a = rigid.seams[i];
    const SeamCloudMeasure& b = stretched.seams[i];
    // The table of docs/cloud-animation.md.
    std::cout << "sensor skeleton, seam " << a.frame << ": surface " << a.surfaceMean
              << " (stretched " << b.surfaceMean << "), Chamfer " << a.truthMean << " (stretched "
              << b.truthMean << "), jump " << a.jump << " (stretched " << b.jump << ")\n";
    EXPECT_NEAR(b.surfaceMean, a.surfaceMean, 0.05 * a.surfaceMean) << "seam " << a.frame;
    EXPECT_NEAR(b.truthMean, a.truthMean, 0.05 * a.truthMean) << "seam " << a.frame;
    EXPECT_NEAR(b.jump, a.jump, 0.05 * a.jump) << "seam " << a.frame;
  }
  EXPECT_GE(smoothedSeams, 3);
}

TEST(WalkCloudsTest, AwayFromSeamsTheCapturedCloudIsShownUntouched) {
  const WalkCloudAnimation animation = animate({});
  const WalkScene& s = scene();
  int checked = 0;
  for (std::int64_t t = 0; t < animation.frameCount(); ++t) {
    const WalkFramePlan& plan = animation.plan(t);
    if (plan.seam >= 0) continue;
    WalkCloudFrame frame;
    animation.render(t, frame);
    ASSERT_EQ(frame.kind, WalkFrameKind::Captured);
    const SceneClip& clip = *s.clips[static_cast<std::size_t>(plan.clip)];
    const auto xs = clip.clouds.xs(plan.frame);
    ASSERT_EQ(frame.points.size(),
              xs.size() - static_cast<std::size_t>(clip.binding.droppedPoints(plan.frame)));
    ASSERT_EQ(frame.origins.size(), frame.points.size());
    for (std::size_t i = 0; i < frame.points.size(); i += 97) {
      // Each point names its place in the source cloud (for its colour there).
      EXPECT_EQ(frame.points[i].x(), xs[frame.origins[i]]);
    }
    EXPECT_EQ(frame.sources[0].clip, plan.clip);
    EXPECT_EQ(frame.sources[0].frame, plan.frame);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(WalkCloudsTest, ABlendedFrameTakesPointsFromBothSidesAndSaysWhichIsWhich) {
  const WalkCloudAnimation animation = animate({.blend = SeamBlend::Dissolve});
  int blended = 0;
  for (std::int64_t t = 0; t < animation.frameCount(); ++t) {
    WalkCloudFrame frame;
    animation.render(t, frame);
    if (frame.kind != WalkFrameKind::Blended) continue;
    ++blended;
    ASSERT_EQ(frame.origins.size(), frame.points.size());
    std::size_t other = 0;
    for (const std::uint32_t origin : frame.origins)
      other += (origin & WalkCloudFrame::kOtherSide) != 0 ? 1 : 0;
    const WalkFramePlan& plan = animation.plan(t);
    // The side after the seam contributes its share `after` of the points.
    const double share = static_cast<double>(other) / static_cast<double>(frame.points.size());
    const double expected = plan.ownSideAfter ? 1.0 - plan.after : plan.after;
    EXPECT_NEAR(share, expected, 0.08) << "walk frame " << t;
    EXPECT_EQ(frame.sources[1].clip, plan.otherClip);
    EXPECT_EQ(frame.sources[1].frame, plan.otherFrame);
  }
  EXPECT_GE(blended, 12);
}

TEST(WalkCloudsTest, AFrameWithoutAPersonIsHeldAndSaysWhichCaptureAndFrame) {
  const WalkScene& s = scene();
  const WalkCloudAnimation original = animate({});
  // The same clouds with the person missing from one frame the walk shows outside a seam.
  std::int64_t walkFrame = 6;
  while (original.plan(walkFrame).seam >= 0)
    ++walkFrame;
  const int clipIndex = original.plan(walkFrame).clip;
  const std::int64_t missing = original.plan(walkFrame).frame;
  const SceneClip& clip = *s.clips[static_cast<std::size_t>(clipIndex)];
  PersonCloudSequence clouds;
  for (std::int64_t f = 0; f < clip.clouds.frameCount(); ++f) {
    if (f == missing) {
      clouds.append({}, FrameSegmentation::NoPerson);
    } else {
      clouds.append(clip.clouds.points(f), clip.clouds.outcome(f));
    }
  }
  const CloudBinding binding = bindCloudSequence(clouds, clip.truth(), {}).value();
  std::vector<WalkCloudClip> clips = s.cloudClips();
  clips[static_cast<std::size_t>(clipIndex)].clouds = &clouds;
  clips[static_cast<std::size_t>(clipIndex)].binding = &binding;
  const WalkCloudAnimation animation =
      WalkCloudAnimation::create(s.walk, *s.stitched, clips, {}).value();
  WalkCloudFrame frame;
  animation.render(walkFrame, frame);
  EXPECT_EQ(frame.kind, WalkFrameKind::Held);
  EXPECT_NE(frame.note.find("capture 'clip" + std::to_string(clipIndex) + "', frame " +
                            std::to_string(missing)),
            std::string::npos)
      << frame.note;
  EXPECT_NE(frame.note.find("no person"), std::string::npos) << frame.note;
  WalkCloudFrame previous;
  animation.render(walkFrame - 1, previous);
  EXPECT_EQ(frame.points.size(), previous.points.size());
}

}  // namespace
}  // namespace segue
