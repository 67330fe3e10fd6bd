// An OpenNI2 device driver that plays a Segue capture as a live depth camera, so that the live
// path (device list, open, stream, openni::Recorder) runs through the real OpenNI2 library
// without hardware. OpenNI2 loads it from its driver folder (OpenNI2/Drivers beside
// libOpenNI2.so); docs/plugins.md says how to set that up.
//
// The capture to play: SEGUE_VIRTUAL_CAMERA=<capture folder> announces it as a device at
// start-up, with the URI "segue-virtual://<capture folder>"; any such URI can also be opened
// directly. Frames come at the capture's rate and start again after the last one, as a live
// camera never ends. Depth is 1 mm per unit; the field of view comes from the intrinsics. A
// capture with a colour stream also has a colour sensor (RGB888, the colour frames' size).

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

  // The one video mode each sensor has: the capture's own, 1 mm depth and RGB888 colour.
  OniVideoMode videoMode(OniSensorType sensor) const {
    OniVideoMode mode{};
    const bool colour = sensor == ONI_SENSOR_COLOR;
    mode.pixelFormat = colour ? ONI_PIXEL_FORMAT_RGB888 : ONI_PIXEL_FORMAT_DEPTH_1_MM;
    mode.resolutionX = colour ? capture->colourSource()->width() : intrinsics.width;
    mode.resolutionY = colour ? capture->colourSource()->height() : intrinsics.height;
    mode.fps = fps;
    return mode;
  }
};

// One sensor's stream: depth or colour frames of the capture, in a loop at its rate.
class PlayedStream final : public oni::driver::StreamBase {
 public:
  PlayedStream(std::shared_ptr<const PlayedCapture> played, OniSensorType sensor)
      : played_(std::move(played)), sensor_(sensor), mode_(played_->videoMode(sensor)) {}
  ~PlayedStream() override { stop(); }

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
      case ONI_STREAM_PROPERTY_MAX_VALUE:
      case ONI_STREAM_PROPERTY_MIN_VALUE:
        return sensor_ == ONI_SENSOR_DEPTH ? TRUE : FALSE;
      case ONI_STREAM_PROPERTY_VIDEO_MODE:
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV:
      case ONI_STREAM_PROPERTY_VERTICAL_FOV:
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
      // The colour camera is taken to see what the depth camera sees: the format keeps no
      // colour intrinsics.
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV:
        return copyOut(fieldOfView(played_->intrinsics.width, played_->intrinsics.fx), data, size);
      case ONI_STREAM_PROPERTY_VERTICAL_FOV:
        return copyOut(fieldOfView(played_->intrinsics.height, played_->intrinsics.fy), data, size);
      case ONI_STREAM_PROPERTY_MAX_VALUE:
        if (sensor_ != ONI_SENSOR_DEPTH) return ONI_STATUS_NOT_SUPPORTED;
        return copyOut(int{10000}, data, size);
      case ONI_STREAM_PROPERTY_MIN_VALUE:
        if (sensor_ != ONI_SENSOR_DEPTH) return ONI_STATUS_NOT_SUPPORTED;
        return copyOut(int{0}, data, size);
      case ONI_STREAM_PROPERTY_STRIDE:
        return copyOut(int{mode_.resolutionX * bytesPerPixel()}, data, size);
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
  int bytesPerPixel() const { return sensor_ == ONI_SENSOR_COLOR ? 3 : 2; }

  // The bytes of frame f, or false when it cannot be read.
  bool copyFrame(std::int64_t f, void* out, std::size_t bytes) const {
    const segue::Capture& capture = *played_->capture;
    if (sensor_ == ONI_SENSOR_COLOR) {
      auto colour = capture.colourFrame(f);
      if (!colour || colour->byteSize() != bytes) return false;
      std::memcpy(out, colour->rgb().data(), bytes);
      return true;
    }
    auto depth = capture.depthFrame(f);
    if (!depth || (*depth)->byteSize() != bytes) return false;
    std::memcpy(out, (*depth)->millimetres().data(), bytes);
    return true;
  }

