// Walks of a synthetic capture's person clouds through its motion graph, against the true body
// surface at the walk's smoothed pose: posing and blending beat the naive cut, a seam's jump
// falls inside the clip's own frame-to-frame motion, stretching bones to the skeleton's lengths
// changes little, and the measures, rendered frame by frame, equal their definitions.

#include <gtest/gtest.h>

#include <algorithm>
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

// The scene's clips with the person missing from one frame the walk shows outside a seam.
struct PersonMissing {
  int clip = 0;
  std::int64_t clipFrame = 0, walkFrame = 0;
  PersonCloudSequence clouds;
  CloudBinding binding;
  std::vector<WalkCloudClip> clips;
};

std::unique_ptr<PersonMissing> withPersonMissing() {
  const WalkScene& s = scene();
  const WalkCloudAnimation original = animate({});
  auto out = std::make_unique<PersonMissing>();
  out->walkFrame = 6;
  while (original.plan(out->walkFrame).seam >= 0)
    ++out->walkFrame;
  out->clip = original.plan(out->walkFrame).clip;
  out->clipFrame = original.plan(out->walkFrame).frame;
  const SceneClip& clip = *s.clips[static_cast<std::size_t>(out->clip)];
  for (std::int64_t f = 0; f < clip.clouds.frameCount(); ++f) {
    if (f == out->clipFrame) {
      out->clouds.append({}, FrameSegmentation::NoPerson);
    } else {
      out->clouds.append(clip.clouds.points(f), clip.clouds.outcome(f));
    }
  }
  out->binding = bindCloudSequence(out->clouds, clip.truth(), {}).value();
  out->clips = s.cloudClips();
  out->clips[static_cast<std::size_t>(out->clip)].clouds = &out->clouds;
  out->clips[static_cast<std::size_t>(out->clip)].binding = &out->binding;
  return out;
}

TEST(WalkCloudsTest, AFrameWithoutAPersonIsHeldAndSaysWhichCaptureAndFrame) {
  const WalkScene& s = scene();
  const auto missing = withPersonMissing();
  const WalkCloudAnimation animation =
      WalkCloudAnimation::create(s.walk, *s.stitched, missing->clips, {}).value();
  WalkCloudFrame frame;
  animation.render(missing->walkFrame, frame);
  EXPECT_EQ(frame.kind, WalkFrameKind::Held);
  EXPECT_NE(frame.note.find("capture 'clip" + std::to_string(missing->clip) + "', frame " +
                            std::to_string(missing->clipFrame)),
            std::string::npos)
      << frame.note;
  EXPECT_NE(frame.note.find("no person"), std::string::npos) << frame.note;
  WalkCloudFrame previous;
  animation.render(missing->walkFrame - 1, previous);
  EXPECT_EQ(frame.points.size(), previous.points.size());
}

double percentileOf(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
}

