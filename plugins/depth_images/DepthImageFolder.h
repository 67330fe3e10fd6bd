#pragma once
// Depth captures stored as one image file per frame:
//  - raw: headerless uint16 little-endian frames of a given width and height, millimetres
//    (the Skeltrack test frames);
//  - PNG: 16-bit greyscale PNGs with an intrinsics file and a depth scale (TUM RGB-D stores
//    5000 units per metre).
// Frames are read lazily; every file's presence (and, for raw, size) is checked at open.

#include <filesystem>
#include <vector>

#include "segue/capture/Capture.h"

namespace segue::plugins {

struct DepthFolderSettings {
  Intrinsics intrinsics = Intrinsics::kinectV1();
  double unitsPerMetre = 1000.0;  // stored value / unitsPerMetre = metres
  double fps = 30.0;
};

// The files of a folder with the extension (".raw", ".png"), in natural order (numbers inside
// names compare by value: frame9 before frame10).
std::vector<std::filesystem::path> frameFiles(const std::filesystem::path& folder,
                                              const std::string& extension);
bool naturalLess(const std::string& a, const std::string& b);

// Reads an intrinsics file: lines "<key> <value>" with keys width height fx fy cx cy
// depth_scale (units per metre) fps; '#' starts a comment. Keys not given keep `base`'s values.
Result<DepthFolderSettings> readIntrinsicsFile(const std::filesystem::path& file,
                                               DepthFolderSettings base);

// `files` are frames in order. Raw: each must hold exactly width x height x 2 bytes.
Result<Capture> openRawDepthFrames(std::vector<std::filesystem::path> files,
                                   const DepthFolderSettings& settings, std::string name,
                                   std::size_t cacheBytes);
Result<Capture> openPngDepthFrames(std::vector<std::filesystem::path> files,
                                   const DepthFolderSettings& settings, std::string name,
                                   std::size_t cacheBytes);

// One raw frame (also used by the fuzz target).
Result<DepthFrame> readRawDepth(const std::filesystem::path& file, const Intrinsics& intrinsics);

}  // namespace segue::plugins