  void run() {
    const segue::Capture& capture = *played_->capture;
    const std::int64_t frames = capture.frameCount();
    const auto period = std::chrono::microseconds(1000000 / std::max(1, mode_.fps));
    auto due = std::chrono::steady_clock::now();
    int index = 0;
    const std::size_t bytes = static_cast<std::size_t>(mode_.resolutionX) *
                              static_cast<std::size_t>(mode_.resolutionY) *
                              static_cast<std::size_t>(bytesPerPixel());
    std::vector<std::uint8_t> next(bytes);
    for (std::int64_t f = 0; running_; f = (f + 1) % frames) {
      // Read before the frame is due, so the frame goes out on time.
      if (!copyFrame(f, next.data(), bytes)) {
        std::fill(next.begin(), next.end(), 0);  // an unreadable frame arrives empty, as a drop
      }
      std::this_thread::sleep_until(due);
      due += period;
      if (!running_) break;
      OniFrame* frame = getServices().acquireFrame();
      if (frame == nullptr) continue;
      ++index;
      std::memcpy(frame->data, next.data(), bytes);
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
      frame->stride = mode_.resolutionX * bytesPerPixel();
      frame->sensorType = sensor_;
      raiseNewFrame(frame);
      getServices().releaseFrame(frame);
    }
  }

  std::shared_ptr<const PlayedCapture> played_;
  OniSensorType sensor_;
  OniVideoMode mode_{};
  std::atomic<bool> running_{false};
  std::thread worker_;
};

class VirtualDevice final : public oni::driver::DeviceBase {
 public:
  explicit VirtualDevice(std::shared_ptr<const PlayedCapture> played) : played_(std::move(played)) {
    sensorCount_ = played_->capture->hasColour() ? 2 : 1;
    const OniSensorType types[2] = {ONI_SENSOR_DEPTH, ONI_SENSOR_COLOR};
    for (int i = 0; i < sensorCount_; ++i) {
      modes_[i] = played_->videoMode(types[i]);
      sensors_[i].sensorType = types[i];
      sensors_[i].numSupportedVideoModes = 1;
      sensors_[i].pSupportedVideoModes = &modes_[i];
    }
  }

  OniStatus getSensorInfoList(OniSensorInfo** sensors, int* count) override {
    *sensors = sensors_;
    *count = sensorCount_;
    return ONI_STATUS_OK;
  }
  oni::driver::StreamBase* createStream(OniSensorType type) override {
    for (int i = 0; i < sensorCount_; ++i) {
      if (sensors_[i].sensorType == type) return new PlayedStream(played_, type);
    }
    return nullptr;
  }
  void destroyStream(oni::driver::StreamBase* stream) override { delete stream; }

  // A capture whose colour is registered to its depth plays as a device with registration on,
  // the only mode it has; any other capture has it off.
  OniBool isImageRegistrationModeSupported(OniImageRegistrationMode mode) override {
    return mode == registrationMode() ? TRUE : FALSE;
  }
  OniBool isPropertySupported(int id) override {
    return id == ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION ? TRUE : FALSE;
  }
  OniStatus getProperty(int id, void* data, int* size) override {
    if (id != ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION) return ONI_STATUS_NOT_SUPPORTED;
    if (*size < static_cast<int>(sizeof(OniImageRegistrationMode))) return ONI_STATUS_BAD_PARAMETER;
    const OniImageRegistrationMode mode = registrationMode();
    std::memcpy(data, &mode, sizeof(mode));
    *size = sizeof(mode);
    return ONI_STATUS_OK;
  }
  OniStatus setProperty(int id, const void* data, int size) override {
    if (id != ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION || size != sizeof(OniImageRegistrationMode)) {
      return ONI_STATUS_NOT_SUPPORTED;
    }
    OniImageRegistrationMode asked{};
    std::memcpy(&asked, data, sizeof(asked));
    return asked == registrationMode() ? ONI_STATUS_OK : ONI_STATUS_NOT_SUPPORTED;
  }

 private:
  OniImageRegistrationMode registrationMode() const {
    return played_->capture->colourRegisteredToDepth() ? ONI_IMAGE_REGISTRATION_DEPTH_TO_COLOR
                                                       : ONI_IMAGE_REGISTRATION_OFF;
  }

  std::shared_ptr<const PlayedCapture> played_;
  int sensorCount_ = 1;
  OniVideoMode modes_[2]{};
  OniSensorInfo sensors_[2]{};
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
