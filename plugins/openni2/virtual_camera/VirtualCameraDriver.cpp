// An OpenNI2 device driver that plays a Segue capture as a live depth camera, so that the live
// path (device list, open, stream, openni::Recorder) runs through the real OpenNI2 library
// without hardware. OpenNI2 loads it from its driver folder (OpenNI2/Drivers beside
// libOpenNI2.so); docs/plugins.md says how to set that up.
//
// The capture to play: SEGUE_VIRTUAL_CAMERA=<capture folder> announces it as a device at
// start-up, with the URI "segue-virtual://<capture folder>"; any such URI can also be opened
// directly. Frames come at the capture's rate and start again after the last one, as a live
// camera never ends. Depth is 1 mm per unit; the field of view comes from the intrinsics.

#include <Driver/OniDriverAPI.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "segue/capture/NativeFormat.h"

// OniDriverAPI.h's export macro allocates the driver with OpenNI's internal XN_NEW/XN_DELETE,
// which the public headers do not define.
#ifndef XN_NEW
#define XN_NEW(type, arg) new type(arg)
#endif
#ifndef XN_DELETE
#define XN_DELETE(pointer) delete (pointer)
#endif

namespace {

constexpr const char* kUriPrefix = "segue-virtual://";

bool hasVirtualPrefix(const char* uri) {
  return uri != nullptr && std::strncmp(uri, kUriPrefix, std::strlen(kUriPrefix)) == 0;
}

std::string capturePathOf(const char* uri) {
  return std::string(uri + std::strlen(kUriPrefix));
}

// The capture behind one device; read once when the device opens.
struct PlayedCapture {
  std::shared_ptr<segue::Capture> capture;
  segue::Intrinsics intrinsics;
  int fps = 30;

  // The one video mode the device has: the capture's own, 1 mm depth.
  OniVideoMode videoMode() const {
    OniVideoMode mode{};
    mode.pixelFormat = ONI_PIXEL_FORMAT_DEPTH_1_MM;
    mode.resolutionX = intrinsics.width;
    mode.resolutionY = intrinsics.height;
    mode.fps = fps;
    return mode;
  }
};

class DepthStream final : public oni::driver::StreamBase {
 public:
  explicit DepthStream(std::shared_ptr<const PlayedCapture> played)
      : played_(std::move(played)), mode_(played_->videoMode()) {}
  ~DepthStream() override { stop(); }

  OniStatus start() override {
    if (running_.exchange(true)) return ONI_STATUS_OK;
    worker_ = std::thread([this] { run(); });
    return ONI_STATUS_OK;
  }
  void stop() override {
    running_ = false;
    if (worker_.joinable()) worker_.join();
  }

  OniBool isPropertySupported(int id) override {
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE:
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV:
      case ONI_STREAM_PROPERTY_VERTICAL_FOV:
      case ONI_STREAM_PROPERTY_MAX_VALUE:
      case ONI_STREAM_PROPERTY_MIN_VALUE:
      case ONI_STREAM_PROPERTY_STRIDE:
      case ONI_STREAM_PROPERTY_MIRRORING:
      case ONI_STREAM_PROPERTY_CROPPING:
        return TRUE;
      default:
        return FALSE;
    }
  }

