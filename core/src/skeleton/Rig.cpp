#include "segue/skeleton/Rig.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>
#include <string>

namespace segue {
namespace {

constexpr float kDegenerateLength = 1e-6F;
// Below this |sin| between primary and secondary rest directions a frame is not attempted.
constexpr float kMinimumFrameSine = 1e-3F;

const Eigen::Vector3f kUp(0.0F, -1.0F, 0.0F);  // optical frame: +y points down
const Eigen::Vector3f kDown(0.0F, 1.0F, 0.0F);
const Eigen::Vector3f kLeft(1.0F, 0.0F, 0.0F);  // the person's left when facing the camera
const Eigen::Vector3f kRight(-1.0F, 0.0F, 0.0F);
const Eigen::Vector3f kForward(0.0F, 0.0F, -1.0F);  // toward the camera

bool isFinite(const Eigen::Vector3f& v) {
  return v.allFinite();
}

// The canonical T-pose direction of the bone parent -> child, where the landmarks say which
// bone it is. Bones without an entry take their direction from the data.
std::optional<Eigen::Vector3f> canonicalDirection(Anatomy child, Anatomy parent) {
  using A = Anatomy;
  auto from = [parent](std::initializer_list<A> parents) {
    return std::find(parents.begin(), parents.end(), parent) != parents.end();
  };
  switch (child) {
    case A::SpineMid:
      return from({A::Pelvis}) ? std::optional(kUp) : std::nullopt;
    case A::SpineShoulder:
      return from({A::SpineMid, A::Pelvis}) ? std::optional(kUp) : std::nullopt;
    case A::Neck:
      return from({A::SpineShoulder}) ? std::optional(kUp) : std::nullopt;
    case A::Head:
      return from({A::Neck, A::SpineShoulder}) ? std::optional(kUp) : std::nullopt;
    case A::ShoulderLeft:
      return from({A::SpineShoulder, A::Neck}) ? std::optional(kLeft) : std::nullopt;
    case A::ShoulderRight:
      return from({A::SpineShoulder, A::Neck}) ? std::optional(kRight) : std::nullopt;
    case A::ElbowLeft:
      return from({A::ShoulderLeft}) ? std::optional(kLeft) : std::nullopt;
    case A::ElbowRight:
      return from({A::ShoulderRight}) ? std::optional(kRight) : std::nullopt;
    case A::WristLeft:
      return from({A::ElbowLeft}) ? std::optional(kLeft) : std::nullopt;
    case A::WristRight:
      return from({A::ElbowRight}) ? std::optional(kRight) : std::nullopt;
    case A::HandLeft:
      return from({A::WristLeft, A::ElbowLeft}) ? std::optional(kLeft) : std::nullopt;
    case A::HandRight:
      return from({A::WristRight, A::ElbowRight}) ? std::optional(kRight) : std::nullopt;
    case A::HandTipLeft:
      return from({A::HandLeft}) ? std::optional(kLeft) : std::nullopt;
    case A::HandTipRight:
      return from({A::HandRight}) ? std::optional(kRight) : std::nullopt;
    case A::ThumbLeft:
    case A::ThumbRight:
      return from({A::HandLeft, A::HandRight, A::WristLeft, A::WristRight})
                 ? std::optional(kForward)
                 : std::nullopt;
    case A::HipLeft:
      return from({A::Pelvis}) ? std::optional(kLeft) : std::nullopt;
    case A::HipRight:
      return from({A::Pelvis}) ? std::optional(kRight) : std::nullopt;
    case A::KneeLeft:
      return from({A::HipLeft}) ? std::optional(kDown) : std::nullopt;
    case A::KneeRight:
      return from({A::HipRight}) ? std::optional(kDown) : std::nullopt;
    case A::AnkleLeft:
      return from({A::KneeLeft}) ? std::optional(kDown) : std::nullopt;
    case A::AnkleRight:
      return from({A::KneeRight}) ? std::optional(kDown) : std::nullopt;
    case A::FootLeft:
      if (from({A::AnkleLeft})) return kForward;
      return from({A::KneeLeft}) ? std::optional(kDown) : std::nullopt;
    case A::FootRight:
      if (from({A::AnkleRight})) return kForward;
      return from({A::KneeRight}) ? std::optional(kDown) : std::nullopt;
    default:
      return std::nullopt;
  }
}

float medianOf(std::vector<float>& values) {
  assert(!values.empty());
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  float upper = *middle;
  if (values.size() % 2 == 0) {
    const float lower = *std::max_element(values.begin(), middle);
    return 0.5F * (lower + upper);
  }
  return upper;
}

}  // namespace

LocalPose LocalPose::identity(int jointCount) {
  LocalPose pose;
  pose.localRotations.assign(static_cast<std::size_t>(jointCount), Eigen::Quaternionf::Identity());
  return pose;
}

void LocalPose::resize(int jointCount) {
  localRotations.resize(static_cast<std::size_t>(jointCount), Eigen::Quaternionf::Identity());
}

bool orthonormalFrame(const Eigen::Vector3f& primary, const Eigen::Vector3f& secondary,
                      Eigen::Matrix3f& frame) {
  const float primaryLength = primary.norm();
  if (!(primaryLength > kDegenerateLength)) return false;
  const Eigen::Vector3f e1 = primary / primaryLength;
  const Eigen::Vector3f normal = e1.cross(secondary);
  const float normalLength = normal.norm();
  const float secondaryLength = secondary.norm();
  if (!(secondaryLength > kDegenerateLength) ||
      !(normalLength > kMinimumFrameSine * secondaryLength)) {
    return false;
  }
  const Eigen::Vector3f e3 = normal / normalLength;
  frame.col(0) = e1;
  frame.col(1) = e3.cross(e1);
  frame.col(2) = e3;
  return true;
}

Rig::Rig(std::shared_ptr<const JointSet> joints, std::vector<Eigen::Vector3f> restOffsets)
    : joints_(std::move(joints)), restOffsets_(std::move(restOffsets)) {
  buildSolveInfo();
}

Result<Rig> Rig::create(std::shared_ptr<const JointSet> joints,
                        std::vector<Eigen::Vector3f> restOffsets) {
  if (!joints) return Status(StatusCode::InvalidArgument, "a rig needs a joint set");
  if (static_cast<int>(restOffsets.size()) != joints->size()) {
    return Status(StatusCode::InvalidArgument,
                  "rig for '" + joints->name() + "' needs " + std::to_string(joints->size()) +
                      " rest offsets, got " + std::to_string(restOffsets.size()));
  }
  for (int j = 0; j < joints->size(); ++j) {
    if (!isFinite(restOffsets[static_cast<std::size_t>(j)])) {
      return Status(StatusCode::InvalidArgument, "rest offset is not finite",
                    Location{.field = joints->joint(j).name});
    }
  }
  restOffsets[0] = Eigen::Vector3f::Zero();
  return Rig(std::move(joints), std::move(restOffsets));
}

void Rig::buildSolveInfo() {
  const int n = jointCount();
  childStart_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int j = 1; j < n; ++j)
    ++childStart_[static_cast<std::size_t>(joints_->parent(j)) + 1];
  for (int j = 0; j < n; ++j) {
    childStart_[static_cast<std::size_t>(j) + 1] += childStart_[static_cast<std::size_t>(j)];
  }
  childList_.assign(static_cast<std::size_t>(n > 0 ? n - 1 : 0), -1);
  std::vector<int> fill(childStart_.begin(), childStart_.end() - 1);
  for (int j = 1; j < n; ++j) {
    childList_[static_cast<std::size_t>(fill[static_cast<std::size_t>(joints_->parent(j))]++)] = j;
  }

