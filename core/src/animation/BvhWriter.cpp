#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "segue/animation/Bvh.h"
#include "segue/animation/Clip.h"
#include "segue/util/AtomicFile.h"
#include "segue/util/NumberText.h"

namespace segue {
namespace {

constexpr std::array<std::pair<EulerOrder, const char*>, 6> kOrderNames{{
    {EulerOrder::XYZ, "XYZ"},
    {EulerOrder::XZY, "XZY"},
    {EulerOrder::YXZ, "YXZ"},
    {EulerOrder::YZX, "YZX"},
    {EulerOrder::ZXY, "ZXY"},
    {EulerOrder::ZYX, "ZYX"},
}};

// Axis indices of an order, first (outermost) to last.
std::array<int, 3> axesOf(EulerOrder order) {
  switch (order) {
    case EulerOrder::XYZ:
      return {0, 1, 2};
    case EulerOrder::XZY:
      return {0, 2, 1};
    case EulerOrder::YXZ:
      return {1, 0, 2};
    case EulerOrder::YZX:
      return {1, 2, 0};
    case EulerOrder::ZXY:
      return {2, 0, 1};
    case EulerOrder::ZYX:
      return {2, 1, 0};
  }
  return {2, 0, 1};
}

const char* axisName(int axis) {
  return axis == 0 ? "X" : (axis == 1 ? "Y" : "Z");
}

float nearestTurn(float angle, float previous) {
  constexpr float kTurn = 2.0F * std::numbers::pi_v<float>;
  return angle + kTurn * std::round((previous - angle) / kTurn);
}

class BvhText {
 public:
  explicit BvhText(int decimals) : decimals_(decimals) {}
  void line(int depth, std::string_view text) {
    text_.append(static_cast<std::size_t>(depth), '\t');
    text_.append(text);
    text_.push_back('\n');
  }
  void number(double value) { detail::appendFixed(text_, value, decimals_); }
  void vector(std::string_view keyword, int depth, const Eigen::Vector3d& v) {
    text_.append(static_cast<std::size_t>(depth), '\t');
    text_.append(keyword);
    for (int i = 0; i < 3; ++i) {
      text_.push_back(' ');
      number(v[i]);
    }
    text_.push_back('\n');
  }
  std::string& text() { return text_; }

