#pragma once
// C3D, the file optical motion-capture systems (Vicon, Qualisys, Optotrak, ...) write: a header
// block, a parameter section of groups and parameters, then per frame each marker's x, y, z
// and residual word, then the frame's analog samples (skipped). Intel, DEC and MIPS processor
// formats; integer (scaled) and float storage. The markers become a skeleton track whose joints
// are the labels; Plug-in Gait labels also give a Kinect-v1 skeleton of landmarks (see
// plugInGaitSkeleton), so that DistPose's feature points work on marker data.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "segue/capture/Capture.h"
#include "segue/util/Status.h"

namespace segue::plugins {

struct C3dOptions {
  bool keepTruncated = false;   // read the complete frames of a file cut short
  double metresPerUnit = 0.0;   // 0: from POINT:UNITS (mm, cm, m)
  double cameraDistance = 3.0;  // metres the markers' centre is placed in front of the camera
};

struct C3dTrial {
  std::string processor;  // "Intel", "DEC", "MIPS"
  bool floatStorage = false;
  std::vector<std::string> labels;
  double rate = 0.0;
  std::int64_t firstFrame = 1;
  std::int64_t declaredFrames = 0;
  std::int64_t frames = 0;              // frames read (fewer than declared only with keepTruncated)
  std::string units;                    // POINT:UNITS as written ("mm")
  std::string rightAxis = "+X";         // POINT:X_SCREEN
  std::string upAxis = "+Z";            // POINT:Y_SCREEN
  std::vector<Eigen::Vector3f> points;  // frames x labels, file units, the lab's axes
  std::vector<std::uint8_t> measured;   // frames x labels: 1 where the residual says measured
  std::vector<float> residuals;         // frames x labels, file units (-1 where not measured)
};

// `sourceName` names the file in messages.
Result<C3dTrial> parseC3d(std::span<const std::uint8_t> bytes, const std::string& sourceName,
                          const C3dOptions& options = {});
Result<C3dTrial> readC3d(const std::filesystem::path& file, const C3dOptions& options = {});

// The trial in Segue's conventions: metres, the camera optical frame (the lab's up axis becomes
// -y, its floor 1 m below the camera, the markers' centre `cameraDistance` ahead). Tracks:
// "markers" (a root at the markers' centroid, each marker a joint under it), and with
// Plug-in Gait labels "landmarks" (Kinect v1 joints from marker means), which is then the
// sensor track.
Result<Capture> c3dToCapture(const C3dTrial& trial, const std::string& name,
                             const C3dOptions& options = {}, const std::string& sourceName = {});

// Kinect v1 joints from Plug-in Gait markers (labels matched without a "Subject:" prefix,
// case-insensitive): for each Kinect joint, the indices of the markers whose mean it is (empty
// when the labels lack them). HipCenter = mean(LASI, RASI, LPSI, RPSI), Head = mean of the four
// head markers, Wrist = mean(WRA, WRB), Hand = FIN, Hip = mean(ASI, PSI) of its side (a rough
// hip centre), Knee = KNE, Ankle = ANK, Foot = TOE, Spine = mean(T10, STRN), ShoulderCenter =
// mean(C7, CLAV), Shoulder = SHO, Elbow = ELB.
std::vector<std::vector<int>> plugInGaitSkeleton(const std::vector<std::string>& labels);

}  // namespace segue::plugins
