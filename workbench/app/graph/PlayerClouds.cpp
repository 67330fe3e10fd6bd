#include "graph/PlayerClouds.h"

#include "capture/ReestimationJob.h"
#include "segue/analysis/ConnectionSmoothing.h"
#include "segue/analysis/TemporalSmoothing.h"
#include "segue/cloud/PersonSegmenter.h"
#include "segue/skinning/WalkCloudMetrics.h"
#include "segue/skinning/WalkClouds.h"
#include "segue/synth/SynthRecipe.h"

#include <cmath>
#include <limits>

namespace segue::app {

PlayerClouds loadPlayerClouds(const std::vector<std::shared_ptr<const Capture>>& captures,
                              const std::vector<std::shared_ptr<const SkeletonTrack>>& tracks,
                              const std::filesystem::path& recipe,
                              const ProgressReporter& progress) {
  PlayerClouds out;
  std::optional<SynthRecipe> synthRecipe;
  if (!recipe.empty()) {
    auto read = readSynthRecipe(recipe);
    if (read) synthRecipe = std::move(*read);  // else no truth: the clouds still play
  }
  auto clouds = segmentCaptures(captures, progress.stage(0.0, 0.8), out.status);
  if (!clouds) return out;
  out.clips.resize(captures.size());
  const CloudBindingOptions options;
  for (std::size_t c = 0; c < captures.size() && c < tracks.size(); ++c) {
    if (!(*clouds)[c] || !tracks[c] || tracks[c]->frameCount() != (*clouds)[c]->frameCount()) {
      continue;
    }
    auto smoothed = smoothTrackOverTime(*tracks[c], kDefaultPoseSmoothingFrames);
    if (!smoothed) {
      out.status = smoothed.status();
      return out;
    }
    auto poseTrack = std::make_shared<const SkeletonTrack>(std::move(*smoothed));
    const Capture& capture = *captures[c];
    const std::filesystem::path cacheFile =
        capture.sourcePath().empty()
            ? std::filesystem::path()
            : cloudBindingCachePath(capture.sourcePath(),
                                    cloudBindingKey(*(*clouds)[c], *poseTrack, options));
    const double from = 0.8 + 0.2 * static_cast<double>(c) / static_cast<double>(captures.size());
    const double to = 0.8 + 0.2 * static_cast<double>(c + 1) / static_cast<double>(captures.size());
    auto bound = loadOrBindCloudSequence(*(*clouds)[c], *poseTrack, options, cacheFile,
                                         progress.stage(from, to));
    if (!bound) {
      out.status = bound.status();
      out.status.within({.file = capture.name()});
      return out;
    }
    out.droppedPoints += bound->droppedPoints();
    out.clips[c] = {captures[c], (*clouds)[c], std::move(poseTrack),
                    std::make_shared<const CloudBinding>(std::move(*bound)), nullptr};
    if (synthRecipe && capture.track(TrackRole::GroundTruth) != nullptr) {
      for (const SynthSpec& spec : synthRecipe->captures) {
        if (spec.captureName() != capture.name()) continue;
        auto body = BodyModel::create(spec.body);
        if (body) out.clips[c].trueBody = std::make_shared<const BodyModel>(std::move(*body));
      }
    }
  }
  return out;
}

namespace {

// The smoothed pose near a seam from the two sides' tracks (see seamPose).
std::optional<std::vector<Eigen::Vector3f>> smoothedSeamPose(const SkeletonTrack* before,
                                                             const SkeletonTrack* after,
                                                             const PlayerSeam& seam,
                                                             std::int64_t framesAfterSeam,
                                                             int smoothFrames) {
  const int n = smoothFrames;
  if (n <= 0 || framesAfterSeam < -n || framesAfterSeam >= n) return std::nullopt;
  if (before == nullptr || after == nullptr || before->jointCount() != after->jointCount()) {
    return std::nullopt;
  }
  // The run the spline replaces and its two control frames a side, as a walk would stitch it.
  const std::int64_t firstBefore = seam.sourceFrame - n - 1;
  const std::int64_t lastAfter = seam.targetFrame + n + 2;
  if (firstBefore < 0 || lastAfter >= after->frameCount() ||
      seam.sourceFrame >= before->frameCount()) {
    return std::nullopt;
  }
  SkeletonTrack local("seam", TrackRole::Derived, before->jointSetPtr());
  local.reserve(2 * n + 4);
  double time = 0.0;
  const auto append = [&](const SkeletonTrack& track, std::int64_t frame) {
    local.appendFrame(time, track.positions(frame), track.states(frame), track.confidences(frame));
    time += 1.0 / 30.0;
  };
  for (std::int64_t f = firstBefore; f <= seam.sourceFrame; ++f)
    append(*before, f);
  for (std::int64_t f = seam.targetFrame + 1; f <= lastAfter; ++f)
    append(*after, f);
  const std::int64_t seamIndex = n + 1;  // the last frame before the seam
  const std::int64_t seams[] = {seamIndex};
  auto smoothed = smoothConnections(local, seams, {.replacedFrames = n});
  if (!smoothed || smoothed->empty() || smoothed->front().replacedEachSide < n) return std::nullopt;
  const auto pose = local.positions(seamIndex + 1 + framesAfterSeam);
  return std::vector<Eigen::Vector3f>(pose.begin(), pose.end());
}

const PlayerCloudClip* clipAt(const std::vector<PlayerCloudClip>& clips, int clip) {
  return clip >= 0 && clip < static_cast<int>(clips.size()) ? &clips[static_cast<std::size_t>(clip)]
                                                            : nullptr;
}

// The true pose at a seam's frame: the walk's smoothed true pose, or the true frame itself
// when smoothing is off or cannot be worked out.
std::optional<std::vector<Eigen::Vector3f>> trueSeamPose(const SkeletonTrack& before,
                                                         const SkeletonTrack& after,
                                                         const PlayerSeam& seam,
                                                         std::int64_t framesAfterSeam,
                                                         int smoothFrames) {
  if (auto smoothed = smoothedSeamPose(&before, &after, seam, framesAfterSeam, smoothFrames))
    return smoothed;
  const SkeletonTrack& side = framesAfterSeam < 0 ? before : after;
  const std::int64_t frame = framesAfterSeam < 0 ? seam.sourceFrame + 1 + framesAfterSeam
                                                 : seam.targetFrame + 1 + framesAfterSeam;
  if (frame < 0 || frame >= side.frameCount()) return std::nullopt;
  const auto pose = side.positions(frame);
  return std::vector<Eigen::Vector3f>(pose.begin(), pose.end());
}

}  // namespace

std::optional<std::vector<Eigen::Vector3f>> seamPose(const std::vector<PlayerCloudClip>& clips,
                                                     const PlayerSeam& seam,
                                                     std::int64_t framesAfterSeam,
                                                     int smoothFrames) {
  const PlayerCloudClip* before = clipAt(clips, seam.sourceClip);
  const PlayerCloudClip* after = clipAt(clips, seam.targetClip);
  if (before == nullptr || after == nullptr) return std::nullopt;
  return smoothedSeamPose(before->poseTrack.get(), after->poseTrack.get(), seam, framesAfterSeam,
                          smoothFrames);
}

bool frameCloud(const PlayerCloudClip& clip, std::int64_t frame,
                std::span<const Eigen::Vector3f> pose, std::vector<Eigen::Vector3f>& out,
                bool* posed) {
  out.clear();
  if (posed != nullptr) *posed = false;
  if (!clip.usable() || frame < 0 || frame >= clip.binding->frameCount() ||
      clip.binding->status(frame) != FrameBinding::Bound) {
    return false;
  }
  const auto xs = clip.clouds->xs(frame), ys = clip.clouds->ys(frame), zs = clip.clouds->zs(frame);
  const auto influences = clip.binding->influences(frame);
  if (pose.size() == static_cast<std::size_t>(clip.poseTrack->jointCount())) {
    std::vector<BoneMotion> motions;
    boneMotions(clip.poseTrack->jointSet(), clip.poseTrack->positions(frame), pose, motions);
    skinPoints(xs, ys, zs, influences, motions, SkinningMethod::DualQuaternion, out);
    if (posed != nullptr) *posed = true;
  } else {
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (!influences[i].dropped()) out.emplace_back(xs[i], ys[i], zs[i]);
    }
  }
  return !out.empty();
}

