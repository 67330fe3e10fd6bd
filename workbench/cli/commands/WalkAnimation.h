#pragma once
// The captured person played along a stitched walk (segue graph --animate, segue animate): the
// clips' person clouds bound to their skeletons, posed at the seams, written as a PLY sequence
// with a JSON report of seam jumps (against the walk's own within-clip motion and the naive
// cut) and, for synthetic captures whose recipe is found, of the distance to the true body.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "CaptureInputs.h"
#include "segue/analysis/GraphWalk.h"
#include "segue/cloud/PersonSegmenter.h"
#include "segue/skinning/WalkClouds.h"

namespace segue::cli {

struct WalkAnimationOptions {
  std::string folder;  // output: frame_NNNNNN.ply and report.json; empty: no animation
  bool pose = true;    // false: the naive cut
  std::string blend = "none";
  std::string skinning = "dqs";
  bool stretchBones = false;  // limb bones take the smoothed skeleton's lengths
  double poseSmoothingFrames = kDefaultPoseSmoothingFrames;
  std::string video;           // an .ogv of the clouds from an orbiting camera; empty: none
  std::string pngFolder;       // a PNG per frame from the same camera; empty: none
  double orbitDegrees = 90.0;  // the camera's turn over the video
  bool videoByDepth = false;   // the video and PNGs by depth even where colour is registered
  std::string recipe;  // synthetic recipe for the truth; empty: recipe.json beside the session
  PersonSegmenterOptions segmentation;
  bool noCache = false;
  bool quiet = false;
};

void addWalkAnimationFlags(CLI::App* app, WalkAnimationOptions& options, bool withFolder);
Status validate(const WalkAnimationOptions& options);

struct WalkAnimationClip {
  std::string name;  // the graph's clip name
  LoadedCapture entry;
  const SkeletonTrack* track = nullptr;  // the track the graph was built on
};

// The walk is stitched again from the clips' tracks smoothed over time, with `stitch`'s smoothing;
// `inputs` are the command's inputs (to find a session's recipe). Returns an exit code.
int runWalkAnimation(const WalkAnimationOptions& options, const std::vector<std::string>& inputs,
                     const GraphWalk& walk, const MotionGraph& graph, const StitchOptions& stitch,
                     const std::vector<WalkAnimationClip>& clips);

}  // namespace segue::cli