  info_.assign(static_cast<std::size_t>(n), RigJointInfo{});
  for (int j = 0; j < n; ++j) {
    RigJointInfo& info = info_[static_cast<std::size_t>(j)];
    std::vector<int> movable;  // children whose bone has a length: only those give a direction
    for (int child : children(j)) {
      if (boneLength(child) > kDegenerateLength) movable.push_back(child);
    }
    if (movable.empty()) continue;  // Leaf
    info.solve = RigJointSolve::Swing;
    info.primaryChild = movable.front();
    if (movable.size() < 2) continue;

    // Secondary direction: the line between the outermost other children (hip to hip,
    // shoulder to shoulder) when there are two or more, else one child; the candidate most
    // perpendicular to the primary wins, the symmetric line on a tie.
    const Eigen::Vector3f primaryDir = restOffset(info.primaryChild).normalized();
    const std::vector<int> others(movable.begin() + 1, movable.end());
    float bestSine = kMinimumFrameSine;
    auto consider = [&](int plus, int minus, const Eigen::Vector3f& vector) {
      const float length = vector.norm();
      if (!(length > kDegenerateLength)) return;
      const float sine = primaryDir.cross(vector / length).norm();
      if (sine > bestSine + 1e-3F) {
        bestSine = sine;
        info.solve = RigJointSolve::Frame;
        info.secondaryPlus = plus;
        info.secondaryMinus = minus;
      }
    };
    if (others.size() >= 2) {
      consider(others.back(), others.front(),
               restOffset(others.back()) - restOffset(others.front()));
    }
    for (int other : others)
      consider(other, j, restOffset(other));
  }
}

