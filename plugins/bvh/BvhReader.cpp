#include "BvhReader.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <numbers>

#include "TextScanner.h"

namespace segue::plugins {
namespace {

constexpr std::size_t kMaxJoints = 4096;

std::optional<BvhChannel> channelFromName(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, BvhChannel>, 6> kNames = {{
      {"Xposition", BvhChannel::Xposition},
      {"Yposition", BvhChannel::Yposition},
      {"Zposition", BvhChannel::Zposition},
      {"Xrotation", BvhChannel::Xrotation},
      {"Yrotation", BvhChannel::Yrotation},
      {"Zrotation", BvhChannel::Zrotation},
  }};
  for (const auto& [text, channel] : kNames) {
    if (text == name) return channel;
  }
  return std::nullopt;
}

Status expectToken(TextScanner& scanner, std::string_view expected) {
  const std::int64_t line = (scanner.atEnd(), scanner.line());
  const std::string_view found = scanner.token();
  if (found == expected) return Status::ok();
  Location where = scanner.here();
  where.line = line;
  if (found.empty()) {
    return Status(StatusCode::Truncated,
                  "file ends where '" + std::string(expected) + "' was expected", where);
  }
  return Status(
      StatusCode::Malformed,
      "expected '" + std::string(expected) + "', found '" + std::string(found.substr(0, 40)) + "'",
      where);
}

Status parseHierarchy(TextScanner& scanner, BvhFile& bvh) {
  SEGUE_RETURN_IF_ERROR(expectToken(scanner, "HIERARCHY"));
  SEGUE_RETURN_IF_ERROR(expectToken(scanner, "ROOT"));
  std::vector<int> open;  // joints whose '}' is still to come
  const auto beginJoint = [&](std::string name, bool endSite) -> Status {
    if (name.empty()) return Status(StatusCode::Truncated, "joint has no name", scanner.here());
    if (bvh.joints.size() >= kMaxJoints) {
      return Status(StatusCode::Unsupported, "more than " + std::to_string(kMaxJoints) + " joints",
                    scanner.here());
    }
    BvhJoint joint;
    joint.name = std::move(name);
    joint.parent = open.empty() ? -1 : open.back();
    joint.endSite = endSite;
    joint.firstChannel = bvh.channelCount;
    SEGUE_RETURN_IF_ERROR(expectToken(scanner, "{"));
    open.push_back(static_cast<int>(bvh.joints.size()));
    bvh.joints.push_back(std::move(joint));
    return Status::ok();
  };
  SEGUE_RETURN_IF_ERROR(beginJoint(std::string(scanner.token()), false));
  while (!open.empty()) {
    const std::int64_t line = (scanner.atEnd(), scanner.line());
    const std::string_view keyword = scanner.token();
    BvhJoint& joint = bvh.joints[static_cast<std::size_t>(open.back())];
    const Location where{.file = scanner.here().file, .line = line, .field = joint.name};
    if (keyword == "OFFSET") {
      for (int axis = 0; axis < 3; ++axis) {
        auto value = scanner.number("an OFFSET coordinate");
        if (!value) return Status(value.status()).within(where);
        joint.offset[axis] = *value;
      }
    } else if (keyword == "CHANNELS") {
      if (joint.endSite || !joint.channels.empty()) {
        return Status(StatusCode::Malformed, "CHANNELS given twice or on an End Site", where);
      }
      auto count = scanner.integer("a channel count");
      if (!count) return Status(count.status()).within(where);
      if (*count < 0 || *count > 6) {
        return Status(StatusCode::Malformed,
                      "channel count must be 0..6, found " + std::to_string(*count), where);
      }
      for (std::int64_t c = 0; c < *count; ++c) {
        const std::string_view name = scanner.token();
        const auto channel = channelFromName(name);
        if (!channel) {
          return Status(StatusCode::Malformed,
                        "unknown channel '" + std::string(name.substr(0, 40)) +
                            "' (expected X/Y/Z position or rotation)",
                        where);
        }
        joint.channels.push_back(*channel);
      }
      joint.firstChannel = bvh.channelCount;
      bvh.channelCount += static_cast<int>(*count);
    } else if (keyword == "JOINT") {
      if (joint.endSite) return Status(StatusCode::Malformed, "an End Site has no joints", where);
      SEGUE_RETURN_IF_ERROR(beginJoint(std::string(scanner.token()), false));
    } else if (keyword == "End") {
      SEGUE_RETURN_IF_ERROR(expectToken(scanner, "Site"));
      SEGUE_RETURN_IF_ERROR(beginJoint(joint.name + "End", true));
    } else if (keyword == "}") {
      open.pop_back();
    } else if (keyword.empty()) {
      return Status(StatusCode::Truncated, "file ends inside the hierarchy", where);
    } else {
      return Status(StatusCode::Malformed,
                    "expected OFFSET, CHANNELS, JOINT, End Site or '}', found '" +
                        std::string(keyword.substr(0, 40)) + "'",
                    where);
    }
  }
  return Status::ok();
}

Status parseMotion(TextScanner& scanner, BvhFile& bvh, std::size_t textSize) {
  SEGUE_RETURN_IF_ERROR(expectToken(scanner, "MOTION"));
  SEGUE_RETURN_IF_ERROR(expectToken(scanner, "Frames:"));
  auto frames = scanner.integer("the frame count");
  if (!frames) return frames.status();
  SEGUE_RETURN_IF_ERROR(expectToken(scanner, "Frame"));
  SEGUE_RETURN_IF_ERROR(expectToken(scanner, "Time:"));
  auto frameTime = scanner.number("the frame time");
  if (!frameTime) return frameTime.status();
  if (!(*frameTime > 0.0)) {
    return Status(StatusCode::Malformed, "frame time must be positive", scanner.here());
  }
  // Every value takes at least two characters; a count the text cannot hold is refused
  // before the motion array is allocated.
  const auto values = static_cast<std::uint64_t>(std::max<std::int64_t>(*frames, 0)) *
                      static_cast<std::uint64_t>(bvh.channelCount);
  if (*frames < 1 || (bvh.channelCount > 0 && values > textSize / 2 + 1)) {
    return Status(StatusCode::Malformed,
                  "declares " + std::to_string(*frames) + " frames of " +
                      std::to_string(bvh.channelCount) + " channels, which the file cannot hold",
                  scanner.here());
  }
  bvh.frameCount = *frames;
  bvh.frameTime = *frameTime;
  bvh.motion.resize(static_cast<std::size_t>(values));
  for (std::int64_t f = 0; f < *frames; ++f) {
    for (int c = 0; c < bvh.channelCount; ++c) {
      auto value = scanner.number("a channel value");
      if (!value) {
        Status status = value.status();
        Location where = status.where();
        where.frame = f;
        return Status(status.code(),
                      status.message() + " (frame " + std::to_string(f) + " of " +
                          std::to_string(*frames) + ")",
                      where);
      }
      bvh.motion[static_cast<std::size_t>(f * bvh.channelCount + c)] = *value;
    }
  }
  if (!scanner.atEnd()) {
    return Status(StatusCode::Malformed, "more values than the declared frames", scanner.here());
  }
  return Status::ok();
}

std::string normalised(std::string_view name) {
  std::string out;
  const std::string_view prefix = "mixamorig:";
  if (name.substr(0, prefix.size()) == prefix) name.remove_prefix(prefix.size());
  for (char c : name) {
    if (c != '_' && c != ' ') out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

// Every (side, part) reading of a name: "LeftArm" -> (L, arm); "lshoulder" -> (L, shoulder);
// "hand.r" -> (R, hand); "hip" -> (none, hip) and also (L, ip)...
std::vector<std::pair<char, std::string>> readings(const std::string& name) {
  std::vector<std::pair<char, std::string>> out{{'-', name}};
  for (auto [word, side] : {std::pair{"left", 'L'}, {"right", 'R'}}) {
    const std::string_view w = word;
    if (name.size() > w.size() && name.compare(0, w.size(), w) == 0) {
      out.emplace_back(side, name.substr(w.size()));
    }
  }
  if (name.size() > 2 && (name.ends_with(".l") || name.ends_with(".r"))) {
    out.emplace_back(name.back() == 'l' ? 'L' : 'R', name.substr(0, name.size() - 2));
  }
  if (name.size() > 1 && (name.front() == 'l' || name.front() == 'r')) {
    out.emplace_back(name.front() == 'l' ? 'L' : 'R', name.substr(1));
  }
  return out;
}

struct LandmarkRule {
  Anatomy anatomy;
  char side;                       // 'L', 'R' or '-'
  std::vector<std::string> parts;  // in order of preference
};

std::vector<LandmarkRule> landmarkRules() {
  std::vector<LandmarkRule> rules = {
      {Anatomy::Pelvis, '-', {"hips", "hip", "pelvis"}},
      {Anatomy::SpineMid, '-', {"spine", "abdomen", "spine1"}},
      {Anatomy::SpineShoulder, '-', {"neck", "spine2", "chest"}},
      {Anatomy::Neck, '-', {"neck1", "neck2"}},
      {Anatomy::Head, '-', {"head"}},
  };
  struct SideRule {
    Anatomy left, right;
    std::vector<std::string> parts;
  };
  const std::vector<SideRule> sided = {
      {Anatomy::ShoulderLeft, Anatomy::ShoulderRight, {"arm", "upperarm", "shldr", "shoulder"}},
      {Anatomy::ElbowLeft, Anatomy::ElbowRight, {"forearm", "lowerarm", "elbow"}},
      {Anatomy::WristLeft, Anatomy::WristRight, {"hand", "wrist"}},
      {Anatomy::HandLeft, Anatomy::HandRight, {"fingerbase", "handend"}},
      {Anatomy::ThumbLeft, Anatomy::ThumbRight, {"thumb"}},
      {Anatomy::HipLeft, Anatomy::HipRight, {"upleg", "upperleg", "thigh", "hip"}},
      {Anatomy::KneeLeft, Anatomy::KneeRight, {"leg", "lowerleg", "shin", "knee"}},
      {Anatomy::AnkleLeft, Anatomy::AnkleRight, {"foot", "ankle"}},
      {Anatomy::FootLeft, Anatomy::FootRight, {"toebase", "toe", "toe1-1", "footend"}},
  };
  for (const SideRule& rule : sided) {
    rules.push_back({rule.left, 'L', rule.parts});
    rules.push_back({rule.right, 'R', rule.parts});
  }
  return rules;
}

// m = m * R, R the rotation by `radians` that turns axis a towards axis b (X: a=1, b=2;
// Y: a=2, b=0; Z: a=0, b=1): only two columns of m change.
void rotateAbout(Eigen::Matrix3d& m, int a, int b, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  for (int row = 0; row < 3; ++row) {
    const double ca = m(row, a), cb = m(row, b);
    m(row, a) = c * ca + s * cb;
    m(row, b) = -s * ca + c * cb;
  }
}

}  // namespace

std::vector<Anatomy> bvhAnatomies(const std::vector<std::string>& jointNames) {
  std::vector<Anatomy> result(jointNames.size(), Anatomy::Other);
  std::vector<std::vector<std::pair<char, std::string>>> read;
  for (const auto& name : jointNames)
    read.push_back(readings(normalised(name)));
  for (const LandmarkRule& rule : landmarkRules()) {
    bool found = false;
    for (const std::string& part : rule.parts) {
      for (std::size_t j = 0; j < jointNames.size() && !found; ++j) {
        if (result[j] != Anatomy::Other) continue;
        for (const auto& [side, rest] : read[j]) {
          if (side == rule.side && rest == part) {
            result[j] = rule.anatomy;
            found = true;
            break;
          }
        }
      }
      if (found) break;
    }
  }
  return result;
}

Result<BvhFile> parseBvh(std::string_view text, const std::string& fileName) {
  TextScanner scanner(text, fileName);
  BvhFile bvh;
  SEGUE_RETURN_IF_ERROR(parseHierarchy(scanner, bvh));
  SEGUE_RETURN_IF_ERROR(parseMotion(scanner, bvh, text.size()));
  return bvh;
}

Result<BvhFile> readBvhFile(const std::filesystem::path& file) {
  auto text = readTextFile(file);
  if (!text) return text.status();
  return parseBvh(*text, file.string());
}

void bvhPositions(const BvhFile& bvh, std::int64_t f, std::span<Eigen::Vector3d> out) {
  assert(out.size() == bvh.joints.size());
  const std::span<const double> values =
      bvh.frameCount > 0 ? bvh.frame(f) : std::span<const double>();
  // Global rotations of the joints (kept small: the hierarchy is walked in order).
  thread_local std::vector<Eigen::Matrix3d> global;
  global.resize(bvh.joints.size());
  constexpr double kRadians = std::numbers::pi / 180.0;
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& joint = bvh.joints[j];
    Eigen::Vector3d translation = joint.offset;
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const double v =
          values.empty() ? 0.0 : values[static_cast<std::size_t>(joint.firstChannel) + c];
      switch (joint.channels[c]) {
        case BvhChannel::Xposition:
          translation.x() += v;
          break;
        case BvhChannel::Yposition:
          translation.y() += v;
          break;
        case BvhChannel::Zposition:
          translation.z() += v;
          break;
        case BvhChannel::Xrotation:
          rotateAbout(rotation, 1, 2, v * kRadians);
          break;
        case BvhChannel::Yrotation:
          rotateAbout(rotation, 2, 0, v * kRadians);
          break;
        case BvhChannel::Zrotation:
          rotateAbout(rotation, 0, 1, v * kRadians);
          break;
      }
    }
    if (joint.parent < 0) {
      global[j] = rotation;
      out[j] = translation;
    } else {
      const auto p = static_cast<std::size_t>(joint.parent);
      global[j] = global[p] * rotation;
      out[j] = out[p] + global[p] * translation;
    }
  }
}

double guessMetresPerUnit(const BvhFile& bvh) {
  // Height of the rest pose (every channel zero), in file units.
  BvhFile rest;
  rest.joints = bvh.joints;
  std::vector<Eigen::Vector3d> positions(bvh.joints.size());
  bvhPositions(rest, 0, positions);
  double low = 0.0, high = 0.0;
  for (const auto& p : positions) {
    low = std::min(low, p.y());
    high = std::max(high, p.y());
  }
  const double height = high - low;
  if (!(height > 0.0)) return 0.01;
  double best = 1.0, bestError = 1e300;
  for (double unit : {1.0, 0.01, 0.001, 0.0254, 0.0564}) {
    const double error = std::abs(std::log(height * unit / 1.7));
    if (error < bestError) {
      bestError = error;
      best = unit;
    }
  }
  return best;
}

Result<Capture> bvhToCapture(const BvhFile& bvh, const BvhImportOptions& options,
                             std::string name) {
  const double unit = options.metresPerUnit.value_or(guessMetresPerUnit(bvh));
  if (!(unit > 0.0) || !std::isfinite(unit)) {
    return Status(StatusCode::InvalidArgument,
                  "scale must be a positive number of metres per unit");
  }
  if (bvh.joints.empty() || bvh.frameCount < 1) {
    return Status(StatusCode::Malformed, "no joints or no frames");
  }
  std::vector<std::string> names;
  for (const BvhJoint& joint : bvh.joints) {
    std::string unique = joint.name;
    for (int n = 2; std::find(names.begin(), names.end(), unique) != names.end(); ++n) {
      unique = joint.name + "_" + std::to_string(n);
    }
    names.push_back(unique);
  }
  const std::vector<Anatomy> anatomies = bvhAnatomies(names);
  std::vector<Joint> joints;
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    joints.push_back({names[j], bvh.joints[j].parent, anatomies[j]});
  }
  auto set = JointSet::create("bvh:" + name, std::move(joints));
  if (!set) return set.status();
  auto shared = std::make_shared<const JointSet>(std::move(set).value());

