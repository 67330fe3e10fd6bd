#pragma once
// Segue's native capture format, version 1 (docs/native-format.md): a folder holding
// capture.json, depth/000000.png ... (16-bit PNG, millimetres), optionally colour/000000.png ...
// (8-bit RGB PNG) and one CSV per skeleton track.

#include <filesystem>

#include "segue/capture/Capture.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

inline constexpr int kNativeFormatVersion = 1;

struct NativeWriteOptions {
  int pngCompressionLevel = 3;  // zlib level 0-9: 3 is near 9's size at a fraction of its time
  bool overwrite = false;       // replace an existing capture folder
};

// Writes every stream of `capture`. Depth frames are pulled one at a time from its depth
// source, so captures larger than memory can be written. The folder appears complete or not at
// all: everything is written to a sibling temporary folder that is renamed at the end.
Status writeNativeCapture(const Capture& capture, const std::filesystem::path& folder,
                          const NativeWriteOptions& options = {},
                          const ProgressReporter& progress = {});

// Reads capture.json and the tracks; depth frames are read lazily from depth/. Every problem
// is reported with the file, line or frame, and what was expected.
Result<Capture> readNativeCapture(const std::filesystem::path& folder,
                                  std::size_t cacheBytes = Capture::kDefaultCacheBytes);

// One skeleton track on its own, as the CSV a native capture holds for it (a stitched walk, a
// re-estimated track). Appears complete or not at all; refuses what the format cannot hold
// exactly (non-finite positions, joint names with commas, quotes or line breaks).
Status exportTrackCsv(const SkeletonTrack& track, const std::filesystem::path& file);

// True when `folder` looks like a native capture (holds capture.json).
bool isNativeCapture(const std::filesystem::path& folder);

// One 16-bit greyscale PNG in millimetres. Rejects other bit depths and colour types.
Result<DepthFrame> readDepthPng(const std::filesystem::path& file, const Intrinsics& intrinsics);
Status writeDepthPng(const DepthFrame& frame, const std::filesystem::path& file,
                     int compressionLevel = 3);

// One 8-bit RGB PNG of exactly width x height pixels.
Result<ColourFrame> readColourPng(const std::filesystem::path& file, int width, int height);
Status writeColourPng(const ColourFrame& frame, const std::filesystem::path& file,
                      int compressionLevel = 3);

}  // namespace segue