std::span<const int> Rig::children(int joint) const {
  const auto begin = static_cast<std::size_t>(childStart_[static_cast<std::size_t>(joint)]);
  const auto end = static_cast<std::size_t>(childStart_[static_cast<std::size_t>(joint) + 1]);
  return {childList_.data() + begin, end - begin};
}

void Rig::restPositions(std::span<Eigen::Vector3f> out, const Eigen::Vector3f& root) const {
  assert(static_cast<int>(out.size()) == jointCount());
  out[0] = root;
  for (int j = 1; j < jointCount(); ++j) {
    out[static_cast<std::size_t>(j)] =
        out[static_cast<std::size_t>(joints_->parent(j))] + restOffset(j);
  }
}

void Rig::toLocalPose(std::span<const Eigen::Vector3f> positions, LocalPose& out,
                      std::span<Eigen::Quaternionf> globalScratch) const {
  const int n = jointCount();
  assert(static_cast<int>(positions.size()) == n && static_cast<int>(globalScratch.size()) == n);
  out.resize(n);
  out.rootTranslation = positions[0];
  for (int j = 0; j < n; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const int parent = joints_->parent(j);
    const Eigen::Quaternionf parentGlobal = parent < 0
                                                ? Eigen::Quaternionf::Identity()
                                                : globalScratch[static_cast<std::size_t>(parent)];
    const RigJointInfo& info = info_[ju];
    Eigen::Quaternionf global = parentGlobal;
    bool solved = false;
    if (info.solve == RigJointSolve::Frame) {
      Eigen::Matrix3f observed;
      Eigen::Matrix3f rest;
      const Eigen::Vector3f observedPrimary =
          positions[static_cast<std::size_t>(info.primaryChild)] - positions[ju];
      const Eigen::Vector3f observedSecondary =
          positions[static_cast<std::size_t>(info.secondaryPlus)] -
          positions[static_cast<std::size_t>(info.secondaryMinus)];
      const Eigen::Vector3f restSecondary =
          (info.secondaryMinus == j
               ? restOffset(info.secondaryPlus)
               : Eigen::Vector3f(restOffset(info.secondaryPlus) - restOffset(info.secondaryMinus)));
      if (orthonormalFrame(observedPrimary, observedSecondary, observed) &&
          orthonormalFrame(restOffset(info.primaryChild), restSecondary, rest)) {
        global = Eigen::Quaternionf(Eigen::Matrix3f(observed * rest.transpose()));
        solved = true;
      }
    }
    if (!solved && info.solve != RigJointSolve::Leaf) {
      // Swing only: the parent's frame carried along the shortest arc (no added twist).
      const Eigen::Vector3f restDirection = parentGlobal * restOffset(info.primaryChild);
      const Eigen::Vector3f observedDirection =
          positions[static_cast<std::size_t>(info.primaryChild)] - positions[ju];
      if (observedDirection.norm() > kDegenerateLength) {
        global =
            Eigen::Quaternionf::FromTwoVectors(restDirection, observedDirection) * parentGlobal;
      }
    }
    global.normalize();
    globalScratch[ju] = global;
    out.localRotations[ju] = parent < 0 ? global : (parentGlobal.conjugate() * global).normalized();
  }
}

