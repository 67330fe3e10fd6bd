#pragma once
// Depth captures stored as one image file per frame:
//  - raw: headerless uint16 little-endian frames of a given width and height, millimetres
//    (the Skeltrack test frames);
//  - PNG: 16-bit greyscale PNGs with an intrinsics file and a depth scale (TUM RGB-D stores
//    5000 units per metre), with a TUM sequence's colour images when it has them.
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

// A TUM RGB-D frame list (depth.txt, rgb.txt): "<timestamp> <file>" lines, '#' comments,
// timestamps in seconds and increasing, files relative to the list's folder.
struct TimedFrames {
  std::vector<std::filesystem::path> files;
  std::vector<double> seconds;
  double fps() const;  // the list's mean rate; 0 with fewer than two frames
};
Result<TimedFrames> readTumFrameList(const std::filesystem::path& list);

// A TUM sequence's colour images (rgb.txt) as the capture's colour stream: each depth frame
// gets the image nearest in time (the two streams run on their own clocks). TUM's images are
// registered to the depth by the driver that recorded them and have the depth's size. Every
// listed image must exist and the first is read now, so a missing one, or one of another size
// or kind, is an error naming its file.
Status attachTumColour(Capture& capture, const TimedFrames& depth, const TimedFrames& colour);

// One raw frame (also used by the fuzz target).
Result<DepthFrame> readRawDepth(const std::filesystem::path& file, const Intrinsics& intrinsics);

}  // namespace segue::plugins
