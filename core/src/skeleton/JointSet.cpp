#include "segue/skeleton/JointSet.h"

#include <algorithm>
#include <array>
#include <unordered_set>

namespace segue {
namespace {

constexpr std::array<std::pair<Anatomy, const char*>, 26> kAnatomyNames{{
    {Anatomy::Pelvis, "Pelvis"},
    {Anatomy::SpineMid, "SpineMid"},
    {Anatomy::SpineShoulder, "SpineShoulder"},
    {Anatomy::Neck, "Neck"},
    {Anatomy::Head, "Head"},
    {Anatomy::ShoulderLeft, "ShoulderLeft"},
    {Anatomy::ElbowLeft, "ElbowLeft"},
    {Anatomy::WristLeft, "WristLeft"},
    {Anatomy::HandLeft, "HandLeft"},
    {Anatomy::HandTipLeft, "HandTipLeft"},
    {Anatomy::ThumbLeft, "ThumbLeft"},
    {Anatomy::ShoulderRight, "ShoulderRight"},
    {Anatomy::ElbowRight, "ElbowRight"},
    {Anatomy::WristRight, "WristRight"},
    {Anatomy::HandRight, "HandRight"},
    {Anatomy::HandTipRight, "HandTipRight"},
    {Anatomy::ThumbRight, "ThumbRight"},
    {Anatomy::HipLeft, "HipLeft"},
    {Anatomy::KneeLeft, "KneeLeft"},
    {Anatomy::AnkleLeft, "AnkleLeft"},
    {Anatomy::FootLeft, "FootLeft"},
    {Anatomy::HipRight, "HipRight"},
    {Anatomy::KneeRight, "KneeRight"},
    {Anatomy::AnkleRight, "AnkleRight"},
    {Anatomy::FootRight, "FootRight"},
    {Anatomy::Other, "Other"},
}};

JointSet buildOrDie(std::string name, std::vector<Joint> joints) {
  auto result = JointSet::create(std::move(name), std::move(joints));
  assert(result.isOk() && "built-in joint sets are valid");
  return std::move(result).value();
}

}  // namespace

const char* toString(Anatomy anatomy) {
  for (const auto& [value, text] : kAnatomyNames) {
    if (value == anatomy) return text;
  }
  return "Other";
}

std::optional<Anatomy> anatomyFromString(std::string_view name) {
  for (const auto& [value, text] : kAnatomyNames) {
    if (name == text) return value;
  }
  return std::nullopt;
}

Result<JointSet> JointSet::create(std::string name, std::vector<Joint> joints) {
  if (name.empty()) return Status(StatusCode::InvalidArgument, "a joint set needs a name");
  if (joints.empty()) {
    return Status(StatusCode::InvalidArgument, "joint set '" + name + "' has no joints");
  }
  std::unordered_set<std::string> seen;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& joint = joints[i];
    const int index = static_cast<int>(i);
    if (joint.name.empty()) {
      return Status(StatusCode::InvalidArgument,
                    "joint " + std::to_string(i) + " of '" + name + "' has no name");
    }
    if (!seen.insert(joint.name).second) {
      return Status(StatusCode::InvalidArgument,
                    "joint name '" + joint.name + "' appears twice in '" + name + "'");
    }
    if (index == 0 && joint.parent != -1) {
      return Status(StatusCode::InvalidArgument,
                    "joint 0 ('" + joint.name + "') must be the root (parent -1)");
    }
    if (index > 0 && (joint.parent < 0 || joint.parent >= index)) {
      return Status(StatusCode::InvalidArgument,
                    "joint '" + joint.name + "' has parent " + std::to_string(joint.parent) +
                        "; parents must come before their children and only joint 0 is a root");
    }
  }
  return JointSet(std::move(name), std::move(joints));
}

const JointSet& JointSet::kinectV1() {
  using A = Anatomy;
  static const JointSet set = buildOrDie(
      "kinect_v1", {
                       {"HipCenter", -1, A::Pelvis},
                       {"Spine", 0, A::SpineMid},
                       {"ShoulderCenter", 1, A::SpineShoulder},
                       {"Head", 2, A::Head},
                       {"ShoulderLeft", 2, A::ShoulderLeft},
                       {"ElbowLeft", 4, A::ElbowLeft},
                       {"WristLeft", 5, A::WristLeft},
                       {"HandLeft", 6, A::HandLeft},
                       {"ShoulderRight", 2, A::ShoulderRight},
                       {"ElbowRight", 8, A::ElbowRight},
                       {"WristRight", 9, A::WristRight},
                       {"HandRight", 10, A::HandRight},
                       {"HipLeft", 0, A::HipLeft},
                       {"KneeLeft", 12, A::KneeLeft},
                       {"AnkleLeft", 13, A::AnkleLeft},
                       {"FootLeft", 14, A::FootLeft},
                       {"HipRight", 0, A::HipRight},
                       {"KneeRight", 16, A::KneeRight},
                       {"AnkleRight", 17, A::AnkleRight},
                       {"FootRight", 18, A::FootRight},
                   });
  return set;
}

