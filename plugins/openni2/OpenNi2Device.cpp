#include "OpenNi2Device.h"

#include <OpenNI.h>

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>

#include "OniRecording.h"

namespace segue::plugins {
namespace {

// Every OpenNI2 call of the process runs on this one thread, which lives until the process
// ends. OpenNI2 keeps the threads that waited for frames and later probes them with
// pthread_kill(thread, 0), which crashes once such a thread has ended (a thread pool's worker,
// a preview's reader); a thread that never ends is never probed dead.
class OpenNi2Thread {
 public:
  static OpenNi2Thread& instance() {
    static OpenNi2Thread* thread = new OpenNi2Thread;  // never destroyed: see above
    return *thread;
  }

  template <typename Task>
  auto run(Task&& task) -> decltype(task()) {
    if (std::this_thread::get_id() == id_) return task();
    std::packaged_task<decltype(task())()> packaged(std::forward<Task>(task));
    auto result = packaged.get_future();
    {
      std::lock_guard lock(mutex_);
      queue_.push_back([&packaged] { packaged(); });
    }
    wake_.notify_one();
    return result.get();
  }

 private:
  OpenNi2Thread() {
    std::thread thread([this] { serve(); });
    id_ = thread.get_id();
    thread.detach();
  }
  void serve() {
    for (;;) {
      std::function<void()> task;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [this] { return !queue_.empty(); });
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  std::thread::id id_;
};

template <typename Task>
auto onOpenNi2Thread(Task&& task) -> decltype(task()) {
  return OpenNi2Thread::instance().run(std::forward<Task>(task));
}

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

// Asks a colour stream for RGB888 in its current resolution, which every OpenNI2 colour
// driver offers; a stream that refuses keeps its own format (YUV422 and grey are converted).
void preferRgb(openni::VideoStream& colour) {
  openni::VideoMode mode = colour.getVideoMode();
  if (mode.getPixelFormat() == openni::PIXEL_FORMAT_RGB888) return;
  const openni::Array<openni::VideoMode>& modes = colour.getSensorInfo().getSupportedVideoModes();
  for (int i = 0; i < modes.getSize(); ++i) {
    if (modes[i].getPixelFormat() == openni::PIXEL_FORMAT_RGB888 &&
        modes[i].getResolutionX() == mode.getResolutionX() &&
        modes[i].getResolutionY() == mode.getResolutionY()) {
      colour.setVideoMode(modes[i]);
      return;
    }
  }
}

}  // namespace

struct OpenNi2Stream::Handles {
  std::string uri;
  // On the heap, so that the Dummy device's can be left alive (see the destructor).
  std::unique_ptr<openni::Device> device = std::make_unique<openni::Device>();
  std::unique_ptr<openni::VideoStream> depth = std::make_unique<openni::VideoStream>();
  std::unique_ptr<openni::VideoStream> colour = std::make_unique<openni::VideoStream>();
  openni::Recorder recorder;
  bool millimetres = true;
  bool dummy = false;  // OpenNI2's test device

