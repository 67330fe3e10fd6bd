#pragma once
// The person's captured points bound to their skeleton, so that a frame's cloud can be posed by
// another skeleton (docs/cloud-animation.md): every point takes up to four bones with weights
// that fall off smoothly with the distance to each bone, so that the flesh around an elbow or a
// shoulder bends with both bones instead of tearing. A pose change moves each bone rigidly,
// optionally stretched along its axis (bone motions below); linear blend or dual-quaternion
// skinning mixes the bones' motions.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/capture/SkeletonTrack.h"
#include "segue/cloud/PersonCloudSequence.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

inline constexpr std::uint32_t kCloudBindingFileVersion = 1;
inline constexpr int kMaxBoneInfluences = 4;

enum class SkinningMethod : std::uint8_t {
  Linear,          // linear blend: fast; a twisted joint loses volume (the "candy wrapper")
  DualQuaternion,  // blends rigid motions as rigid motions: no collapse at twisted joints
};
const char* toString(SkinningMethod method);
std::optional<SkinningMethod> skinningMethodFromString(std::string_view text);  // linear, dqs

struct CloudBindingOptions {
  int influences = kMaxBoneInfluences;  // bones per point, 1-4
  // A bone's weight is exp(-((d - d_nearest) / falloff)^2) for a point d metres from it and
  // d_nearest from its nearest bone: 3 cm blends the two bones of a joint over the width of an
  // elbow, and a bone 6 cm farther than the nearest one weighs under 2 %.
  double falloffMetres = 0.03;
  // Farther than this from every bone, a point is not the person's flesh (background that
  // segmentation kept) and is dropped. The trunk's side is ~0.2 m from its bones.
  double maxBoneDistanceMetres = 0.25;
  Status validate() const;
  std::string key() const;  // "influences=4;falloff=0.03;max-distance=0.25"
};

// What became of a frame: only Bound frames can be posed.
enum class FrameBinding : std::uint8_t {
  Bound = 0,
  NoPoints = 1,    // segmentation left no person points (the segmentation outcome says why)
  NoSkeleton = 2,  // a joint of some bone has no position in this frame
  Unbindable = 3,  // no point lies near the skeleton: cloud and skeleton disagree
};
const char* toString(FrameBinding status);

// One point's bones (indices into JointSet::bones()) and weights (sum 1). A dropped point has
// bones[0] == kDroppedPoint and no weight.
struct PointInfluence {
  static constexpr std::uint8_t kDroppedPoint = 0xFF;
  std::array<std::uint8_t, kMaxBoneInfluences> bones{kDroppedPoint, 0, 0, 0};
  std::array<std::uint16_t, kMaxBoneInfluences> weights{};  // weight * 65535
  bool dropped() const { return bones[0] == kDroppedPoint; }
  float weight(int i) const {
    return static_cast<float>(weights[static_cast<std::size_t>(i)]) / 65535.0F;
  }
};

// The influences of every point of every frame of a person-cloud sequence, as computed against
// one skeleton track. Compact (12 bytes a point) and cached on disk like the clouds.
class CloudBinding {
 public:
  std::int64_t frameCount() const { return static_cast<std::int64_t>(statuses_.size()); }
  FrameBinding status(std::int64_t frame) const {
    return statuses_[static_cast<std::size_t>(frame)];
  }
  // One entry per point of the sequence's frame, in the same order.
  std::span<const PointInfluence> influences(std::int64_t frame) const;
  std::int64_t droppedPoints(std::int64_t frame) const {
    return dropped_[static_cast<std::size_t>(frame)];
  }
  std::int64_t droppedPoints() const;
  std::int64_t boundFrames() const;
  const std::string& key() const { return key_; }

 private:
  friend Result<CloudBinding> bindCloudSequence(const PersonCloudSequence&, const SkeletonTrack&,
                                                const CloudBindingOptions&,
                                                const ProgressReporter&);
  friend Result<CloudBinding> readCloudBinding(const std::filesystem::path&);
  friend Status writeCloudBinding(const CloudBinding&, const std::filesystem::path&);