  OniStatus getProperty(int id, void* data, int* size) override {
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE:
        return copyOut(mode_, data, size);
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV:
        return copyOut(fieldOfView(played_->intrinsics.width, played_->intrinsics.fx), data, size);
      case ONI_STREAM_PROPERTY_VERTICAL_FOV:
        return copyOut(fieldOfView(played_->intrinsics.height, played_->intrinsics.fy), data, size);
      case ONI_STREAM_PROPERTY_MAX_VALUE:
        return copyOut(int{10000}, data, size);
      case ONI_STREAM_PROPERTY_MIN_VALUE:
        return copyOut(int{0}, data, size);
      case ONI_STREAM_PROPERTY_STRIDE:
        return copyOut(int{mode_.resolutionX * 2}, data, size);
      case ONI_STREAM_PROPERTY_MIRRORING:
        return copyOut(OniBool{FALSE}, data, size);
      case ONI_STREAM_PROPERTY_CROPPING: {
        OniCropping cropping{};
        cropping.enabled = FALSE;
        return copyOut(cropping, data, size);
      }
      default:
        return ONI_STATUS_NOT_SUPPORTED;
    }
  }

  OniStatus setProperty(int id, const void* data, int size) override {
    if (id == ONI_STREAM_PROPERTY_VIDEO_MODE && size == sizeof(OniVideoMode)) {
      // Only the capture's own mode exists: a request for it succeeds, anything else fails.
      const auto* asked = static_cast<const OniVideoMode*>(data);
      const bool same = asked->pixelFormat == mode_.pixelFormat &&
                        asked->resolutionX == mode_.resolutionX &&
                        asked->resolutionY == mode_.resolutionY && asked->fps == mode_.fps;
      return same ? ONI_STATUS_OK : ONI_STATUS_NOT_SUPPORTED;
    }
    if (id == ONI_STREAM_PROPERTY_MIRRORING && size == sizeof(OniBool)) {
      return *static_cast<const OniBool*>(data) == FALSE ? ONI_STATUS_OK : ONI_STATUS_NOT_SUPPORTED;
    }
    return ONI_STATUS_NOT_SUPPORTED;
  }

 private:
  template <typename T>
  static OniStatus copyOut(const T& value, void* data, int* size) {
    if (*size < static_cast<int>(sizeof(T))) return ONI_STATUS_BAD_PARAMETER;
    std::memcpy(data, &value, sizeof(T));
    *size = sizeof(T);
    return ONI_STATUS_OK;
  }
  static float fieldOfView(int pixels, double focal) {
    return static_cast<float>(2.0 * std::atan(0.5 * pixels / focal));
  }

  void run() {
    const segue::Capture& capture = *played_->capture;
    const std::int64_t frames = capture.frameCount();
    const auto period = std::chrono::microseconds(1000000 / std::max(1, mode_.fps));
    auto due = std::chrono::steady_clock::now();
    int index = 0;
    for (std::int64_t f = 0; running_; f = (f + 1) % frames) {
      auto depth = capture.depthFrame(f);
      std::this_thread::sleep_until(due);
      due += period;
      if (!running_) break;
      OniFrame* frame = getServices().acquireFrame();
      if (frame == nullptr) continue;
      ++index;
      const std::size_t bytes = static_cast<std::size_t>(mode_.resolutionX) *
                                static_cast<std::size_t>(mode_.resolutionY) * 2;
      if (depth && (*depth)->millimetres().size() * 2 == bytes) {
        std::memcpy(frame->data, (*depth)->millimetres().data(), bytes);
      } else {
        std::memset(frame->data, 0, bytes);  // an unreadable frame arrives empty, as a drop
      }
      frame->dataSize = static_cast<int>(bytes);
      frame->frameIndex = index;
      frame->timestamp =
          static_cast<std::uint64_t>(index) * static_cast<std::uint64_t>(period.count());
      frame->videoMode = mode_;
      frame->width = mode_.resolutionX;
      frame->height = mode_.resolutionY;
      frame->croppingEnabled = FALSE;
      frame->cropOriginX = 0;
      frame->cropOriginY = 0;
      frame->stride = mode_.resolutionX * 2;
      frame->sensorType = ONI_SENSOR_DEPTH;
      raiseNewFrame(frame);
      getServices().releaseFrame(frame);
    }
  }

  std::shared_ptr<const PlayedCapture> played_;
  OniVideoMode mode_{};
  std::atomic<bool> running_{false};
  std::thread worker_;
};