  ~Handles() {
    // Streams stop first: a recorder destroyed while a stream still delivers frames can
    // deadlock with that stream's thread inside OpenNI2.
    if (colour->isValid()) colour->stop();
    if (depth->isValid()) depth->stop();
    if (recorder.isValid()) {
      recorder.stop();
      recorder.destroy();
    }
    // The Dummy driver's colour thread outlives its stream (it is not joined on stop) and
    // crashes once the stream or the device is gone: with a colour stream, the Dummy's
    // objects are left to the end of the process.
    if (dummy && colour->isValid()) {
      (void)colour.release();
      (void)depth.release();
      (void)device.release();
      return;
    }
    if (colour->isValid()) colour->destroy();
    if (depth->isValid()) depth->destroy();
    if (device->isValid()) device->close();
  }
};

OpenNi2Stream::OpenNi2Stream(std::unique_ptr<Handles> handles) : handles_(std::move(handles)) {}
OpenNi2Stream::~OpenNi2Stream() {
  onOpenNi2Thread([this] { handles_.reset(); });
}

bool OpenNi2Stream::hasColour() const {
  return handles_->colour->isValid();
}

Result<std::unique_ptr<OpenNi2Stream>> OpenNi2Stream::open(const std::string& uri, bool colour,
                                                           bool registration) {
  return onOpenNi2Thread([&]() -> Result<std::unique_ptr<OpenNi2Stream>> {
    const Location where{.file = uri.empty() ? std::string("any OpenNI2 device") : uri};
    SEGUE_RETURN_IF_ERROR(initialiseOnce());
    auto handles = std::make_unique<Handles>();
    handles->uri = where.file;
    handles->dummy = uri == "Dummy";
    if (handles->device->open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) !=
        openni::STATUS_OK) {
      return Status(StatusCode::NotFound, "cannot open the device: " + lastError(), where);
    }
    if (handles->depth->create(*handles->device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
      return Status(StatusCode::Unsupported, "device has no depth stream: " + lastError(), where);
    }
    const openni::VideoMode mode = handles->depth->getVideoMode();
    const openni::PixelFormat format = mode.getPixelFormat();
    handles->millimetres = format == openni::PIXEL_FORMAT_DEPTH_1_MM;
    if (!handles->millimetres && format != openni::PIXEL_FORMAT_DEPTH_100_UM) {
      return Status(StatusCode::Unsupported, "depth pixel format is not 1 mm or 100 um", where);
    }
    if (colour && handles->device->hasSensor(openni::SENSOR_COLOR)) {
      if (handles->colour->create(*handles->device, openni::SENSOR_COLOR) != openni::STATUS_OK) {
        return Status(StatusCode::IoError, "cannot open the colour stream: " + lastError(), where);
      }
      preferRgb(*handles->colour);
    }
    if (registration) {
      if (!handles->colour->isValid()) {
        return Status(StatusCode::InvalidArgument,
                      "registration needs the colour stream, and none is recorded", where);
      }
      const auto depthToColour = openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR;
      if (!handles->device->isImageRegistrationModeSupported(depthToColour) ||
          handles->device->setImageRegistrationMode(depthToColour) != openni::STATUS_OK) {
        return Status(StatusCode::Unsupported,
                      "the device cannot register its depth to its colour camera", where);
      }
    }
    const bool registered =
        handles->colour->isValid() &&
        handles->device->getImageRegistrationMode() == openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR;
    if (handles->depth->start() != openni::STATUS_OK) {
      return Status(StatusCode::IoError, "depth stream did not start: " + lastError(), where);
    }
    if (handles->colour->isValid() && handles->colour->start() != openni::STATUS_OK) {
      return Status(StatusCode::IoError, "colour stream did not start: " + lastError(), where);
    }
    std::unique_ptr<OpenNi2Stream> stream(new OpenNi2Stream(std::move(handles)));
    stream->intrinsics_ =
        intrinsicsFromFieldOfView(mode.getResolutionX(), mode.getResolutionY(),
                                  stream->handles_->depth->getHorizontalFieldOfView(),
                                  stream->handles_->depth->getVerticalFieldOfView());
    stream->fps_ = mode.getFps() > 0 ? mode.getFps() : 30.0;
    stream->registered_ = registered;
    return stream;
  });
}

Status OpenNi2Stream::recordTo(const std::filesystem::path& oniFile) {
  return onOpenNi2Thread([&]() -> Status {
    Handles& h = *handles_;
    if (h.recorder.isValid()) {
      return Status(StatusCode::InvalidArgument, "the device is already being recorded",
                    Location{.file = h.uri});
    }
    const bool created = h.recorder.create(oniFile.c_str()) == openni::STATUS_OK;
    if (!created || h.recorder.attach(*h.depth, false) != openni::STATUS_OK ||
        (h.colour->isValid() && h.recorder.attach(*h.colour, false) != openni::STATUS_OK) ||
        h.recorder.start() != openni::STATUS_OK) {
      const std::string error = lastError();
      if (h.recorder.isValid()) h.recorder.destroy();
      return Status(StatusCode::IoError, "cannot record to " + oniFile.string() + ": " + error,
                    Location{.file = h.uri});
    }
    return Status::ok();
  });
}

Result<LiveFrame> OpenNi2Stream::next(int timeoutMilliseconds) {
  return onOpenNi2Thread([&]() -> Result<LiveFrame> {
    Handles& h = *handles_;
    const int width = intrinsics_.width, height = intrinsics_.height;
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    // Colour frames are kept as they come; the call returns at the next depth frame.
    for (;;) {
      openni::VideoStream* streams[] = {h.depth.get(), h.colour.get()};
      const int count = h.colour->isValid() ? 2 : 1;
      int ready = -1;
      if (openni::OpenNI::waitForAnyStream(streams, count, &ready, timeoutMilliseconds) !=
          openni::STATUS_OK) {
        return Status(StatusCode::IoError,
                      "no frame within " + std::to_string(timeoutMilliseconds) + " ms",
                      Location{.file = h.uri});
      }
      openni::VideoFrameRef frame;
      if (ready == 1) {
        if (h.colour->readFrame(&frame) != openni::STATUS_OK) {
          return Status(StatusCode::IoError, "cannot read a colour frame: " + lastError(),
                        Location{.file = h.uri});
        }
        auto decoded =
            decodeColourFrame(std::span(static_cast<const std::uint8_t*>(frame.getData()),
                                        static_cast<std::size_t>(frame.getDataSize())),
                              frame.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_JPEG,
                              static_cast<int>(frame.getVideoMode().getPixelFormat()),
                              frame.getWidth(), frame.getHeight());
        if (!decoded) return Status(decoded.status()).within(Location{.file = h.uri});
        latestColour_ = std::move(decoded).value();
        continue;
      }
      if (h.depth->readFrame(&frame) != openni::STATUS_OK || frame.getWidth() != width ||
          frame.getHeight() != height ||
          static_cast<std::size_t>(frame.getDataSize()) < pixels * 2U) {
        return Status(StatusCode::Malformed, "depth frame has an unexpected size",
                      Location{.file = h.uri});
      }
      const auto* data = static_cast<const std::uint16_t*>(frame.getData());
      std::vector<std::uint16_t> values(data, data + pixels);
      if (!h.millimetres) {
        for (std::uint16_t& value : values)
          value = static_cast<std::uint16_t>(value / 10U);
      }
      return LiveFrame{DepthFrame(intrinsics_, std::move(values)), latestColour_,
                       frame.getTimestamp()};
    }
  });
}

Result<std::vector<OpenNi2DeviceInfo>> listOpenNi2Devices() {
  return onOpenNi2Thread([&]() -> Result<std::vector<OpenNi2DeviceInfo>> {
    SEGUE_RETURN_IF_ERROR(initialiseOnce());
    openni::Array<openni::DeviceInfo> devices;
    openni::OpenNI::enumerateDevices(&devices);
    std::vector<OpenNi2DeviceInfo> result;
    for (int i = 0; i < devices.getSize(); ++i) {
      result.push_back({devices[i].getUri(), devices[i].getName(), devices[i].getVendor()});
    }
    return result;
  });
}

Result<Capture> recordOpenNi2Device(const std::string& uri, const LiveRecordingOptions& options) {
  const Location where{.file = uri.empty() ? std::string("any OpenNI2 device") : uri};
  if (options.frames < 1 || options.frames > 1000000) {
    return Status(StatusCode::InvalidArgument, "frames must be 1..1000000", where);
  }
  auto opened = OpenNi2Stream::open(uri, options.colour, options.registration);
  if (!opened) return opened.status();
  OpenNi2Stream& stream = **opened;
  if (options.oniFile) SEGUE_RETURN_IF_ERROR(stream.recordTo(*options.oniFile));

  std::vector<DepthFrame> depthFrames;
  std::vector<ColourFrame> colourFrames;
  depthFrames.reserve(static_cast<std::size_t>(options.frames));
  while (static_cast<std::int64_t>(depthFrames.size()) < options.frames) {
    const auto f = static_cast<std::int64_t>(depthFrames.size());
    auto frame = stream.next(options.frameTimeoutMilliseconds);
    if (!frame) return Status(frame.status()).within(Location{.file = where.file, .frame = f});
    // Recording starts with the first depth frame that has a colour frame before it, so every
    // recorded frame has both; the colour size is the first one's throughout.
    if (stream.hasColour()) {
      if (frame->colour.empty()) continue;
      if (!colourFrames.empty() && (frame->colour.width() != colourFrames.front().width() ||
                                    frame->colour.height() != colourFrames.front().height())) {
        return Status(StatusCode::Malformed, "the colour stream changed its resolution",
                      Location{.file = where.file, .frame = f});
      }
      colourFrames.push_back(std::move(frame->colour));
    }
    depthFrames.push_back(std::move(frame->depth));
  }
  const Intrinsics intrinsics = stream.intrinsics();
  Capture capture(uri.empty() ? "openni2" : uri, stream.fps());
  capture.setDepthSource(std::make_shared<InMemoryDepthSource>(intrinsics, std::move(depthFrames)));
  if (!colourFrames.empty()) {
    capture.setColourSource(std::make_shared<InMemoryColourSource>(std::move(colourFrames)),
                            stream.colourRegistered());
  }
  return capture;
}

}  // namespace segue::plugins
