#pragma once
// The person's clouds the graph player shows (docs/cloud-animation.md): for every clip of the
// graph, its person clouds (from the segmentation cache the command line shares), the skeleton
// posing reads (the graph's track smoothed over time) and the clouds bound to it (cached too).
// Plain data, made on a worker; and the pose a frame near a seam is shown in, which the player
// works out as it plays.

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <filesystem>
#include <string>

#include "segue/analysis/GraphWalk.h"
#include "segue/analysis/MotionGraph.h"
#include "segue/capture/Capture.h"
#include "segue/skinning/CloudBinding.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue::app {

struct PlayerCloudClip {
  std::shared_ptr<const PersonCloudSequence> clouds;
  std::shared_ptr<const SkeletonTrack> poseTrack;
  std::shared_ptr<const CloudBinding> binding;
  bool usable() const { return clouds && poseTrack && binding; }
};

struct PlayerClouds {
  Status status;
  std::vector<PlayerCloudClip> clips;  // by clip of the graph; unusable where a clip has none
  std::int64_t droppedPoints = 0;
};

// `captures[k]` and `tracks[k]` are clip k's capture and the track the graph was built on.
PlayerClouds loadPlayerClouds(const std::vector<std::shared_ptr<const Capture>>& captures,
                              const std::vector<std::shared_ptr<const SkeletonTrack>>& tracks,
                              const ProgressReporter& progress);

// A clip's frame as a view shows it: its kept points (background dropped), posed onto `pose`
// when that holds a position for every joint of the clip's pose track (`posed` then says so).
// False when the frame has no bound cloud.
bool frameCloud(const PlayerCloudClip& clip, std::int64_t frame,
                std::span<const Eigen::Vector3f> pose, std::vector<Eigen::Vector3f>& out,
                bool* posed = nullptr);

// A seam the player is about to cross or has just crossed: after frame `sourceFrame` of
// `sourceClip` playback goes on at `targetFrame` + 1 of `targetClip`.
struct PlayerSeam {
  int sourceClip = 0;
  std::int64_t sourceFrame = 0;
  int targetClip = 0;
  std::int64_t targetFrame = 0;
};

// The smoothed pose (the walk's connection smoothing, `smoothFrames` a side) of the frame
// `framesAfterSeam` from the seam (-1: the last frame before it, 0: the first after it), from
// the pose tracks of `clips`; none when the frame is outside the smoothed run, smoothing is off,
// or a clip lacks the frames the spline needs.
std::optional<std::vector<Eigen::Vector3f>> seamPose(const std::vector<PlayerCloudClip>& clips,
                                                     const PlayerSeam& seam,
                                                     std::int64_t framesAfterSeam,
                                                     int smoothFrames);

// The clouds' jump across a seam: the mean nearest-neighbour distance (metres) between the last
// frame before it and the first after it, as cut and as posed onto the walk's smoothed pose
// (NaN where that pose cannot be worked out). None when a side has no bound cloud.
struct SeamCloudJump {
  double cut = 0.0;
  double posed = 0.0;
};
std::optional<SeamCloudJump> seamCloudJump(const std::vector<PlayerCloudClip>& clips,
                                           const PlayerSeam& seam, int smoothFrames);

// Writes `walk`'s person clouds, posed at its seams as `segue animate` does, a binary PLY per
// frame: <stem>_NNNNNN.ply beside `file`. `clipNames` name the graph's clips in messages.
Status writeWalkClouds(const GraphWalk& walk, const MotionGraph& graph,
                       const std::vector<PlayerCloudClip>& clips,
                       const std::vector<std::string>& clipNames, int smoothFrames,
                       const std::filesystem::path& file, const ProgressReporter& progress);

}  // namespace segue::app
