#pragma once
// A range of a capture's frames written through an exporter plugin (`segue export --frames`,
// the timeline's Save range as): an exporter that writes one frame (PCD, PLY: it takes a
// `frame` option) writes one file per frame, <stem>_NNNNNN<ext> numbered as in the capture; any
// other (BVH, NumPy) writes the range as one file.

#include <filesystem>
#include <string>

#include "segue/capture/FrameRange.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/util/Progress.h"

namespace segue {

// "clouds/take.ply", frame 42 -> "clouds/take_000042.ply".
std::filesystem::path frameSequenceFile(const std::filesystem::path& out, std::int64_t frame);

// Whether the exporter writes one frame at a time.
bool exportsOneFrame(const CaptureExporter& exporter);

struct FrameExportResult {
  std::string exporter;  // the exporter's name
  std::int64_t filesWritten = 0;
};

// `track` (one of capture's, or null: the exporter's choice) is found again by name in the cut
// capture. Cancellable through `progress` between frames; a failure names the file.
Result<FrameExportResult> exportFrames(const PluginRegistry& registry, const Capture& capture,
                                       const SkeletonTrack* track, FrameRange range,
                                       const std::filesystem::path& out,
                                       const PluginOptions& options = {},
                                       const std::string& exporterName = {},
                                       const ProgressReporter& progress = {});

}  // namespace segue