  std::vector<std::uint64_t> offsets_{0};
  std::vector<PointInfluence> influences_;
  std::vector<FrameBinding> statuses_;
  std::vector<std::int64_t> dropped_;
  std::string key_;
};

// Binds every frame's points to the same frame's skeleton (frame counts must agree). Frames
// run in parallel; the result does not depend on the thread count.
Result<CloudBinding> bindCloudSequence(const PersonCloudSequence& clouds,
                                       const SkeletonTrack& skeleton,
                                       const CloudBindingOptions& options,
                                       const ProgressReporter& progress = {});

// What identifies a binding: the clouds' key (segmentation parameters and capture content), the
// skeleton's content and the options. A cached binding with another key is made again.
std::string cloudBindingKey(const PersonCloudSequence& clouds, const SkeletonTrack& skeleton,
                            const CloudBindingOptions& options);
// <user cache folder>/cloud-bindings/<hash of the capture's path>-<hash of the key>.bin; empty
// when there is no cache folder or the capture has no folder.
std::filesystem::path cloudBindingCachePath(const std::filesystem::path& captureFolder,
                                            const std::string& key);
Status writeCloudBinding(const CloudBinding& binding, const std::filesystem::path& file);
Result<CloudBinding> readCloudBinding(const std::filesystem::path& file);
// The cached binding when its key matches, else binds and writes the cache (a cache that cannot
// be written is not an error).
Result<CloudBinding> loadOrBindCloudSequence(const PersonCloudSequence& clouds,
                                             const SkeletonTrack& skeleton,
                                             const CloudBindingOptions& options,
                                             const std::filesystem::path& cacheFile,
                                             const ProgressReporter& progress = {},
                                             bool* fromCache = nullptr);

// A bone's motion from one skeleton to another: x' = rotation * x + translation, and, for a
// bone that stretches, a shift along its new axis that grows from -stretch / 2 at its start to
// +stretch / 2 at its end: a point at u = clamp(dot(x - stretchStart, stretchAxis), 0, 1) along
// the bone (0 at the start, 1 at the end) moves (u - 0.5) * stretch more. A rigid bone has
// stretch zero.
struct BoneMotion {
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();
  Eigen::Vector3f stretchStart = Eigen::Vector3f::Zero();  // the bone's start in the `from` pose
  Eigen::Vector3f stretchAxis = Eigen::Vector3f::Zero();   // its axis there over length squared
  Eigen::Vector3f stretch = Eigen::Vector3f::Zero();       // (new length - old) * new unit axis
};

// The motion of every bone of `joints` (JointSet::bones() order) taking the pose `from` onto
// the pose `to` (positions of every joint). The trunk's rotation comes from its joints together
// (pelvis, spine, shoulders, hips: a best-fit rotation and translation), and bones between two
// trunk joints move with it rigidly; every other bone swings from the trunk's rotation onto its
// own direction, so a limb keeps the trunk's twist, which joint positions cannot tell, and its
// midpoint goes to its midpoint. With `stretchBones`, such a bone also stretches by its change
// of length, so that both its ends land on their new joints; trunk bones stay rigid (the trunk's
// flesh keeps its shape, and a change in the distance between trunk joints is mostly the
// skeleton's error). Without it, the ends share the change of length.
void boneMotions(const JointSet& joints, std::span<const Eigen::Vector3f> from,
                 std::span<const Eigen::Vector3f> to, std::vector<BoneMotion>& out,
                 bool stretchBones = false);

// Poses bound points: appends the skinned position of every kept point (dropped points are
// skipped) to `out`. Each bone's stretch is weighted like its rigid motion and added after it.
void skinPoints(std::span<const float> xs, std::span<const float> ys, std::span<const float> zs,
                std::span<const PointInfluence> influences, std::span<const BoneMotion> motions,
                SkinningMethod method, std::vector<Eigen::Vector3f>& out);

// Whether every joint that ends a bone has a finite position that the track does not mark
// NotTracked: what posing by a skeleton needs.
bool skeletonCanPose(const SkeletonTrack& track, std::int64_t frame);

}  // namespace segue
