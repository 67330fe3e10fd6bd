#pragma once
// The joints of a skeleton: names, parents in depth-first order, and the anatomical joint each
// stands for, which is how skeletons from different sensors are matched.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "segue/util/Status.h"

namespace segue {

// Anatomical landmarks shared by the sensors' skeletons. A sensor joint maps to one of these;
// two joint sets correspond where they share a landmark.
enum class Anatomy : std::uint8_t {
  Pelvis,         // Kinect v1 HipCenter, v2 SpineBase
  SpineMid,       // Kinect v1 Spine, v2 SpineMid, NiTE Torso
  SpineShoulder,  // Kinect v1 ShoulderCenter, v2 SpineShoulder, NiTE Neck
  Neck,           // Kinect v2 Neck
  Head,
  ShoulderLeft, ElbowLeft, WristLeft, HandLeft, HandTipLeft, ThumbLeft,
  ShoulderRight, ElbowRight, WristRight, HandRight, HandTipRight, ThumbRight,
  HipLeft, KneeLeft, AnkleLeft, FootLeft,
  HipRight, KneeRight, AnkleRight, FootRight,
  Other,  // a joint with no common landmark (e.g. a BVH finger)
};

const char* toString(Anatomy anatomy);
std::optional<Anatomy> anatomyFromString(std::string_view name);

struct Joint {
  std::string name;
  int parent = -1;  // index of the parent joint, -1 for the root
  Anatomy anatomy = Anatomy::Other;
};

// Joints in depth-first order: every parent comes before its children, joint 0 is the root.
// Immutable once built; share it as std::shared_ptr<const JointSet>.
class JointSet {
 public:
  // Checks names are unique and non-empty, exactly one root at index 0, parents precede
  // children. `name` identifies the set in files ("kinect_v1").
  static Result<JointSet> create(std::string name, std::vector<Joint> joints);

  static const JointSet& kinectV1();  // 20 joints, Kinect SDK v1 order (the papers' sensor)
  static const JointSet& kinectV2();  // 25 joints, Kinect v2 / NTU RGB+D, depth-first order
  static const JointSet& openNI();    // 15 joints, OpenNI/NiTE, depth-first order
  // A built-in set by its name; nullptr when unknown.
  static const JointSet* builtIn(std::string_view name);

  const std::string& name() const { return name_; }
  int size() const { return static_cast<int>(joints_.size()); }
  const Joint& joint(int index) const { return joints_[static_cast<std::size_t>(index)]; }
  const std::vector<Joint>& joints() const { return joints_; }
  int parent(int index) const { return joint(index).parent; }

  std::optional<int> indexOf(std::string_view jointName) const;
  std::optional<int> indexOf(Anatomy anatomy) const;

  // Pairs (child, parent) for every non-root joint, in joint order.
  std::vector<std::pair<int, int>> bones() const;

  bool operator==(const JointSet& other) const;

 private:
  JointSet(std::string name, std::vector<Joint> joints)
      : name_(std::move(name)), joints_(std::move(joints)) {}

  std::string name_;
  std::vector<Joint> joints_;
};

// Index correspondence from one joint set to another by anatomical landmark.
struct JointMapping {
  // For each joint of `from`, the index in `to` of the same landmark, or -1 where `to` has none.
  std::vector<int> fromToTarget;
  int matchedCount() const;

  static JointMapping between(const JointSet& from, const JointSet& to);
};

}  // namespace segue