std::unique_ptr<render::WalkPointColours> cameraColoursOf(
    const std::vector<PlayerCloudClip>& clips) {
  std::vector<render::WalkExportClip> colourClips;
  for (const PlayerCloudClip& clip : clips)
    colourClips.push_back({{}, clip.capture.get(), clip.clouds.get()});
  return std::make_unique<render::WalkPointColours>(std::move(colourClips));
}

std::vector<render::Rgb> frameCameraColours(const std::vector<PlayerCloudClip>& clips,
                                            int clipIndex, std::int64_t frame,
                                            render::WalkPointColours& colours) {
  const PlayerCloudClip* clip = clipAt(clips, clipIndex);
  if (clip == nullptr || !clip->usable() || frame < 0 || frame >= clip->binding->frameCount())
    return {};
  const std::vector<render::Rgb>* image = colours.ofFrame(clipIndex, frame);
  const auto influences = clip->binding->influences(frame);
  std::vector<render::Rgb> kept;
  if (image == nullptr || image->size() != influences.size()) return kept;
  kept.reserve(influences.size());
  for (std::size_t i = 0; i < influences.size(); ++i) {
    if (!influences[i].dropped()) kept.push_back((*image)[i]);
  }
  return kept;
}

std::optional<SeamCloudJump> seamCloudJump(const std::vector<PlayerCloudClip>& clips,
                                           const PlayerSeam& seam, int smoothFrames) {
  const PlayerCloudClip* before = clipAt(clips, seam.sourceClip);
  const PlayerCloudClip* after = clipAt(clips, seam.targetClip);
  if (before == nullptr || after == nullptr) return std::nullopt;
  std::vector<Eigen::Vector3f> a, b;
  if (!frameCloud(*before, seam.sourceFrame, {}, a) ||
      !frameCloud(*after, seam.targetFrame + 1, {}, b)) {
    return std::nullopt;
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  SeamCloudJump jump{chamferDistance(a, b)->mean, kNaN, kNaN, kNaN};
  // The truth: both sides' bodies at the walk's smoothed true pose of the two frames.
  std::vector<BodyPrimitive> bodyBefore, bodyAfter;
  const SkeletonTrack* trueBefore =
      before->capture ? before->capture->track(TrackRole::GroundTruth) : nullptr;
  const SkeletonTrack* trueAfter =
      after->capture ? after->capture->track(TrackRole::GroundTruth) : nullptr;
  if (before->trueBody && after->trueBody && trueBefore != nullptr && trueAfter != nullptr) {
    const auto poseBefore = trueSeamPose(*trueBefore, *trueAfter, seam, -1, smoothFrames);
    const auto poseAfter = trueSeamPose(*trueBefore, *trueAfter, seam, 0, smoothFrames);
    if (poseBefore && poseAfter) {
      bodyPrimitives(*before->trueBody, *poseBefore, bodyBefore);
      bodyPrimitives(*after->trueBody, *poseAfter, bodyAfter);
      jump.truthCut =
          0.5 * (meanSurfaceDistance(a, bodyBefore) + meanSurfaceDistance(b, bodyAfter));
    }
  }
  const auto poseBefore = seamPose(clips, seam, -1, smoothFrames);
  const auto poseAfter = seamPose(clips, seam, 0, smoothFrames);
  if (poseBefore && poseAfter && frameCloud(*before, seam.sourceFrame, *poseBefore, a) &&
      frameCloud(*after, seam.targetFrame + 1, *poseAfter, b)) {
    jump.posed = chamferDistance(a, b)->mean;
    if (!bodyBefore.empty() && !bodyAfter.empty()) {
      jump.truthPosed =
          0.5 * (meanSurfaceDistance(a, bodyBefore) + meanSurfaceDistance(b, bodyAfter));
    }
  }
  return jump;
}

Result<std::shared_ptr<const WalkCloudAnimation>> walkCloudAnimation(
    const GraphWalk& walk, const MotionGraph& graph, const std::vector<PlayerCloudClip>& clips,
    const std::vector<std::string>& clipNames, int smoothFrames, bool warp,
    const std::filesystem::path& file) {
  std::vector<const SkeletonTrack*> tracks;
  std::vector<WalkCloudClip> cloudClips;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    tracks.push_back(clips[c].poseTrack.get());
    const std::string name = c < clipNames.size() ? clipNames[c] : std::to_string(c);
    cloudClips.push_back(
        {name, clips[c].clouds.get(), clips[c].binding.get(), clips[c].poseTrack.get()});
  }
  for (const WalkSegment& segment : walk.segments) {
    if (segment.clip < 0 || segment.clip >= static_cast<int>(clips.size()) ||
        !clips[static_cast<std::size_t>(segment.clip)].usable()) {
      const std::string name =
          segment.clip >= 0 && segment.clip < static_cast<int>(clipNames.size())
              ? clipNames[static_cast<std::size_t>(segment.clip)]
              : std::to_string(segment.clip);
      return Status(StatusCode::InvalidArgument,
                    "capture '" + name + "' has no person clouds (no depth or no sensor skeleton)",
                    Location{.file = file.string()});
    }
  }
  auto stitched = stitchGraphWalk(walk, graph, tracks,
                                  StitchOptions{.smoothing = {.replacedFrames = smoothFrames}});
  if (!stitched) return stitched.status();
  WalkCloudOptions options;
  options.warp = warp;
  options.blend =
      SeamBlend::None;  // as segue animate: blending costs accuracy (docs/cloud-animation.md)
  auto animation = WalkCloudAnimation::create(walk, *stitched, std::move(cloudClips), options);
  if (!animation) return animation.status();
  return std::make_shared<const WalkCloudAnimation>(std::move(*animation));
}

