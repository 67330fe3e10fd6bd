#pragma once
// Live OpenNI2 devices: list them, record depth frames into a capture, optionally writing an
// .oni file through openni::Recorder at the same time. OpenNI2 is initialised once per process
// and never shut down: some drivers (the Dummy device) do not join their threads on stop, and
// OpenNI::shutdown() can then hang.

#include <filesystem>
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

struct LiveRecordingOptions {
  std::int64_t frames = 30;
  std::optional<std::filesystem::path> oniFile;  // also record through openni::Recorder
  int frameTimeoutMilliseconds = 2000;           // a device that stops sending is an error
};

// Opens the device (a URI from listOpenNi2Devices, "Dummy", or empty for any device), records
// `frames` depth frames and returns them as a capture with intrinsics from the stream's field
// of view. Save it with writeNativeCapture for the native format.
Result<Capture> recordOpenNi2Device(const std::string& uri, const LiveRecordingOptions& options);

}  // namespace segue::plugins
