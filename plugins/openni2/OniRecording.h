#pragma once
// The ONI container as OpenNI2's Recorder writes it: a 24-byte file header ("NI10", version,
// largest timestamp, largest node id), then records, each a 28-byte header ("NIR\0", type, node
// id, size of header + fields, payload size, undo position) followed by its fields and payload.
// Segue indexes every frame record once at open, so any frame is read with one file seek.
//
// OpenNI2's own player (libOniFile) cannot be used for playback with the Debian build of
// OpenNI2 2.2.0.33: it delivers no frames and its seek crashes (upstream issue OpenNI/OpenNI2#51,
// optimised builds). Recording still goes through openni::Recorder (OpenNi2Device.h).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "segue/capture/ColourFrame.h"
#include "segue/capture/DepthFrame.h"
#include "segue/util/Status.h"

namespace segue::plugins {

enum class OniStreamKind : std::uint8_t { Depth, Colour, Infrared, Other };

struct OniFrameRecord {
  std::uint64_t payloadOffset = 0;  // file offset of the compressed frame
  std::uint32_t payloadSize = 0;
  std::uint64_t timestampMicroseconds = 0;
  std::uint32_t frameId = 0;  // the recorder's frame number (1-based)
};

struct OniStream {
  std::uint32_t nodeId = 0;
  std::string name;
  OniStreamKind kind = OniStreamKind::Other;
  std::string codec;  // "16zT" (depth, lossless), "NONE" (raw), "JPEG" (lossy colour)
  int width = 0;
  int height = 0;
  int fps = 0;
  // OpenNI2 PixelFormat: 100 depth 1 mm, 101 depth 100 um; 200 RGB888, 201 YUV422 (UYVY),
  // 202 GRAY8, 203 GRAY16, 204 JPEG, 205 YUYV.
  int pixelFormat = 0;
  double horizontalFov = 0.0;  // radians; 0 when the device did not say
  double verticalFov = 0.0;
  std::vector<OniFrameRecord> frames;
};

struct OniRecording {
  std::filesystem::path file;
  std::vector<OniStream> streams;
  const OniStream* depth() const;   // the first depth stream, or null
  const OniStream* colour() const;  // the first colour stream with frames, or null
};

// Reads the headers of every record (not the frame payloads). Sizes are checked against the
// file's length; a record that does not fit is reported with its offset.
Result<OniRecording> scanOniFile(const std::filesystem::path& file);

// Frame `index` (0-based, in recorded order) of a depth stream, in millimetres.
Result<DepthFrame> readOniDepthFrame(const OniRecording& recording, const OniStream& stream,
                                     std::int64_t index, const Intrinsics& intrinsics);

// The compressed bytes of one frame record, read with one seek.
Result<std::vector<std::uint8_t>> readOniPayload(const OniRecording& recording,
                                                 const OniFrameRecord& record,
                                                 const Location& where);

// Frame `index` (0-based, in recorded order) of a colour stream, as 8-bit RGB: raw RGB888,
// YUV422 (UYVY or YUYV) and 8-bit grey frames, and JPEG-compressed ones (a recorder that was
// allowed lossy compression).
Result<ColourFrame> readOniColourFrame(const OniRecording& recording, const OniStream& stream,
                                       std::int64_t index);

// One colour frame as a device or a recording delivers it: JPEG, or raw in an OpenNI2 pixel
// format (RGB888, YUV422, YUYV, GRAY8), converted to RGB.
Result<ColourFrame> decodeColourFrame(std::span<const std::uint8_t> data, bool jpeg,
                                      int pixelFormat, int width, int height);

// For each frame of the depth stream, the colour frame recorded nearest to it in time (the
// two streams of a device are not locked to each other and either may drop frames).
std::vector<std::int64_t> colourFrameForEachDepthFrame(const OniStream& depth,
                                                       const OniStream& colour);

// The depth codec "16zT": a table of the distinct values, then table indices coded as
// differences (nibbles), escapes and zero runs. `pixels` values are expected exactly.
Status decodeDepth16zWithTable(const std::uint8_t* data, std::size_t size,
                               std::vector<std::uint16_t>& out, std::size_t pixels);

// Pinhole intrinsics from a stream's field of view (as OpenNI2's own coordinate converter:
// fx = width / (2 tan(hfov / 2)), cx = width / 2). A stream with no field of view gets the
// Kinect v1's (58.5 x 45.6 degrees).
Intrinsics intrinsicsFromFieldOfView(int width, int height, double horizontalFov,
                                     double verticalFov);

}  // namespace segue::plugins