// The measures by their definitions (WalkCloudMetrics.h), from every frame of the walk rendered
// up front: what measureWalkClouds computed before it rendered frames where it measures them.
WalkCloudMeasures measuresByDefinition(const WalkCloudAnimation& animation,
                                       const TruthSource& truth,
                                       const WalkCloudMeasureOptions& options) {
  const std::int64_t frames = animation.frameCount();
  std::vector<WalkCloudFrame> shown(static_cast<std::size_t>(frames));
  for (std::int64_t t = 0; t < frames; ++t)
    animation.render(t, shown[static_cast<std::size_t>(t)]);
  const auto points = [&](std::int64_t t) -> const std::vector<Eigen::Vector3f>& {
    return shown[static_cast<std::size_t>(t)].points;
  };
  const auto jump = [&](std::int64_t t) {
    auto d = chamferDistance(points(t), points(t + 1));
    return d ? d->mean : std::nan("");
  };
  struct Pooled {
    double chamfer = std::nan(""), worst = std::nan(""), surface = std::nan("");
    int frames = 0;
  };
  const auto againstTruth = [&](const std::vector<std::int64_t>& ts) {
    double chamfer = 0.0, worst = 0.0, surface = 0.0;
    Pooled out;
    for (const std::int64_t t : ts) {
      const TruthAt at = truth(t).value();
      auto d = chamferDistance(points(t), at.cloud);
      if (!d) continue;
      chamfer += d->mean;
      worst = std::max(worst, d->p95);
      surface += meanSurfaceDistance(points(t), at.body);
      ++out.frames;
    }
    if (out.frames > 0) {
      out.chamfer = chamfer / out.frames;
      out.worst = worst;
      out.surface = surface / out.frames;
    }
    return out;
  };
  WalkCloudMeasures out;
  std::vector<char> inSeam(static_cast<std::size_t>(frames), 0), needed(inSeam);
  std::vector<std::pair<std::int64_t, std::int64_t>> runs;
  for (const StitchedSeam& seam : animation.seams()) {
    const int n = std::max(seam.replacedEachSide, 1);
    runs.emplace_back(std::max<std::int64_t>(seam.frame - n + 1, 0),
                      std::min<std::int64_t>(seam.frame + n, frames - 1));
    for (std::int64_t t = std::max<std::int64_t>(runs.back().first - 1, 0);
         t <= std::min(runs.back().second + 1, frames - 1); ++t)
      inSeam[static_cast<std::size_t>(t)] = needed[static_cast<std::size_t>(t)] = 1;
  }
  for (std::int64_t t = 0; t + 1 < frames; t += options.withinClipStride) {
    const WalkFramePlan& a = animation.plan(t);
    const WalkFramePlan& b = animation.plan(t + 1);
    if (inSeam[static_cast<std::size_t>(t)] || inSeam[static_cast<std::size_t>(t) + 1]) continue;
    if (a.clip != b.clip || b.frame != a.frame + 1) continue;
    needed[static_cast<std::size_t>(t)] = needed[static_cast<std::size_t>(t) + 1] = 1;
    const double d = jump(t);
    if (!std::isnan(d)) out.withinClipJumps.push_back(d);
  }
  out.withinClipMedian = percentileOf(out.withinClipJumps, 0.5);
  out.withinClipP95 = percentileOf(out.withinClipJumps, 0.95);
  for (std::size_t s = 0; s < runs.size(); ++s) {
    SeamCloudMeasure m;
    m.seam = static_cast<int>(s);
    m.frame = animation.seams()[s].frame;
    m.jumpAtSeam = m.frame + 1 < frames ? jump(m.frame) : std::nan("");
    for (std::int64_t t = std::max<std::int64_t>(runs[s].first - 1, 0);
         t <= std::min(runs[s].second, frames - 2); ++t) {
      if (!std::isnan(jump(t))) m.jump = std::max(m.jump, jump(t));
    }
    std::vector<std::int64_t> run;
    for (std::int64_t t = runs[s].first; t <= runs[s].second; ++t)
      run.push_back(t);
    const Pooled pooled = againstTruth(run);
    m.truthMean = pooled.chamfer;
    m.truthP95 = pooled.worst;
    m.surfaceMean = pooled.surface;
    m.framesMeasured = pooled.frames;
    out.seams.push_back(m);
  }
  std::vector<std::int64_t> outside, captured;
  for (std::int64_t t = 0; t < frames; ++t) {
    if (!inSeam[static_cast<std::size_t>(t)]) outside.push_back(t);
  }
  const std::size_t want =
      std::min(outside.size(), static_cast<std::size_t>(options.capturedTruthFrames));
  for (std::size_t i = 0; i < want; ++i) {
    captured.push_back(outside[i * outside.size() / want]);
    needed[static_cast<std::size_t>(captured.back())] = 1;
  }
  const Pooled pooled = againstTruth(captured);
  out.capturedTruthMean = pooled.chamfer;
  out.capturedSurfaceMean = pooled.surface;
  for (std::int64_t t = 0; t < frames; ++t) {
    const WalkFrameKind kind = shown[static_cast<std::size_t>(t)].kind;
    if (needed[static_cast<std::size_t>(t)] &&
        (kind == WalkFrameKind::Held || kind == WalkFrameKind::Empty))
      ++out.heldFrames;
  }
  return out;
}

