#pragma once
// BVH (Biovision hierarchy) in and out.
//
// Axis mapping (docs/animation.md, "BVH"): BVH files are Y-up. Segue's optical frame (+x right,
// +y down, +z forward from the camera) maps to BVH by a half turn about x:
//   bvh = (x, -y, -z)      optical = (x, -y, -z)
// so a person facing the camera faces +Z in the BVH, their left is +X and up is +Y. A rotation
// maps the same way: quaternion (w, x, y, z) -> (w, x, -y, -z). Lengths are scaled by
// unitsPerMetre (1 writes metres, 100 centimetres).
//
// Writer: every joint of the rig's JointSet becomes a JOINT (the root a ROOT with position
// channels), children in joint order, depth first; joints without children end in an End Site
// along their bone. Rotations in degrees, channel order a parameter (default Z X Y: the value
// listed first is the outermost rotation, R = Rz Rx Ry). Written atomically.
//
// Reader: any hierarchy with one root, any channels in any order on any joint, End Sites.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/capture/SkeletonTrack.h"
#include "segue/skeleton/Rig.h"
#include "segue/util/Status.h"

namespace segue {

// A rotation order as BVH channels list it: ZXY = "Zrotation Xrotation Yrotation", R = Rz Rx Ry.
enum class EulerOrder : std::uint8_t { XYZ, XZY, YXZ, YZX, ZXY, ZYX };
const char* toString(EulerOrder order);
std::optional<EulerOrder> eulerOrderFromString(std::string_view text);

// Angles in radians, listed in `order`: R = R_first(a[0]) R_second(a[1]) R_third(a[2]).
Eigen::Quaternionf fromEuler(const Eigen::Vector3f& angles, EulerOrder order);
// The decomposition with the middle angle in [-pi/2, pi/2], then each angle moved by whole
// turns to lie nearest `previous` (continuous curves across frames).
Eigen::Vector3f toEuler(const Eigen::Quaternionf& rotation, EulerOrder order,
                        const Eigen::Vector3f& previous = Eigen::Vector3f::Zero());

Eigen::Vector3f opticalToBvh(const Eigen::Vector3f& v);
Eigen::Vector3f bvhToOptical(const Eigen::Vector3f& v);
Eigen::Quaternionf opticalToBvh(const Eigen::Quaternionf& q);
Eigen::Quaternionf bvhToOptical(const Eigen::Quaternionf& q);

struct BvhWriteOptions {
  EulerOrder rotationOrder = EulerOrder::ZXY;
  double unitsPerMetre = 1.0;
  double endSiteLength = 0.05;  // metres, along the leaf's bone
  int decimals = 6;
  Status validate() const;
};

// The BVH text of `frames` (poses on `rig`) at `fps`.
Result<std::string> formatBvh(const Rig& rig, std::span<const LocalPose> frames, double fps,
                              const BvhWriteOptions& options = {});
Status writeBvh(const std::filesystem::path& file, const Rig& rig,
                std::span<const LocalPose> frames, double fps, const BvhWriteOptions& options = {});
// A positional track (a re-estimated or stitched skeleton) as BVH: its frames are resampled to
// `fps`, gaps filled, and solved onto `rig` (null: a rig estimated from the track itself).
Status writeTrackBvh(const std::filesystem::path& file, const SkeletonTrack& track, double fps,
                     const Rig* rig = nullptr, const BvhWriteOptions& options = {});

// --- reading

enum class BvhChannel : std::uint8_t {
  Xposition,
  Yposition,
  Zposition,
  Xrotation,
  Yrotation,
  Zrotation
};

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // file units and axes
  std::vector<BvhChannel> channels;
  int firstChannel = 0;  // index of its first value in a frame
  std::optional<Eigen::Vector3d> endSite;
};

struct BvhDocument {
  std::vector<BvhJoint> joints;  // in file order: parents first
  double frameTime = 0.0;
  std::int64_t frameCount = 0;
  int channelCount = 0;
  std::vector<double> values;  // frameCount x channelCount

  std::span<const double> frame(std::int64_t f) const {
    return {values.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(channelCount),
            static_cast<std::size_t>(channelCount)};
  }
  // Joint local transforms of frame f: translation = offset + position channels; rotation =
  // the rotation channels in their listed order (degrees). File units and axes.
  void localTransform(std::int64_t f, int joint, Eigen::Vector3d& translation,
                      Eigen::Quaterniond& rotation) const;
  // The points globalPositions writes: the joints, plus their End Sites when asked.
  std::size_t pointCount(bool withEndSites = false) const;
  // World positions of every joint in frame f (file units and axes), each followed by its End
  // Site when `withEndSites` and it has one. A document without frames gives the rest pose.
  // `out` is resized to pointCount(withEndSites). The one forward kinematics of BVH in Segue.
  void globalPositions(std::int64_t f, std::vector<Eigen::Vector3d>& out,
                       bool withEndSites = false) const;
};

// Errors name the file and line.
Result<BvhDocument> parseBvh(std::string_view text, const std::string& fileName = "BVH text");
Result<BvhDocument> readBvh(const std::filesystem::path& file);

// Segue's view of a BVH: a joint set (landmarks unknown: Anatomy::Other), a rig from its
// offsets, the poses, and the joint positions as a skeleton track, all in the optical frame.
struct BvhImportOptions {
  double metresPerUnit = 1.0;  // 0.01 for centimetres
};
Result<JointSet> bvhJointSet(const BvhDocument& document, const std::string& name = "bvh");
Result<Rig> bvhRig(const BvhDocument& document, std::shared_ptr<const JointSet> joints,
                   const BvhImportOptions& options = {});
// Fails when a joint other than the root has position channels (a rig has fixed bones).
Result<std::vector<LocalPose>> bvhPoses(const BvhDocument& document,
                                        const BvhImportOptions& options = {});
Result<SkeletonTrack> bvhTrack(const BvhDocument& document, std::shared_ptr<const JointSet> joints,
                               const BvhImportOptions& options = {});

}  // namespace segue