const JointSet& JointSet::kinectV2() {
  using A = Anatomy;
  // The SDK lists SpineShoulder (20) and the hand tips last; here they sit depth-first.
  static const JointSet set = buildOrDie(
      "kinect_v2", {
                       {"SpineBase", -1, A::Pelvis},
                       {"SpineMid", 0, A::SpineMid},
                       {"SpineShoulder", 1, A::SpineShoulder},
                       {"Neck", 2, A::Neck},
                       {"Head", 3, A::Head},
                       {"ShoulderLeft", 2, A::ShoulderLeft},
                       {"ElbowLeft", 5, A::ElbowLeft},
                       {"WristLeft", 6, A::WristLeft},
                       {"HandLeft", 7, A::HandLeft},
                       {"HandTipLeft", 8, A::HandTipLeft},
                       {"ThumbLeft", 7, A::ThumbLeft},
                       {"ShoulderRight", 2, A::ShoulderRight},
                       {"ElbowRight", 11, A::ElbowRight},
                       {"WristRight", 12, A::WristRight},
                       {"HandRight", 13, A::HandRight},
                       {"HandTipRight", 14, A::HandTipRight},
                       {"ThumbRight", 13, A::ThumbRight},
                       {"HipLeft", 0, A::HipLeft},
                       {"KneeLeft", 17, A::KneeLeft},
                       {"AnkleLeft", 18, A::AnkleLeft},
                       {"FootLeft", 19, A::FootLeft},
                       {"HipRight", 0, A::HipRight},
                       {"KneeRight", 21, A::KneeRight},
                       {"AnkleRight", 22, A::AnkleRight},
                       {"FootRight", 23, A::FootRight},
                   });
  return set;
}

const JointSet& JointSet::openNI() {
  using A = Anatomy;
  // NiTE has no pelvis joint; its torso is the root. Its "Hand" and "Foot" sit at the wrist and
  // ankle, but they are what NiTE users compare, so they map to the hand and foot landmarks.
  static const JointSet set = buildOrDie(
      "openni", {
                    {"Torso", -1, A::SpineMid},
                    {"Neck", 0, A::SpineShoulder},
                    {"Head", 1, A::Head},
                    {"LeftShoulder", 1, A::ShoulderLeft},
                    {"LeftElbow", 3, A::ElbowLeft},
                    {"LeftHand", 4, A::HandLeft},
                    {"RightShoulder", 1, A::ShoulderRight},
                    {"RightElbow", 6, A::ElbowRight},
                    {"RightHand", 7, A::HandRight},
                    {"LeftHip", 0, A::HipLeft},
                    {"LeftKnee", 9, A::KneeLeft},
                    {"LeftFoot", 10, A::FootLeft},
                    {"RightHip", 0, A::HipRight},
                    {"RightKnee", 12, A::KneeRight},
                    {"RightFoot", 13, A::FootRight},
                });
  return set;
}

const JointSet* JointSet::builtIn(std::string_view name) {
  for (const JointSet* set : {&kinectV1(), &kinectV2(), &openNI()}) {
    if (set->name() == name) return set;
  }
  return nullptr;
}

std::optional<int> JointSet::indexOf(std::string_view jointName) const {
  for (int i = 0; i < size(); ++i) {
    if (joint(i).name == jointName) return i;
  }
  return std::nullopt;
}

std::optional<int> JointSet::indexOf(Anatomy anatomy) const {
  if (anatomy == Anatomy::Other) return std::nullopt;
  for (int i = 0; i < size(); ++i) {
    if (joint(i).anatomy == anatomy) return i;
  }
  return std::nullopt;
}

std::vector<std::pair<int, int>> JointSet::bones() const {
  std::vector<std::pair<int, int>> result;
  result.reserve(joints_.size());
  for (int i = 1; i < size(); ++i) result.emplace_back(i, parent(i));
  return result;
}

bool JointSet::operator==(const JointSet& other) const {
  if (name_ != other.name_ || joints_.size() != other.joints_.size()) return false;
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& a = joints_[i];
    const Joint& b = other.joints_[i];
    if (a.name != b.name || a.parent != b.parent || a.anatomy != b.anatomy) return false;
  }
  return true;
}

int JointMapping::matchedCount() const {
  return static_cast<int>(std::count_if(fromToTarget.begin(), fromToTarget.end(),
                                        [](int index) { return index >= 0; }));
}

JointMapping JointMapping::between(const JointSet& from, const JointSet& to) {
  JointMapping mapping;
  mapping.fromToTarget.reserve(static_cast<std::size_t>(from.size()));
  for (const Joint& joint : from.joints()) {
    mapping.fromToTarget.push_back(to.indexOf(joint.anatomy).value_or(-1));
  }
  return mapping;
}

}  // namespace segue
