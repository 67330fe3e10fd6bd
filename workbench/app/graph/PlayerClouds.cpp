#include "graph/PlayerClouds.h"

#include "capture/ReestimationJob.h"
#include "segue/analysis/ConnectionSmoothing.h"
#include "segue/analysis/TemporalSmoothing.h"
#include "segue/skinning/WalkClouds.h"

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

}  // namespace segue::app
