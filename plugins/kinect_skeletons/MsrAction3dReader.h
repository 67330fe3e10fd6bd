#pragma once
// MSR Action3D skeletons (Li, Zhang, Liu, CVPR workshops 2010): aAA_sSS_eEE_skeleton3D.txt,
// one line per joint "x y z c", 20 lines a frame, frames one after another. x, y, z are metres
// in Kinect SDK skeleton space (+x to the sensor's left, +y up, +z away from the sensor); c is
// the tracker's confidence in [0, 1]. The joints are NOT in the Kinect SDK's order (what the
// data show, docs/plugins.md): ShoulderLeft, ShoulderRight, ShoulderCenter, Spine, HipLeft,
// HipRight, HipCenter, ElbowLeft, ElbowRight, WristLeft, WristRight, HandLeft, HandRight,
// KneeLeft, KneeRight, AnkleLeft, AnkleRight, FootLeft, FootRight, Head.

#include <filesystem>
#include <string>

#include "segue/capture/Capture.h"

namespace segue::plugins {

inline constexpr int kMsrAction3dJoints = 20;
inline constexpr double kMsrAction3dFps = 15.0;  // the recording's rate; the file stores none

struct MsrAction3dOptions {
  double fps = kMsrAction3dFps;
  // false: every joint with a position is Tracked (c still its confidence), for tools that
  // take tracked joints only, such as a rig's rest lengths: the files' centre line is c = 0 in
  // nearly every frame.
  bool zeroConfidenceInferred = true;
};

// One Kinect v1 sensor track ("sensor"), frames 1 / fps apart from 0 s, joints reordered to
// JointSet::kinectV1() by name and converted to the optical frame. Confidence c is kept; a
// joint is Tracked where c > 0 and Inferred where c = 0 (the tracker still placed it; see
// zeroConfidenceInferred), and NotTracked only at (0, 0, 0), which no body joint can be. Every
// problem is a Status naming the file and line; nothing is returned half-read.
Result<Capture> readMsrAction3d(const std::filesystem::path& file,
                                const MsrAction3dOptions& options = {});

// "a01_s01_e01" from ".../a01_s01_e01_skeleton3D.txt"; empty when the name lacks the suffix.
std::string msrAction3dSequenceName(const std::filesystem::path& file);

// Whether the file name ends in "_skeleton3D.txt" (any case): the data set's name for these.
bool hasMsrAction3dName(const std::filesystem::path& file);

}  // namespace segue::plugins
