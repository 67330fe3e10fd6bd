#pragma once
// Clips: skeleton tracks solved onto one fixed-bone-length Rig, sampled at any time, and the
// library of clips an Animator plays. Immutable once built; share as shared_ptr<const ...>.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/capture/SkeletonTrack.h"
#include "segue/skeleton/Rig.h"
#include "segue/util/Status.h"

namespace segue {

// What a clip does past its end (Unity's WrapMode): Once stops it (its weight drops to zero),
// Loop starts it again, Clamp holds the last frame.
enum class WrapMode : std::uint8_t { Once, Loop, Clamp };
const char* toString(WrapMode mode);
std::optional<WrapMode> wrapModeFromString(std::string_view text);

// One animation: frames at a fixed rate, each a LocalPose on the library's rig. Frame f is at
// clip time f / fps; the clip's length is the time of its last frame, (frames - 1) / fps.
class Clip {
 public:
  // Solves every frame of `positions` (frame-major, rig joint order) onto the rig. A clip needs
  // at least two frames (a positive length).
  static Result<Clip> fromPositions(std::string name, std::shared_ptr<const Rig> rig, double fps,
                                    std::vector<Eigen::Vector3f> positions,
                                    WrapMode wrap = WrapMode::Clamp);
  static Result<Clip> fromPoses(std::string name, std::shared_ptr<const Rig> rig, double fps,
                                std::span<const LocalPose> poses, WrapMode wrap = WrapMode::Clamp);

  const std::string& name() const { return name_; }
  const Rig& rig() const { return *rig_; }
  const std::shared_ptr<const Rig>& rigPtr() const { return rig_; }
  double fps() const { return fps_; }
  std::int64_t frameCount() const { return frames_; }
  double length() const { return static_cast<double>(frames_ - 1) / fps_; }
  WrapMode wrapMode() const { return wrap_; }
  int jointCount() const { return joints_; }

  const Eigen::Vector3f& rootTranslation(std::int64_t frame) const {
    return roots_[static_cast<std::size_t>(frame)];
  }
  // Consecutive frames lie in the same quaternion hemisphere, so sampling may lerp.
  std::span<const Eigen::Quaternionf> rotations(std::int64_t frame) const {
    return {rotations_.data() + static_cast<std::size_t>(frame) * static_cast<std::size_t>(joints_),
            static_cast<std::size_t>(joints_)};
  }
  // The positions the clip was made from (gaps filled), the "real capture" frames: not
  // necessarily of the rig's bone lengths. Empty for clips made from poses.
  std::span<const Eigen::Vector3f> sourcePositions(std::int64_t frame) const;
  bool hasSourcePositions() const { return !sourcePositions_.empty(); }

  // Clip time after the wrap mode: Loop wraps into [0, length), Once and Clamp clamp to
  // [0, length]. Negative times clamp to 0.
  double wrapTime(double time) const;
  // The pose at clip time `time` (wrapped first), interpolating between neighbouring frames
  // (rotations by normalised lerp, root linearly). No allocation when `out` has the size.
  void sample(double time, LocalPose& out) const;
  // The same without the wrap mode: `clipTime` is clamped to [0, length].
  void sampleClamped(double clipTime, LocalPose& out) const;

 private:
  Clip() = default;
  std::string name_;
  std::shared_ptr<const Rig> rig_;
  double fps_ = 30.0;
  std::int64_t frames_ = 0;
  int joints_ = 0;
  WrapMode wrap_ = WrapMode::Clamp;
  std::vector<Eigen::Vector3f> roots_;
  std::vector<Eigen::Quaternionf> rotations_;
  std::vector<Eigen::Vector3f> sourcePositions_;
};

// Where a clip of a library comes from.
struct ClipSource {
  std::string name;                      // the clip's name in the library (unique)
  const SkeletonTrack* track = nullptr;  // positions; any joint set mappable onto the library's
  double fps = 30.0;                     // frame rate the clip is resampled to
  WrapMode wrap = WrapMode::Clamp;
  std::int64_t firstFrame = 0;  // inclusive range of track frames; lastFrame < 0: to the end
  std::int64_t lastFrame = -1;
};

struct ClipLibraryOptions {
  // Joint set of the library; null: the first source's. Other sources are mapped onto it by
  // anatomical landmark and refused when a joint has no counterpart.
  std::shared_ptr<const JointSet> jointSet;
  // Rig to use; null: estimated from all sources together (tracked samples only).
  std::shared_ptr<const Rig> rig;
};

// Clips that share one rig, so their local rotations can be blended.
class ClipLibrary {
 public:
  static Result<ClipLibrary> build(std::span<const ClipSource> sources,
                                   const ClipLibraryOptions& options = {});
  // Clips must all use `rig` and have distinct names.
  static Result<ClipLibrary> fromClips(std::shared_ptr<const Rig> rig,
                                       std::vector<std::shared_ptr<const Clip>> clips);

  const Rig& rig() const { return *rig_; }
  const std::shared_ptr<const Rig>& rigPtr() const { return rig_; }
  int size() const { return static_cast<int>(clips_.size()); }
  const Clip& clip(int index) const { return *clips_[static_cast<std::size_t>(index)]; }
  const std::shared_ptr<const Clip>& clipPtr(int index) const {
    return clips_[static_cast<std::size_t>(index)];
  }
  std::optional<int> find(std::string_view name) const;
  // "ready, greeting, hurray" for messages.
  std::string names() const;

 private:
  std::shared_ptr<const Rig> rig_;
  std::vector<std::shared_ptr<const Clip>> clips_;
};

// The positions of `track` frames [first, last] resampled to `fps` from its timestamps, mapped
// onto `target` joint order, with untracked samples filled by linear interpolation in time
// (held at the ends). `usable` receives each sample's TrackingState as a number (0 where it
// was filled in, 1 inferred, 2 tracked: Rig::estimate's usable mask). Fails when a joint of
// `target` has no counterpart in the track or the range is empty.
Status resampleTrack(const SkeletonTrack& track, const JointSet& target, double fps,
                     std::int64_t first, std::int64_t last, std::vector<Eigen::Vector3f>& positions,
                     std::vector<std::uint8_t>& usable);

// A positional track as poses of a rig at `fps`: `rig` when given (its joint order is used),
// otherwise one estimated from the track (tracked samples set the bone lengths, inferred ones
// only where a bone has too few). What the BVH and glTF writers export.
struct TrackPoses {
  Rig rig;
  std::vector<LocalPose> poses;
};
Result<TrackPoses> solveTrackPoses(const SkeletonTrack& track, double fps,
                                   const Rig* rig = nullptr);

}  // namespace segue
