#pragma once
// BVH motion capture files: any hierarchy, any channel order. Rotations are applied in the
// order the CHANNELS line lists them (the BVH convention: "Zrotation Xrotation Yrotation"
// means R = Rz Rx Ry), positions by forward kinematics from the OFFSETs.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/capture/Capture.h"

namespace segue::plugins {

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
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // file units, parent frame
  std::vector<BvhChannel> channels;
  int firstChannel = 0;  // index of its first value in a frame's row
  bool endSite = false;
};

struct BvhFile {
  std::vector<BvhJoint> joints;  // depth-first, as written; End Sites included
  int channelCount = 0;
  std::int64_t frameCount = 0;
  double frameTime = 0.0;      // seconds
  std::vector<double> motion;  // frameCount x channelCount, degrees and file units
  std::span<const double> frame(std::int64_t f) const {
    return std::span(motion).subspan(static_cast<std::size_t>(f * channelCount),
                                     static_cast<std::size_t>(channelCount));
  }
};

// Sizes are checked against the text before anything is allocated.
Result<BvhFile> parseBvh(std::string_view text, const std::string& fileName);
Result<BvhFile> readBvhFile(const std::filesystem::path& file);

// Every joint's position in frame `f`, file units and axes. `out` holds joints.size().
void bvhPositions(const BvhFile& bvh, std::int64_t f, std::span<Eigen::Vector3d> out);

// Known BVH length units: metres, centimetres, millimetres, inches, CMU's (about 5.64 cm).
// "auto" picks the one that makes the first frame's figure closest to 1.7 m tall.
double guessMetresPerUnit(const BvhFile& bvh);

struct BvhImportOptions {
  std::optional<double> metresPerUnit;  // default: guessMetresPerUnit
  // BVH is Y-up facing +z; the optical frame is y-down looking along +z. (x, y, z) becomes
  // (x, -y, -z) (a half turn about x, so the figure faces the camera with its left at +x), then
  // moves this far in front of the camera.
  double cameraDistance = 3.0;
};

// One track named "bvh" (role Sensor) over a joint set built from the hierarchy (End Sites are
// joints named <parent>End); joints whose names match common conventions (CMU, Daz, Mixamo)
// get their anatomical landmark so they map onto the Kinect sets.
Result<Capture> bvhToCapture(const BvhFile& bvh, const BvhImportOptions& options, std::string name);

// The landmark each joint of a hierarchy stands for (Other where none), from its name and the
// names around it: CMU's LeftShoulder is a clavicle when a LeftArm exists, Daz's lShoulder is
// the shoulder joint itself.
std::vector<Anatomy> bvhAnatomies(const std::vector<std::string>& jointNames);

}  // namespace segue::plugins