LocalPose Rig::toLocalPose(std::span<const Eigen::Vector3f> positions) const {
  LocalPose pose;
  std::vector<Eigen::Quaternionf> globals(static_cast<std::size_t>(jointCount()));
  toLocalPose(positions, pose, globals);
  return pose;
}

void Rig::toPositions(const LocalPose& pose, std::span<Eigen::Vector3f> out,
                      std::span<Eigen::Quaternionf> globalScratch) const {
  const int n = jointCount();
  assert(static_cast<int>(out.size()) == n && static_cast<int>(globalScratch.size()) == n);
  assert(static_cast<int>(pose.localRotations.size()) == n);
  out[0] = pose.rootTranslation;
  globalScratch[0] = pose.localRotations[0];
  for (int j = 1; j < n; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const auto parent = static_cast<std::size_t>(joints_->parent(j));
    out[ju] = out[parent] + globalScratch[parent] * restOffsets_[ju];
    globalScratch[ju] = globalScratch[parent] * pose.localRotations[ju];
  }
}

std::vector<Eigen::Vector3f> Rig::toPositions(const LocalPose& pose) const {
  std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(jointCount()));
  std::vector<Eigen::Quaternionf> globals(static_cast<std::size_t>(jointCount()));
  toPositions(pose, positions, globals);
  return positions;
}

float Rig::maxBoneLengthError(std::span<const Eigen::Vector3f> positions) const {
  float worst = 0.0F;
  for (int j = 1; j < jointCount(); ++j) {
    const float length = (positions[static_cast<std::size_t>(j)] -
                          positions[static_cast<std::size_t>(joints_->parent(j))])
                             .norm();
    worst = std::max(worst, std::abs(length - boneLength(j)));
  }
  return worst;
}