// Equal, NaN included: the same frames measured the same way give the same bits.
void expectSame(double measured, double defined, const std::string& what) {
  if (std::isnan(defined)) {
    EXPECT_TRUE(std::isnan(measured)) << what;
  } else {
    EXPECT_EQ(measured, defined) << what;
  }
}

TEST(WalkCloudsTest, MeasuresRenderedFrameByFrameEqualTheirDefinitions) {
  const WalkScene& s = scene();
  // Blended seams and a held frame, measured against the truth.
  const auto missing = withPersonMissing();
  const WalkCloudAnimation animation =
      WalkCloudAnimation::create(s.walk, *s.stitched, missing->clips, {.blend = SeamBlend::Morph})
          .value();
  const SyntheticBodyClouds body(s.clips.front()->made.scene->body(),
                                 *s.clips.front()->made.capture.intrinsics(), 0.02);
  const TruthSource truth = [&](std::int64_t t) {
    return body.truthAt(s.stitched->smoothed.positions(t));
  };
  const WalkCloudMeasureOptions options{.withinClipStride = 3, .capturedTruthFrames = 8};
  std::vector<double> reported;
  const ProgressReporter progress(
      [&](double fraction, std::string_view) { reported.push_back(fraction); }, {});
  const WalkCloudMeasures measured = measureWalkClouds(animation, truth, options, progress).value();
  const WalkCloudMeasures defined = measuresByDefinition(animation, truth, options);
  EXPECT_EQ(measured.heldFrames, 1);
  EXPECT_EQ(measured.heldFrames, defined.heldFrames);
  EXPECT_EQ(measured.withinClipJumps, defined.withinClipJumps);
  expectSame(measured.withinClipMedian, defined.withinClipMedian, "within-clip median");
  expectSame(measured.withinClipP95, defined.withinClipP95, "within-clip p95");
  expectSame(measured.capturedTruthMean, defined.capturedTruthMean, "captured Chamfer");
  expectSame(measured.capturedSurfaceMean, defined.capturedSurfaceMean, "captured surface");
  ASSERT_EQ(measured.seams.size(), defined.seams.size());
  for (std::size_t i = 0; i < defined.seams.size(); ++i) {
    const SeamCloudMeasure& m = measured.seams[i];
    const SeamCloudMeasure& d = defined.seams[i];
    const std::string seam = "seam " + std::to_string(i) + ": ";
    EXPECT_EQ(m.frame, d.frame);
    EXPECT_EQ(m.framesMeasured, d.framesMeasured) << seam;
    expectSame(m.jump, d.jump, seam + "jump");
    expectSame(m.jumpAtSeam, d.jumpAtSeam, seam + "jump at the seam");
    expectSame(m.truthMean, d.truthMean, seam + "Chamfer");
    expectSame(m.truthP95, d.truthP95, seam + "Chamfer p95");
    expectSame(m.surfaceMean, d.surfaceMean, seam + "surface");
  }
  // Progress rises in order to the end.
  ASSERT_GE(reported.size(), 5U);
  EXPECT_TRUE(std::is_sorted(reported.begin(), reported.end()));
  EXPECT_EQ(reported.back(), 1.0);
}

TEST(WalkCloudsTest, MeasuringStopsWhenCancelled) {
  const WalkCloudAnimation animation = animate({});
  const CancellationToken token;
  int reports = 0;
  const ProgressReporter progress(
      [&](double, std::string_view) {
        if (++reports == 2) token.cancel();
      },
      token);
  const auto measured = measureWalkClouds(animation, {}, {}, progress);
  ASSERT_FALSE(measured);
  EXPECT_EQ(measured.status().code(), StatusCode::Cancelled);
}

}  // namespace
}  // namespace segue
