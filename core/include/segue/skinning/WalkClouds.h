#pragma once
// The captured person played along a motion-graph walk (the motion-graph paper's shape
// interpolation, §3.3; docs/cloud-animation.md). Frame t of a walk shows the cloud of its source
// frame. Within the smoothed frames around a seam, the clouds of both sides (the clip before the
// seam, continued past its exit, and the clip after it, taken from before its entry) are posed
// by their bindings onto the walk's smoothed skeleton, and the two are blended over the seam.
// Away from seams the captured cloud is shown untouched.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "segue/analysis/GraphWalk.h"
#include "segue/skinning/CloudBinding.h"
#include "segue/util/Status.h"

namespace segue {

// Posing reads skeletons smoothed over time by a Gaussian of this sigma, in frames
// (smoothTrackOverTime): the sensor's frame-to-frame jitter, carried from a frame's skeleton
// into its posed flesh, would otherwise be larger than the seam it smooths
// (docs/cloud-animation.md, section 5).
inline constexpr double kDefaultPoseSmoothingFrames = 1.5;

// How the two sides of a seam are blended, once both are posed onto the smoothed skeleton.
enum class SeamBlend : std::uint8_t {
  None,      // each frame shows its own side only
  Dissolve,  // a share of each side's points: (1 - a) of the side before, a of the side after
  Morph,     // the same shares, every point moved the share of the way to its nearest point of
             // the other side: the surfaces meet instead of overlapping
};
const char* toString(SeamBlend blend);
std::optional<SeamBlend> seamBlendFromString(std::string_view text);  // none, dissolve, morph

struct WalkCloudOptions {
  // false: the naive cut (every frame its captured cloud, no posing, no blend), the baseline.
  bool warp = true;
  SeamBlend blend = SeamBlend::Dissolve;  // chosen by measurement (docs/cloud-animation.md)
  SkinningMethod skinning = SkinningMethod::DualQuaternion;
  // Limb bones stretch along their axis to the smoothed skeleton's bone lengths (boneMotions),
  // instead of moving rigidly with both ends off by half the change. Off: it did not improve the
  // truth measures (docs/cloud-animation.md, section 5).
  bool stretchBones = false;
};

// One clip of the graph: its person clouds, their binding and the skeleton they were bound to
// (the track the walk was stitched from).
struct WalkCloudClip {
  std::string name;
  const PersonCloudSequence* clouds = nullptr;
  const CloudBinding* binding = nullptr;
  const SkeletonTrack* skeleton = nullptr;
};

// What walk frame t is made of.
struct WalkFramePlan {
  int clip = 0;                  // its own side: the segment the frame belongs to
  std::int64_t frame = 0;        // its frame of that clip
  int seam = -1;                 // the seam whose smoothed frames it lies in, -1 outside
  int otherClip = -1;            // the other side of that seam, -1 when that clip has no frame
  std::int64_t otherFrame = -1;  // there (past the clip's end or before its start)
  float after = 0.0F;         // share of the side after the seam, (0, 1) inside a seam, 0 outside
  bool ownSideAfter = false;  // whether its own side is the one after the seam
};

enum class WalkFrameKind : std::uint8_t {
  Captured,  // the source frame's cloud, untouched
  Posed,     // posed onto the smoothed skeleton (one side)
  Blended,   // both sides posed and blended
  Held,      // its source cannot be shown: the last shown frame is held (note says why)
  Empty,     // nothing earlier to hold either
};
const char* toString(WalkFrameKind kind);

struct WalkCloudFrame {
  std::vector<Eigen::Vector3f> points;
  // Where each point came from, so that it can keep its source's colour: its index in the
  // cloud of sources[0] (its own side), or, with kOtherSide set, of sources[1].
  std::vector<std::uint32_t> origins;
  static constexpr std::uint32_t kOtherSide = 0x80000000U;
  struct Source {
    int clip = -1;
    std::int64_t frame = -1;
  };
  std::array<Source, 2> sources{};
  WalkFrameKind kind = WalkFrameKind::Captured;
  std::string note;  // for Held and Empty: which capture and frame, and why
};

class WalkCloudAnimation {
 public:
  // `stitched` is the walk stitched from the clips' skeleton tracks (stitchGraphWalk); its
  // smoothed track is what seams are posed onto. Every clip of the walk needs clouds, binding and
  // skeleton of matching frame counts.
  static Result<WalkCloudAnimation> create(const GraphWalk& walk, const StitchedWalk& stitched,
                                           std::vector<WalkCloudClip> clips,
                                           const WalkCloudOptions& options);

  std::int64_t frameCount() const { return static_cast<std::int64_t>(plans_.size()); }
  const WalkFramePlan& plan(std::int64_t frame) const {
    return plans_[static_cast<std::size_t>(frame)];
  }
  const std::vector<StitchedSeam>& seams() const { return seams_; }
  const WalkCloudClip& clip(int index) const { return clips_[static_cast<std::size_t>(index)]; }
  const WalkCloudOptions& options() const { return options_; }
  // Whether frame t's own source can be shown (bound, with points).
  bool canShow(std::int64_t frame) const;

  // The cloud walk frame `frame` shows. Thread-safe.
  void render(std::int64_t frame, WalkCloudFrame& out) const;

 private:
  // One side's cloud posed onto the walk's smoothed skeleton at `walkFrame`, appended to `out`,
  // and the index of each point in its cloud to `origins`.
  void pose(int clip, std::int64_t clipFrame, std::int64_t walkFrame,
            std::vector<Eigen::Vector3f>& out, std::vector<std::uint32_t>& origins) const;
  bool sideUsable(int clip, std::int64_t clipFrame) const;
  std::string whyNot(int clip, std::int64_t clipFrame) const;

  std::vector<WalkCloudClip> clips_;
  std::vector<WalkFramePlan> plans_;
  std::vector<StitchedSeam> seams_;
  std::vector<Eigen::Vector3f> target_;  // the smoothed walk's joints, frame-major
  int jointCount_ = 0;
  WalkCloudOptions options_;
};

}  // namespace segue
