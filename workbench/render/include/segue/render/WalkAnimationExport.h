#pragma once
// The captured person played along a motion-graph walk, written out: a binary PLY per frame, in
// the camera's colours where a capture's colour is registered to its depth, and a JSON report of
// every seam's cloud jump (against the walk's own within-clip motion and the naive cut) and, for
// synthetic captures whose recipe is known, of the distance from the true body
// (docs/cloud-animation.md). `segue animate` and the graph panel's export share it.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "segue/analysis/GraphWalk.h"
#include "segue/capture/Capture.h"
#include "segue/cloud/PersonCloudSequence.h"
#include "segue/render/AnimationExport.h"
#include "segue/render/ScenePolyData.h"
#include "segue/skinning/WalkCloudMetrics.h"
#include "segue/skinning/WalkClouds.h"
#include "segue/synth/SynthRecipe.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue::render {

// One clip of the graph as the export sees it (index: the graph's clip).
struct WalkExportClip {
  std::string name;
  const Capture* capture = nullptr;             // for its colour and its truth; null: neither
  const PersonCloudSequence* clouds = nullptr;  // the points the colours are looked up for
};

// The camera's colour of every shown point, from its source frame's registered colour image.
// The last few source frames read are kept (a seam's frames ask for two).
class WalkPointColours {
 public:
  explicit WalkPointColours(std::vector<WalkExportClip> clips) : clips_(std::move(clips)) {}
  bool hasColour(int clip) const;
  // The colour of every point of `frame` (origins name their sources); false when a source has
  // no colour (the capture has none, or its image cannot be read).
  bool colour(const WalkCloudFrame& frame, std::vector<std::array<std::uint8_t, 3>>& out);
  // The colours of a clip frame's points, as its cloud holds them; null without colour.
  const std::vector<Rgb>* ofFrame(int clip, std::int64_t frame);

 private:
  struct Entry {
    int clip = -1;
    std::int64_t frame = -1;
    std::vector<Rgb> colours;
    bool ok = false;
  };
  std::vector<WalkExportClip> clips_;
  std::vector<Entry> kept_;
};

// recipe.json in the folder of `sessionOrFolder` (a session file or folder); empty when none.
std::filesystem::path recipeBeside(const std::filesystem::path& sessionOrFolder);

// The truth at every frame of a walk of synthetic captures: the body of each capture's recipe
// entry, posed by the walk stitched from the captures' true skeletons (with `stitch`'s
// smoothing) and rendered without noise at `voxelLeafMetres`. `source` is empty, and `note`
// says why, when a clip of the walk has no truth track, recipe entry or intrinsics.
struct WalkTruth {
  TruthSource source;
  std::string note;
  explicit operator bool() const { return static_cast<bool>(source); }
};
WalkTruth walkTruth(const SynthRecipe& recipe, const std::vector<WalkExportClip>& clips,
                    const GraphWalk& walk, const MotionGraph& graph, const StitchOptions& stitch,
                    double voxelLeafMetres, std::shared_ptr<const WalkCloudAnimation> animation);

struct WalkExportSettings {
  std::filesystem::path folder;  // where the frames go
  std::string stem = "frame";    // <stem>_NNNNNN.ply
  std::filesystem::path report;  // the report (JSON); empty: no report, nothing measured
  // Fields the report starts with: what was animated and how.
  nlohmann::ordered_json about = nlohmann::ordered_json::object();
};

struct WalkExportResult {
  std::int64_t frames = 0;
  std::int64_t heldFrames = 0;
  std::int64_t colouredFrames = 0;
  bool measured = false;  // with a report: the measures below
  WalkCloudMeasures animation;
  WalkCloudMeasures naive;  // the naive cut's
  nlohmann::ordered_json report;
};

// Writes every frame of `animation` (of `walk`) and, with a report file, measures it and the naive
// cut
// (`naive`: the same walk with warp off) and writes the report. A frame with nothing to show
// and nothing earlier to hold is written empty and named in the report.
Result<WalkExportResult> exportWalkAnimation(const GraphWalk& walk,
                                             const WalkCloudAnimation& animation,
                                             const WalkCloudAnimation& naive,
                                             WalkPointColours& colours, const WalkTruth& truth,
                                             const WalkExportSettings& settings,
                                             const ProgressReporter& progress = {});

// The walk's clouds drawn one frame at a time (a video or PNGs of it), from a camera framing the
// clouds themselves that turns `orbitDegrees` about the person over the walk: in the camera's
// colours where `colours` has them for a frame's sources (null: never), else by depth.
Result<std::unique_ptr<CloudAnimationRenderer>> walkCloudRenderer(
    std::shared_ptr<const WalkCloudAnimation> animation, double orbitDegrees,
    std::shared_ptr<WalkPointColours> colours, const AnimationRenderOptions& options = {});

// The file frame `frame` is written to.
std::filesystem::path walkFramePath(const WalkExportSettings& settings, std::int64_t frame);

}  // namespace segue::render