class VirtualDevice final : public oni::driver::DeviceBase {
 public:
  explicit VirtualDevice(std::shared_ptr<const PlayedCapture> played)
      : played_(std::move(played)), mode_(played_->videoMode()) {
    sensor_.sensorType = ONI_SENSOR_DEPTH;
    sensor_.numSupportedVideoModes = 1;
    sensor_.pSupportedVideoModes = &mode_;
  }

  OniStatus getSensorInfoList(OniSensorInfo** sensors, int* count) override {
    *sensors = &sensor_;
    *count = 1;
    return ONI_STATUS_OK;
  }
  oni::driver::StreamBase* createStream(OniSensorType type) override {
    if (type != ONI_SENSOR_DEPTH) return nullptr;
    return new DepthStream(played_);
  }
  void destroyStream(oni::driver::StreamBase* stream) override { delete stream; }

 private:
  std::shared_ptr<const PlayedCapture> played_;
  OniVideoMode mode_{};
  OniSensorInfo sensor_{};
};

class VirtualCameraDriver final : public oni::driver::DriverBase {
 public:
  explicit VirtualCameraDriver(OniDriverServices* services) : DriverBase(services) {}

  OniStatus initialize(oni::driver::DeviceConnectedCallback connected,
                       oni::driver::DeviceDisconnectedCallback disconnected,
                       oni::driver::DeviceStateChangedCallback stateChanged,
                       void* cookie) override {
    const OniStatus status = DriverBase::initialize(connected, disconnected, stateChanged, cookie);
    if (status != ONI_STATUS_OK) return status;
    if (const char* path = std::getenv("SEGUE_VIRTUAL_CAMERA"); path != nullptr && *path != 0) {
      announce(std::string(kUriPrefix) + path);
    }
    return ONI_STATUS_OK;
  }

  OniStatus tryDevice(const char* uri) override {
    if (!hasVirtualPrefix(uri)) return ONI_STATUS_ERROR;
    if (!segue::isNativeCapture(capturePathOf(uri))) return ONI_STATUS_ERROR;
    announce(uri);
    return ONI_STATUS_OK;
  }

  oni::driver::DeviceBase* deviceOpen(const char* uri, const char* /*mode*/) override {
    if (!hasVirtualPrefix(uri)) return nullptr;
    auto capture = segue::readNativeCapture(capturePathOf(uri));
    if (!capture) {
      getServices().errorLoggerAppend("segue virtual camera: %s",
                                      capture.status().describe().c_str());
      return nullptr;
    }
    auto intrinsics = capture->intrinsics();
    if (!intrinsics || capture->frameCount() == 0) {
      getServices().errorLoggerAppend("segue virtual camera: capture '%s' has no depth frames",
                                      capturePathOf(uri).c_str());
      return nullptr;
    }
    auto played = std::make_shared<PlayedCapture>();
    played->intrinsics = *intrinsics;
    played->fps = std::max(1, static_cast<int>(std::lround(capture->fps())));
    played->capture = std::make_shared<segue::Capture>(std::move(capture).value());
    return new VirtualDevice(std::move(played));
  }
  void deviceClose(oni::driver::DeviceBase* device) override { delete device; }
  void shutdown() override {}

 private:
  // OpenNI2 keeps the device list from these announcements; each URI is announced once.
  void announce(const std::string& uri) {
    std::lock_guard lock(mutex_);
    for (const std::string& known : announced_) {
      if (known == uri) return;
    }
    announced_.push_back(uri);
    OniDeviceInfo info{};
    std::snprintf(info.uri, sizeof(info.uri), "%s", uri.c_str());
    std::snprintf(info.vendor, sizeof(info.vendor), "Segue");
    std::snprintf(info.name, sizeof(info.name), "Virtual camera");
    deviceConnected(&info);
  }

  std::mutex mutex_;
  std::vector<std::string> announced_;
};

}  // namespace

ONI_EXPORT_DRIVER(VirtualCameraDriver)
