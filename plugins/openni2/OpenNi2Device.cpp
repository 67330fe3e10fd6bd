#include "OpenNi2Device.h"

#include <OpenNI.h>

#include <mutex>

#include "OniRecording.h"

namespace segue::plugins {
namespace {

Status initialiseOnce() {
  static std::once_flag once;
  static openni::Status result = openni::STATUS_OK;
  static std::string error;
  std::call_once(once, [] {
    result = openni::OpenNI::initialize();
    if (result != openni::STATUS_OK) error = openni::OpenNI::getExtendedError();
  });
  if (result != openni::STATUS_OK) {
    return Status(StatusCode::IoError, "OpenNI2 did not initialise: " + error);
  }
  return Status::ok();
}

std::string lastError() {
  return openni::OpenNI::getExtendedError();
}

}  // namespace

Result<std::vector<OpenNi2DeviceInfo>> listOpenNi2Devices() {
  SEGUE_RETURN_IF_ERROR(initialiseOnce());
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  std::vector<OpenNi2DeviceInfo> result;
  for (int i = 0; i < devices.getSize(); ++i) {
    result.push_back({devices[i].getUri(), devices[i].getName(), devices[i].getVendor()});
  }
  return result;
}

Result<Capture> recordOpenNi2Device(const std::string& uri, const LiveRecordingOptions& options) {
  const Location where{.file = uri.empty() ? std::string("any OpenNI2 device") : uri};
  if (options.frames < 1 || options.frames > 1000000) {
    return Status(StatusCode::InvalidArgument, "frames must be 1..1000000", where);
  }
  SEGUE_RETURN_IF_ERROR(initialiseOnce());
  openni::Device device;
  if (device.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) != openni::STATUS_OK) {
    return Status(StatusCode::NotFound, "cannot open the device: " + lastError(), where);
  }
  openni::VideoStream depth;
  if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    device.close();
    return Status(StatusCode::Unsupported, "device has no depth stream: " + lastError(), where);
  }
  const openni::VideoMode mode = depth.getVideoMode();
  const int width = mode.getResolutionX(), height = mode.getResolutionY();
  const openni::PixelFormat format = mode.getPixelFormat();
  const bool millimetres = format == openni::PIXEL_FORMAT_DEPTH_1_MM;
  if (!millimetres && format != openni::PIXEL_FORMAT_DEPTH_100_UM) {
    depth.destroy();
    device.close();
    return Status(StatusCode::Unsupported, "depth pixel format is not 1 mm or 100 um", where);
  }
  const Intrinsics intrinsics = intrinsicsFromFieldOfView(
      width, height, depth.getHorizontalFieldOfView(), depth.getVerticalFieldOfView());
  const auto cleanUp = [&](openni::Recorder* recorder) {
    if (recorder != nullptr && recorder->isValid()) {
      recorder->stop();
      recorder->destroy();
    }
    depth.stop();
    depth.destroy();
    device.close();
  };
  if (depth.start() != openni::STATUS_OK) {
    cleanUp(nullptr);
    return Status(StatusCode::IoError, "depth stream did not start: " + lastError(), where);
  }
  openni::Recorder recorder;
  if (options.oniFile) {
    if (recorder.create(options.oniFile->c_str()) != openni::STATUS_OK ||
        recorder.attach(depth, false) != openni::STATUS_OK ||
        recorder.start() != openni::STATUS_OK) {
      cleanUp(&recorder);
      return Status(StatusCode::IoError,
                    "cannot record to " + options.oniFile->string() + ": " + lastError(), where);
    }
  }

  std::vector<DepthFrame> frames;
  frames.reserve(static_cast<std::size_t>(options.frames));
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  for (std::int64_t f = 0; f < options.frames; ++f) {
    openni::VideoStream* streams[] = {&depth};
    int ready = -1;
    if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, options.frameTimeoutMilliseconds) !=
        openni::STATUS_OK) {
      cleanUp(&recorder);
      return Status(StatusCode::IoError, "no depth frame within the timeout",
                    Location{.file = where.file, .frame = f});
    }
    openni::VideoFrameRef frame;
    if (depth.readFrame(&frame) != openni::STATUS_OK || frame.getWidth() != width ||
        frame.getHeight() != height ||
        static_cast<std::size_t>(frame.getDataSize()) < pixels * 2U) {
      cleanUp(&recorder);
      return Status(StatusCode::Malformed, "depth frame has an unexpected size",
                    Location{.file = where.file, .frame = f});
    }
    const auto* data = static_cast<const std::uint16_t*>(frame.getData());
    std::vector<std::uint16_t> values(data, data + pixels);
    if (!millimetres) {
      for (std::uint16_t& value : values)
        value = static_cast<std::uint16_t>(value / 10U);
    }
    frames.emplace_back(intrinsics, std::move(values));
  }
  cleanUp(&recorder);

  const double fps = mode.getFps() > 0 ? mode.getFps() : 30.0;
  Capture capture(uri.empty() ? "openni2" : uri, fps);
  capture.setDepthSource(std::make_shared<InMemoryDepthSource>(intrinsics, std::move(frames)));
  return capture;
}

}  // namespace segue::plugins
