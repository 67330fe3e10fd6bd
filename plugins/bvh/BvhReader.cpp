#include "BvhReader.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cctype>
#include <cmath>

namespace segue::plugins {
namespace {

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

double guessMetresPerUnit(const BvhDocument& bvh) {
  // Height of the rest pose (every channel zero), in file units.
  BvhDocument rest;
  rest.joints = bvh.joints;
  std::vector<Eigen::Vector3d> positions;
  rest.globalPositions(0, positions, /*withEndSites=*/true);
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

Result<Capture> bvhToCapture(const BvhDocument& bvh, const BvhCaptureOptions& options,
                             std::string name) {
  const double unit = options.metresPerUnit.value_or(guessMetresPerUnit(bvh));
  if (!(unit > 0.0) || !std::isfinite(unit)) {
    return Status(StatusCode::InvalidArgument,
                  "scale must be a positive number of metres per unit");
  }
  if (bvh.joints.empty() || bvh.frameCount < 1) {
    return Status(StatusCode::Malformed, "no joints or no frames");
  }
  // The points in globalPositions' order: each joint, then its End Site (named <joint>End).
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<int> slots(bvh.joints.size());
  auto add = [&names, &parents](const std::string& jointName, int parent) {
    std::string unique = jointName;
    for (int n = 2; std::find(names.begin(), names.end(), unique) != names.end(); ++n) {
      unique = jointName + "_" + std::to_string(n);
    }
    names.push_back(unique);
    parents.push_back(parent);
  };
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& joint = bvh.joints[j];
    slots[j] = static_cast<int>(names.size());
    add(joint.name, joint.parent < 0 ? -1 : slots[static_cast<std::size_t>(joint.parent)]);
    if (joint.endSite) add(joint.name + "End", slots[j]);
  }
  const std::vector<Anatomy> anatomies = bvhAnatomies(names);
  std::vector<Joint> joints;
  for (std::size_t j = 0; j < names.size(); ++j) {
    joints.push_back({names[j], parents[j], anatomies[j]});
  }
  auto set = JointSet::create("bvh:" + name, std::move(joints));
  if (!set) return set.status();
  auto shared = std::make_shared<const JointSet>(std::move(set).value());

  const std::size_t count = names.size();
  SkeletonTrack track("bvh", TrackRole::Sensor, shared);
  track.reserve(bvh.frameCount);
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3f> converted(count);
  const Eigen::Vector3f inFrontOfTheCamera(0.0F, 0.0F, static_cast<float>(options.cameraDistance));
  std::vector<TrackingState> states;
  states.assign(count, TrackingState::Tracked);
  const std::vector<float> confidences(count, 1.0F);
  for (std::int64_t f = 0; f < bvh.frameCount; ++f) {
    bvh.globalPositions(f, positions, /*withEndSites=*/true);
    for (std::size_t j = 0; j < count; ++j) {
      converted[j] = bvhToOptical((positions[j] * unit).cast<float>().eval()) + inFrontOfTheCamera;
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
