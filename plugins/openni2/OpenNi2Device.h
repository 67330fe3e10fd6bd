#pragma once
// Live OpenNI2 devices: list them, stream depth (and colour) frames for a preview, record them
// into a capture, optionally writing an .oni file through openni::Recorder at the same time.
// OpenNI2 is initialised once per process and never shut down: some drivers (the Dummy
// device) do not join their threads on stop, and OpenNI::shutdown() can then hang.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "segue/capture/Capture.h"

namespace segue::plugins {

struct OpenNi2DeviceInfo {
  std::string uri;
  std::string name;
  std::string vendor;
};

// Connected devices. OpenNI2's Dummy device is not listed (it is opened by its URI "Dummy").
Result<std::vector<OpenNi2DeviceInfo>> listOpenNi2Devices();

// One depth frame of a live device and the newest colour frame that arrived before it (empty
// when the device has no colour stream or it is not used).
struct LiveFrame {
  DepthFrame depth;
  ColourFrame colour;
  std::uint64_t timestampMicroseconds = 0;  // the device's clock, of the depth frame
};

// An open device with its depth stream (1 mm or 100 um) and, when asked for and present, its
// colour stream, both started. Closing (the destructor) stops and releases everything.
class OpenNi2Stream {
 public:
  // `uri`: one of listOpenNi2Devices, "Dummy", or empty for any device.
  // `registration`: ask the device to register its depth to its colour camera (an error when
  // it cannot); otherwise its setting is left as it is.
  static Result<std::unique_ptr<OpenNi2Stream>> open(const std::string& uri, bool colour,
                                                     bool registration = false);
  ~OpenNi2Stream();
  OpenNi2Stream(const OpenNi2Stream&) = delete;
  OpenNi2Stream& operator=(const OpenNi2Stream&) = delete;

  const Intrinsics& intrinsics() const { return intrinsics_; }
  double fps() const { return fps_; }
  bool hasColour() const;
  // The device registers its depth to its colour camera (see Capture::setColourSource).
  bool colourRegistered() const { return registered_; }
  // Also write every frame from now on to an .oni file through openni::Recorder.
  Status recordTo(const std::filesystem::path& oniFile);
  // The next depth frame; an error when none comes within the timeout.
  Result<LiveFrame> next(int timeoutMilliseconds);

 private:
  struct Handles;
  explicit OpenNi2Stream(std::unique_ptr<Handles> handles);
  std::unique_ptr<Handles> handles_;
  Intrinsics intrinsics_;
  double fps_ = 30.0;
  bool registered_ = false;
  ColourFrame latestColour_;
};

struct LiveRecordingOptions {
  std::int64_t frames = 30;
  std::optional<std::filesystem::path> oniFile;  // also record through openni::Recorder
  int frameTimeoutMilliseconds = 2000;           // a device that stops sending is an error
  bool colour = true;         // also record the colour stream when the device has one
  bool registration = false;  // ask the device to register depth to colour (OpenNi2Stream)
};

// Opens the device, records `frames` depth frames (each with the newest colour frame before
// it) and returns them as a capture with intrinsics from the depth stream's field of view.
// Save it with writeNativeCapture for the native format.
Result<Capture> recordOpenNi2Device(const std::string& uri, const LiveRecordingOptions& options);

}  // namespace segue::plugins
