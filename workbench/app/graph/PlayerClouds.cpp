#include "graph/PlayerClouds.h"

#include "capture/ReestimationJob.h"
#include "segue/analysis/ConnectionSmoothing.h"
#include "segue/analysis/TemporalSmoothing.h"
#include "segue/cloud/PointCloudFile.h"
#include "segue/skinning/WalkCloudMetrics.h"
#include "segue/skinning/WalkClouds.h"

#include <cmath>
#include <limits>

namespace segue::app {

PlayerClouds loadPlayerClouds(const std::vector<std::shared_ptr<const Capture>>& captures,
                              const std::vector<std::shared_ptr<const SkeletonTrack>>& tracks,
                              const ProgressReporter& progress) {
  PlayerClouds out;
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
    out.clips[c] = {(*clouds)[c], std::move(poseTrack),
                    std::make_shared<const CloudBinding>(std::move(*bound))};
  }
  return out;
}

std::optional<std::vector<Eigen::Vector3f>> seamPose(const std::vector<PlayerCloudClip>& clips,
                                                     const PlayerSeam& seam,
                                                     std::int64_t framesAfterSeam,
                                                     int smoothFrames) {
  const int n = smoothFrames;
  if (n <= 0 || framesAfterSeam < -n || framesAfterSeam >= n) return std::nullopt;
  const auto clipOf = [&](int clip) -> const SkeletonTrack* {
    if (clip < 0 || clip >= static_cast<int>(clips.size())) return nullptr;
    return clips[static_cast<std::size_t>(clip)].poseTrack.get();
  };
  const SkeletonTrack* before = clipOf(seam.sourceClip);
  const SkeletonTrack* after = clipOf(seam.targetClip);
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

std::optional<SeamCloudJump> seamCloudJump(const std::vector<PlayerCloudClip>& clips,
                                           const PlayerSeam& seam, int smoothFrames) {
  const auto clipAt = [&](int clip) -> const PlayerCloudClip* {
    return clip >= 0 && clip < static_cast<int>(clips.size())
               ? &clips[static_cast<std::size_t>(clip)]
               : nullptr;
  };
  const PlayerCloudClip* before = clipAt(seam.sourceClip);
  const PlayerCloudClip* after = clipAt(seam.targetClip);
  if (before == nullptr || after == nullptr) return std::nullopt;
  std::vector<Eigen::Vector3f> a, b;
  if (!frameCloud(*before, seam.sourceFrame, {}, a) ||
      !frameCloud(*after, seam.targetFrame + 1, {}, b)) {
    return std::nullopt;
  }
  SeamCloudJump jump;
  jump.cut = chamferDistance(a, b)->mean;
  jump.posed = std::numeric_limits<double>::quiet_NaN();
  const auto poseBefore = seamPose(clips, seam, -1, smoothFrames);
  const auto poseAfter = seamPose(clips, seam, 0, smoothFrames);
  if (poseBefore && poseAfter && frameCloud(*before, seam.sourceFrame, *poseBefore, a) &&
      frameCloud(*after, seam.targetFrame + 1, *poseAfter, b)) {
    jump.posed = chamferDistance(a, b)->mean;
  }
  return jump;
}

Status writeWalkClouds(const GraphWalk& walk, const MotionGraph& graph,
                       const std::vector<PlayerCloudClip>& clips,
                       const std::vector<std::string>& clipNames, int smoothFrames,
                       const std::filesystem::path& file, const ProgressReporter& progress) {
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
  auto animation = WalkCloudAnimation::create(walk, *stitched, std::move(cloudClips), {});
  if (!animation) return animation.status();
  const std::filesystem::path folder = file.parent_path().empty() ? "." : file.parent_path();
  const std::string stem = file.stem().string();
  WalkCloudFrame frame;
  for (std::int64_t t = 0; t < animation->frameCount(); ++t) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "export cancelled");
    animation->render(t, frame);
    char suffix[32];
    std::snprintf(suffix, sizeof(suffix), "_%06lld.ply", static_cast<long long>(t));
    const std::filesystem::path out = folder / (stem + suffix);
    if (frame.points.empty()) {
      return Status(StatusCode::InvalidArgument, "nothing to show: " + frame.note,
                    Location{.file = out.string(), .frame = t});
    }
    SEGUE_RETURN_IF_ERROR(writePointCloudFile(out, frame.points));
    progress.report(static_cast<double>(t + 1) / static_cast<double>(animation->frameCount()),
                    "writing the walk's clouds");
  }
  return Status::ok();
}

}  // namespace segue::app