Result<render::WalkExportResult> writeWalkClouds(
    const GraphWalk& walk, const MotionGraph& graph, const std::vector<PlayerCloudClip>& clips,
    const std::vector<std::string>& clipNames, int smoothFrames, const std::filesystem::path& file,
    const std::filesystem::path& recipe, const ProgressReporter& progress) {
  auto animation = walkCloudAnimation(walk, graph, clips, clipNames, smoothFrames, true, file);
  if (!animation) return animation.status();
  auto naive = walkCloudAnimation(walk, graph, clips, clipNames, smoothFrames, false, file);
  if (!naive) return naive.status();
  std::vector<render::WalkExportClip> exportClips(clips.size());
  for (std::size_t c = 0; c < clips.size(); ++c) {
    exportClips[c] = {c < clipNames.size() ? clipNames[c] : std::to_string(c),
                      clips[c].capture.get(), clips[c].clouds.get()};
  }
  render::WalkTruth truth{.source = {}, .note = "no synthetic recipe beside the session"};
  if (!recipe.empty()) {
    auto read = readSynthRecipe(recipe);
    if (read) {
      truth = render::walkTruth(*read, exportClips, walk, graph,
                                StitchOptions{.smoothing = {.replacedFrames = smoothFrames}},
                                PersonSegmenterOptions{}.voxelLeafMetres, *animation);
    } else {
      truth.note = read.status().describe();
    }
  }
  render::WalkPointColours colours(exportClips);
  render::WalkExportSettings settings;
  settings.folder = file.parent_path().empty() ? "." : file.parent_path();
  settings.stem = file.stem().string();
  settings.report = settings.folder / (settings.stem + "_report.json");
  settings.about = {{"format", "segue-walk-animation"},
                    {"version", 1},
                    {"walk", walk.describe(graph)},
                    {"pose", true},
                    {"blend", toString((*animation)->options().blend)},
                    {"skinning", toString((*animation)->options().skinning)},
                    {"pose_smoothing_frames", kDefaultPoseSmoothingFrames},
                    {"smoothing_frames", smoothFrames}};
  return render::exportWalkAnimation(walk, **animation, **naive, colours, truth, settings,
                                     progress);
}

}  // namespace segue::app