  const std::size_t count = bvh.joints.size();
  SkeletonTrack track("bvh", TrackRole::Sensor, shared);
  track.reserve(bvh.frameCount);
  std::vector<Eigen::Vector3d> positions(count);
  std::vector<Eigen::Vector3f> converted(count);
  const std::vector<TrackingState> states(count, TrackingState::Tracked);
  const std::vector<float> confidences(count, 1.0F);
  for (std::int64_t f = 0; f < bvh.frameCount; ++f) {
    bvhPositions(bvh, f, positions);
    for (std::size_t j = 0; j < count; ++j) {
      const Eigen::Vector3d& p = positions[j];
      converted[j] =
          Eigen::Vector3f(static_cast<float>(p.x() * unit), static_cast<float>(-p.y() * unit),
                          static_cast<float>(-p.z() * unit + options.cameraDistance));
      if (!converted[j].allFinite()) {
        return Status(StatusCode::Malformed, "position is not finite",
                      Location{.frame = f, .field = names[j]});
      }
    }
    track.appendFrame(static_cast<double>(f) * bvh.frameTime, converted, states, confidences);
  }
  Capture capture(std::move(name), 1.0 / bvh.frameTime);
  capture.addTrack(std::move(track));
  SEGUE_RETURN_IF_ERROR(capture.validate());
  return capture;
}

}  // namespace segue::plugins
