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
#include "segue/render/WalkAnimationExport.h"
#include "segue/skinning/CloudBinding.h"
#include "segue/synth/BodyModel.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue::app {

struct PlayerCloudClip {
  std::shared_ptr<const Capture> capture;  // for its camera colours and its truth
  std::shared_ptr<const PersonCloudSequence> clouds;
  std::shared_ptr<const SkeletonTrack> poseTrack;
  std::shared_ptr<const CloudBinding> binding;
  // Synthetic captures whose recipe is known: the body the recipe made, for truth errors
  // against the capture's ground-truth track; null otherwise.
  std::shared_ptr<const BodyModel> trueBody;
  bool usable() const { return clouds && poseTrack && binding; }
};

struct PlayerClouds {
  Status status;
  std::vector<PlayerCloudClip> clips;  // by clip of the graph; unusable where a clip has none
  std::int64_t droppedPoints = 0;
};

// `captures[k]` and `tracks[k]` are clip k's capture and the track the graph was built on;
// `recipe` is the synthetic recipe that made the captures (empty: none), for their true bodies.
PlayerClouds loadPlayerClouds(const std::vector<std::shared_ptr<const Capture>>& captures,
                              const std::vector<std::shared_ptr<const SkeletonTrack>>& tracks,
                              const std::filesystem::path& recipe,
                              const ProgressReporter& progress);

// A clip's frame as a view shows it: its kept points (background dropped), posed onto `pose`
// when that holds a position for every joint of the clip's pose track (`posed` then says so).
// False when the frame has no bound cloud.
bool frameCloud(const PlayerCloudClip& clip, std::int64_t frame,
                std::span<const Eigen::Vector3f> pose, std::vector<Eigen::Vector3f>& out,
                bool* posed = nullptr);

// The camera's colour of every point frameCloud keeps of `frame` of clip `clipIndex` (`colours`
// made over the same clips), when its capture has colour registered to its depth; else empty.
std::vector<render::Rgb> frameCameraColours(const std::vector<PlayerCloudClip>& clips,
                                            int clipIndex, std::int64_t frame,
                                            render::WalkPointColours& colours);
// Colour lookups over `clips` (kept by the caller beside them).
std::unique_ptr<render::WalkPointColours> cameraColoursOf(
    const std::vector<PlayerCloudClip>& clips);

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
// (NaN where that pose cannot be worked out). With both sides' true bodies, also the mean
// distance of those two frames' points from the true body's surface at the walk's smoothed
// true pose (NaN without truth). None when a side has no bound cloud.
struct SeamCloudJump {
  double cut = 0.0;
  double posed = 0.0;
  double truthCut = 0.0;
  double truthPosed = 0.0;
};
std::optional<SeamCloudJump> seamCloudJump(const std::vector<PlayerCloudClip>& clips,
                                           const PlayerSeam& seam, int smoothFrames);

// `walk`'s cloud animation, posed at its seams onto the walk stitched from the clips' pose tracks
// as `segue animate` does (`warp` false: the naive cut). `clipNames` name the graph's clips in
// messages, `file` the place they are about.
Result<std::shared_ptr<const WalkCloudAnimation>> walkCloudAnimation(
    const GraphWalk& walk, const MotionGraph& graph, const std::vector<PlayerCloudClip>& clips,
    const std::vector<std::string>& clipNames, int smoothFrames, bool warp,
    const std::filesystem::path& file);

// Writes `walk`'s person clouds as `segue animate` does: a binary PLY per frame
// (<stem>_NNNNNN.ply beside `file`, in the camera's colours where a capture's colour is
// registered) and <stem>_report.json, the seam jumps against the naive cut and, when `recipe`
// (a synthetic recipe; empty: none) made the captures, the distance from the true body.
Result<render::WalkExportResult> writeWalkClouds(
    const GraphWalk& walk, const MotionGraph& graph, const std::vector<PlayerCloudClip>& clips,
    const std::vector<std::string>& clipNames, int smoothFrames, const std::filesystem::path& file,
    const std::filesystem::path& recipe, const ProgressReporter& progress);

}  // namespace segue::app