Result<Rig> Rig::estimate(std::shared_ptr<const JointSet> joints,
                          std::span<const Eigen::Vector3f> positions,
                          std::span<const std::uint8_t> usable, const RigEstimateOptions& options) {
  if (!joints) return Status(StatusCode::InvalidArgument, "a rig needs a joint set");
  const int n = joints->size();
  const auto nu = static_cast<std::size_t>(n);
  if (positions.empty() || positions.size() % nu != 0) {
    return Status(StatusCode::InvalidArgument, "rig estimation needs whole frames of " +
                                                   std::to_string(n) + " joints, got " +
                                                   std::to_string(positions.size()) + " positions");
  }
  if (!usable.empty() && usable.size() != positions.size()) {
    return Status(StatusCode::InvalidArgument, "usable mask has " + std::to_string(usable.size()) +
                                                   " entries for " +
                                                   std::to_string(positions.size()) + " samples");
  }
  const std::int64_t frames = static_cast<std::int64_t>(positions.size() / nu);
  auto sample = [&](std::int64_t f, int j) -> const Eigen::Vector3f& {
    return positions[static_cast<std::size_t>(f) * nu + static_cast<std::size_t>(j)];
  };
  // The samples to use are those of the mask's highest value; lower non-zero ones are a
  // fallback for rest lengths only.
  const std::uint8_t preferred =
      usable.empty() ? std::uint8_t{1} : *std::max_element(usable.begin(), usable.end());
  auto usableAt = [&](std::int64_t f, int j, std::uint8_t level) {
    const std::size_t index = static_cast<std::size_t>(f) * nu + static_cast<std::size_t>(j);
    return (usable.empty() || (usable[index] != 0 && usable[index] >= level)) &&
           isFinite(positions[index]);
  };
  auto ok = [&](std::int64_t f, int j) { return usableAt(f, j, preferred); };

  // Rest lengths: the median over usable frames resists the sensor's occasional wild joint.
  std::vector<float> lengths(nu, 0.0F);
  std::vector<float> samples;
  samples.reserve(static_cast<std::size_t>(frames));
  for (int j = 1; j < n; ++j) {
    const int parent = joints->parent(j);
    const auto collect = [&](std::uint8_t level) {
      samples.clear();
      for (std::int64_t f = 0; f < frames; ++f) {
        if (usableAt(f, j, level) && usableAt(f, parent, level))
          samples.push_back((sample(f, j) - sample(f, parent)).norm());
      }
    };
    const auto needed = std::max<std::int64_t>(1, options.minimumFrames);
    collect(preferred);
    if (static_cast<std::int64_t>(samples.size()) < needed && preferred > 1) collect(1);
    if (static_cast<std::int64_t>(samples.size()) < needed) {
      return Status(StatusCode::InvalidArgument,
                    "bone " + joints->joint(parent).name + " -> " + joints->joint(j).name +
                        " has " + std::to_string(samples.size()) + " usable frames, needs " +
                        std::to_string(std::max<std::int64_t>(1, options.minimumFrames)),
                    Location{.field = joints->joint(j).name});
    }
    lengths[static_cast<std::size_t>(j)] = medianOf(samples);
  }

  // Reference frame: the first with the most usable joints.
  std::int64_t reference = 0;
  int bestCount = -1;
  for (std::int64_t f = 0; f < frames; ++f) {
    int count = 0;
    for (int j = 0; j < n; ++j)
      count += ok(f, j) ? 1 : 0;
    if (count > bestCount) {
      bestCount = count;
      reference = f;
    }
  }

  // First directions: canonical where known, else the reference frame's, else straight up.
  std::vector<Eigen::Vector3f> offsets(nu, Eigen::Vector3f::Zero());
  for (int j = 1; j < n; ++j) {
    const int parent = joints->parent(j);
    std::optional<Eigen::Vector3f> direction;
    if (options.canonicalRestPose) {
      direction = canonicalDirection(joints->joint(j).anatomy, joints->joint(parent).anatomy);
    }
    if (!direction && ok(reference, j) && ok(reference, parent)) {
      const Eigen::Vector3f delta = sample(reference, j) - sample(reference, parent);
      if (delta.norm() > kDegenerateLength) direction = delta.normalized();
    }
    offsets[static_cast<std::size_t>(j)] =
        direction.value_or(kUp) * lengths[static_cast<std::size_t>(j)];
  }
  Rig draft(joints, offsets);

  // The children of a multi-child joint move together; their arrangement in the joint's own
  // frame is averaged over the data so that the rig reproduces it (a Kinect hip joint sits
  // below and beside the hip centre, not level with it).
  for (int j = 0; j < n; ++j) {
    const RigJointInfo& info = draft.jointInfo(j);
    if (info.solve != RigJointSolve::Frame) continue;
    Eigen::Matrix3f restFrame;
    const Eigen::Vector3f restSecondary =
        info.secondaryMinus == j ? draft.restOffset(info.secondaryPlus)
                                 : Eigen::Vector3f(draft.restOffset(info.secondaryPlus) -
                                                   draft.restOffset(info.secondaryMinus));
    if (!orthonormalFrame(draft.restOffset(info.primaryChild), restSecondary, restFrame)) continue;
    const std::span<const int> kids = draft.children(j);
    std::vector<Eigen::Vector3d> sums(kids.size(), Eigen::Vector3d::Zero());
    std::int64_t used = 0;
    for (std::int64_t f = 0; f < frames; ++f) {
      bool all = ok(f, j);
      for (int child : kids)
        all = all && ok(f, child);
      if (!all) continue;
      Eigen::Matrix3f observed;
      if (!orthonormalFrame(sample(f, info.primaryChild) - sample(f, j),
                            sample(f, info.secondaryPlus) - sample(f, info.secondaryMinus),
                            observed)) {
        continue;
      }
      for (std::size_t k = 0; k < kids.size(); ++k) {
        const Eigen::Vector3f delta = sample(f, kids[k]) - sample(f, j);
        if (delta.norm() > kDegenerateLength) {
          sums[k] += (observed.transpose() * delta.normalized()).cast<double>();
        }
      }
      ++used;
    }
    if (used == 0) continue;
    for (std::size_t k = 0; k < kids.size(); ++k) {
      if (sums[k].norm() <= 1e-12) continue;
      const Eigen::Vector3f local = sums[k].normalized().cast<float>();
      offsets[static_cast<std::size_t>(kids[k])] =
          restFrame * local * lengths[static_cast<std::size_t>(kids[k])];
    }
  }
  return create(std::move(joints), std::move(offsets));
}

}  // namespace segue
