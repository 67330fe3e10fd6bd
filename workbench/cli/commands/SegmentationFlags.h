#pragma once
// Command-line flags of person segmentation, shared by segment, reestimate and fit.

#include <CLI/CLI.hpp>

#include <Eigen/Core>
#include <sstream>
#include <string>

#include "segue/cloud/PersonSegmenter.h"
#include "segue/util/Status.h"

namespace segue::cli {

// A --seed point: "x,y,z" in metres, camera frame.
inline Result<Eigen::Vector3f> parseSeedPoint(const std::string& text) {
  std::istringstream in(text);
  Eigen::Vector3f seed;
  char comma1 = 0, comma2 = 0;
  if (!(in >> seed.x() >> comma1 >> seed.y() >> comma2 >> seed.z()) || comma1 != ',' ||
      comma2 != ',' || !seed.allFinite()) {
    return Status(StatusCode::InvalidArgument,
                  "--seed must be x,y,z in metres, got '" + text + "'");
  }
  return seed;
}

inline void addSegmentationFlags(CLI::App* app, PersonSegmenterOptions& options) {
  app->add_option("--leaf", options.voxelLeafMetres,
                  "Voxel leaf of the person cloud, metres (0: none)")
      ->capture_default_str();
  app->add_option("--max-depth", options.maxDepthMetres, "Drop readings farther than this, metres")
      ->capture_default_str();
  app->add_option("--stride", options.pixelStride, "Use every n-th depth pixel in u and v")
      ->capture_default_str();
  app->add_option("--cluster-tolerance", options.clusterToleranceMetres,
                  "Euclidean clustering distance, metres")
      ->capture_default_str();
  app->add_flag("!--keep-floor", options.removeFloor, "Do not remove the floor plane");
  app->add_flag("!--keep-wall", options.removeWall, "Do not remove a wall plane");
  app->add_flag("--split-people", options.splitPeople,
                "Split clusters of people standing close at their heads");
  app->add_flag("--skip-unreadable", options.skipUnreadableFrames,
                "A depth frame that cannot be read is counted and left without a person instead "
                "of stopping with its error");
}

}  // namespace segue::cli
