#pragma once
// BVH motion capture files as captures: any hierarchy, any channel order, positions by forward
// kinematics from the OFFSETs (rotations applied in the order CHANNELS lists them).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/animation/Bvh.h"
#include "segue/capture/Capture.h"

namespace segue::plugins {

// Parsing is the animation area's (segue/animation/Bvh.h: parseBvh, readBvh); this adds what
// importing a BVH as a capture needs: End Sites as points (BvhDocument::globalPositions with
// them), the length unit, the landmarks.

// Known BVH length units: metres, centimetres, millimetres, inches, CMU's (about 5.64 cm).
// "auto" picks the one that makes the first frame's figure closest to 1.7 m tall.
double guessMetresPerUnit(const BvhDocument& bvh);

struct BvhCaptureOptions {
  std::optional<double> metresPerUnit;  // default: guessMetresPerUnit
  // BVH is Y-up facing +z; the optical frame is y-down looking along +z. (x, y, z) becomes
  // (x, -y, -z) (a half turn about x, so the figure faces the camera with its left at +x), then
  // moves this far in front of the camera.
  double cameraDistance = 3.0;
};

// One track named "bvh" (role Sensor) over a joint set built from the hierarchy (End Sites are
// joints named <parent>End); joints whose names match common conventions (CMU, Daz, Mixamo)
// get their anatomical landmark so they map onto the Kinect sets.
Result<Capture> bvhToCapture(const BvhDocument& bvh, const BvhCaptureOptions& options,
                             std::string name);

// The landmark each joint of a hierarchy stands for (Other where none), from its name and the
// names around it: CMU's LeftShoulder is a clavicle when a LeftArm exists, Daz's lShoulder is
// the shoulder joint itself.
std::vector<Anatomy> bvhAnatomies(const std::vector<std::string>& jointNames);

}  // namespace segue::plugins