 private:
  int decimals_;
  std::string text_;
};

}  // namespace

const char* toString(EulerOrder order) {
  for (const auto& [value, name] : kOrderNames) {
    if (value == order) return name;
  }
  return "ZXY";
}

std::optional<EulerOrder> eulerOrderFromString(std::string_view text) {
  for (const auto& [value, name] : kOrderNames) {
    if (text == name) return value;
  }
  return std::nullopt;
}

Eigen::Quaternionf fromEuler(const Eigen::Vector3f& angles, EulerOrder order) {
  const std::array<int, 3> axes = axesOf(order);
  Eigen::Quaternionf q = Eigen::Quaternionf::Identity();
  for (int k = 0; k < 3; ++k) {
    q = q * Eigen::Quaternionf(Eigen::AngleAxisf(
                angles[k], Eigen::Vector3f::Unit(axes[static_cast<std::size_t>(k)])));
  }
  return q;
}

Eigen::Vector3f toEuler(const Eigen::Quaternionf& rotation, EulerOrder order,
                        const Eigen::Vector3f& previous) {
  // R = R_i(a) R_j(b) R_k(c), i j k distinct; e = +1 for the cyclic orders (XYZ, YZX, ZXY).
  const std::array<int, 3> axes = axesOf(order);
  const int i = axes[0];
  const int j = axes[1];
  const int k = axes[2];
  const float e = ((j - i + 3) % 3 == 1) ? 1.0F : -1.0F;
  const Eigen::Matrix3d r = rotation.normalized().toRotationMatrix().cast<double>();
  const double sine = std::clamp(static_cast<double>(e) * r(i, k), -1.0, 1.0);
  double a = 0.0;
  double b = std::asin(sine);
  double c = 0.0;
  if (std::abs(sine) < 0.9999999) {
    a = std::atan2(-e * r(j, k), r(k, k));
    c = std::atan2(-e * r(i, j), r(i, i));
  } else {
    // Gimbal lock: only a +- c is defined; keep c at its previous value.
    c = previous[2];
    const Eigen::Matrix3d rc = Eigen::AngleAxisd(c, Eigen::Vector3d::Unit(k)).toRotationMatrix();
    const Eigen::Matrix3d rb = Eigen::AngleAxisd(b, Eigen::Vector3d::Unit(j)).toRotationMatrix();
    const Eigen::Matrix3d ra = r * (rb * rc).transpose();
    // ra is a rotation about axis i: sin at ((i+2)%3, (i+1)%3), cos at ((i+1)%3, (i+1)%3).
    a = std::atan2(ra((i + 2) % 3, (i + 1) % 3), ra((i + 1) % 3, (i + 1) % 3));
  }
  return {nearestTurn(static_cast<float>(a), previous[0]),
          nearestTurn(static_cast<float>(b), previous[1]),
          nearestTurn(static_cast<float>(c), previous[2])};
}

Eigen::Vector3f opticalToBvh(const Eigen::Vector3f& v) {
  return {v.x(), -v.y(), -v.z()};
}
Eigen::Vector3f bvhToOptical(const Eigen::Vector3f& v) {
  return {v.x(), -v.y(), -v.z()};
}
Eigen::Quaternionf opticalToBvh(const Eigen::Quaternionf& q) {
  return {q.w(), q.x(), -q.y(), -q.z()};
}
Eigen::Quaternionf bvhToOptical(const Eigen::Quaternionf& q) {
  return {q.w(), q.x(), -q.y(), -q.z()};
}

Status BvhWriteOptions::validate() const {
  if (!(unitsPerMetre > 0.0) || !std::isfinite(unitsPerMetre)) {
    return Status(StatusCode::InvalidArgument, "BVH units per metre must be positive");
  }
  if (!(endSiteLength >= 0.0) || !std::isfinite(endSiteLength)) {
    return Status(StatusCode::InvalidArgument, "BVH end site length must be >= 0");
  }
  if (decimals < 1 || decimals > 12) {
    return Status(StatusCode::InvalidArgument, "BVH decimals must be 1-12");
  }
  return Status::ok();
}

Result<std::string> formatBvh(const Rig& rig, std::span<const LocalPose> frames, double fps,
                              const BvhWriteOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    return Status(StatusCode::InvalidArgument, "BVH frame rate must be positive");
  }
  const int n = rig.jointCount();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (static_cast<int>(frames[f].localRotations.size()) != n) {
      return Status(StatusCode::InvalidArgument,
                    "pose has " + std::to_string(frames[f].localRotations.size()) +
                        " rotations for a rig of " + std::to_string(n),
                    Location{.frame = static_cast<std::int64_t>(f)});
    }
  }
  const JointSet& set = rig.jointSet();
  const std::array<int, 3> axes = axesOf(options.rotationOrder);
  std::string rotationChannels;
  for (int axis : axes)
    rotationChannels += std::string(" ") + axisName(axis) + "rotation";

  // Depth-first order of the hierarchy: the order of the motion values too.
  std::vector<int> order;
  BvhText text(options.decimals);
  text.line(0, "HIERARCHY");
  auto emit = [&](auto&& self, int joint, int depth) -> void {
    order.push_back(joint);
    text.line(depth, (joint == 0 ? "ROOT " : "JOINT ") + set.joint(joint).name);
    text.line(depth, "{");
    const Eigen::Vector3d offset =
        (opticalToBvh(rig.restOffset(joint)).cast<double>() * options.unitsPerMetre).eval();
    text.vector("OFFSET", depth + 1, offset);
    text.line(depth + 1, joint == 0 ? "CHANNELS 6 Xposition Yposition Zposition" + rotationChannels
                                    : "CHANNELS 3" + rotationChannels);
    const std::span<const int> children = rig.children(joint);
    for (int child : children)
      self(self, child, depth + 1);
    if (children.empty()) {
      // The leaf's bone continued a little: gives viewers a bone to draw for the leaf.
      const Eigen::Vector3f direction = rig.restOffset(joint).norm() > 1e-6F
                                            ? opticalToBvh(rig.restOffset(joint).normalized())
                                            : Eigen::Vector3f(0.0F, 1.0F, 0.0F);
      text.line(depth + 1, "End Site");
      text.line(depth + 1, "{");
      text.vector(
          "OFFSET", depth + 2,
          (direction.cast<double>() * options.endSiteLength * options.unitsPerMetre).eval());
      text.line(depth + 1, "}");
    }
    text.line(depth, "}");
  };
  emit(emit, 0, 0);

  text.line(0, "MOTION");
  text.line(0, "Frames: " + std::to_string(frames.size()));
  text.text() += "Frame Time: ";
  text.number(1.0 / fps);
  text.text() += '\n';
  constexpr double kDegrees = 180.0 / std::numbers::pi;
  std::vector<Eigen::Vector3f> previous(static_cast<std::size_t>(n), Eigen::Vector3f::Zero());
  for (const LocalPose& pose : frames) {
    bool first = true;
    auto value = [&](double v) {
      if (!first) text.text() += ' ';
      first = false;
      text.number(v);
    };
    const Eigen::Vector3f root = opticalToBvh(pose.rootTranslation);
    for (int i = 0; i < 3; ++i)
      value(root[i] * options.unitsPerMetre);
    for (int joint : order) {
      const auto ju = static_cast<std::size_t>(joint);
      const Eigen::Vector3f angles =
          toEuler(opticalToBvh(pose.localRotations[ju]), options.rotationOrder, previous[ju]);
      previous[ju] = angles;
      for (int i = 0; i < 3; ++i)
        value(angles[i] * kDegrees);
    }
    text.text() += '\n';
  }
  return std::move(text.text());
}

Status writeBvh(const std::filesystem::path& file, const Rig& rig,
                std::span<const LocalPose> frames, double fps, const BvhWriteOptions& options) {
  auto text = formatBvh(rig, frames, fps, options);
  if (!text.isOk()) {
    Status status = text.status();
    return status.within(Location{.file = file.string()});
  }
  return writeFileAtomically(file, *text);
}

Status writeTrackBvh(const std::filesystem::path& file, const SkeletonTrack& track, double fps,
                     const Rig* rig, const BvhWriteOptions& options) {
  auto solved = solveTrackPoses(track, fps, rig);
  if (!solved) return Status(solved.status()).within(Location{.file = file.string()});
  return writeBvh(file, solved->rig, solved->poses, fps, options);
}

}  // namespace segue
