// The openni2 plugin: .oni recordings (frame-accurate access to every depth frame) and live
// OpenNI2 devices opened as "openni2://<device URI>" (recorded into a capture, optionally to
// an .oni file through openni::Recorder).

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

#include "FlagOption.h"
#include "OniRecording.h"
#include "OpenNi2Device.h"
#include "segue/plugin/PluginApi.h"

namespace segue::plugins {
namespace {

constexpr std::string_view kLivePrefix = "openni2://";

class OniDepthSource final : public DepthSource {
 public:
  OniDepthSource(std::shared_ptr<const OniRecording> recording, Intrinsics intrinsics)
      : recording_(std::move(recording)), intrinsics_(intrinsics) {}
  std::int64_t frameCount() const override {
    return static_cast<std::int64_t>(recording_->depth()->frames.size());
  }
  Intrinsics intrinsics() const override { return intrinsics_; }
  std::string describe() const override { return "depth of " + recording_->file.string(); }
  Result<DepthFrame> read(std::int64_t frame) const override {
    return readOniDepthFrame(*recording_, *recording_->depth(), frame, intrinsics_);
  }

 private:
  std::shared_ptr<const OniRecording> recording_;
  Intrinsics intrinsics_;
};

// The colour stream, one frame per depth frame: the colour frame recorded nearest in time.
class OniColourSource final : public ColourSource {
 public:
  explicit OniColourSource(std::shared_ptr<const OniRecording> recording)
      : recording_(std::move(recording)),
        colour_(recording_->colour()),
        nearest_(colourFrameForEachDepthFrame(*recording_->depth(), *colour_)) {}
  std::int64_t frameCount() const override { return static_cast<std::int64_t>(nearest_.size()); }
  int width() const override { return colour_->width; }
  int height() const override { return colour_->height; }
  std::string describe() const override { return "colour of " + recording_->file.string(); }
  Result<ColourFrame> read(std::int64_t frame) const override {
    if (frame < 0 || frame >= frameCount()) {
      return Status(StatusCode::InvalidArgument, "frame out of range",
                    Location{.file = recording_->file.string(), .frame = frame});
    }
    return readOniColourFrame(*recording_, *colour_, nearest_[static_cast<std::size_t>(frame)]);
  }

 private:
  std::shared_ptr<const OniRecording> recording_;
  const OniStream* colour_;
  std::vector<std::int64_t> nearest_;
};

class OniImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "oni"; }
  std::string description() const override {
    return "OpenNI2 .oni recordings: depth frames with the recorded frame rate and field of "
           "view, and the colour stream when there is one (raw, YUV422 or JPEG)";
  }
  std::vector<std::string> extensions() const override { return {".oni"}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"registered",
             "1 when the device registered the depth to the colour camera while recording "
             "(its image registration was on): the cloud can then take the camera's colours "
             "(default 0; a recording does not say)"}};
  }
  bool canOpen(const std::filesystem::path& path) const override {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".oni") return false;
    std::ifstream in(path, std::ios::binary);
    char magic[4] = {};
    return in.read(magic, 4) && std::string_view(magic, 4) == "NI10";
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    auto registered = flagOption(options, "registered", false);
    if (!registered) return registered.status();
    auto scanned = scanOniFile(path);
    if (!scanned) return scanned.status();
    auto recording = std::make_shared<const OniRecording>(std::move(scanned).value());
    const OniStream& depth = *recording->depth();
    const Intrinsics intrinsics = intrinsicsFromFieldOfView(depth.width, depth.height,
                                                            depth.horizontalFov, depth.verticalFov);
    // The recorder's timestamps give the true rate; the stream's mode says what was asked for.
    double fps = depth.fps > 0 ? depth.fps : 30.0;
    if (depth.frames.size() > 1) {
      const double span = static_cast<double>(depth.frames.back().timestampMicroseconds -
                                              depth.frames.front().timestampMicroseconds) *
                          1e-6;
      if (span > 0.0) fps = static_cast<double>(depth.frames.size() - 1) / span;
    }
    Capture capture(path.stem().string(), fps);
    capture.setSourcePath(path);
    capture.setDepthSource(std::make_shared<OniDepthSource>(recording, intrinsics),
                           options.cacheBytes);
    if (const OniStream* colour = recording->colour()) {
      if (colour->width < 1 || colour->height < 1 || colour->width > 16384 ||
          colour->height > 16384) {
        return Status(StatusCode::Malformed,
                      "colour stream '" + colour->name + "' has no usable resolution",
                      Location{.file = path.string()});
      }
      capture.setColourSource(std::make_shared<OniColourSource>(recording), *registered);
    }
    return capture;
  }
};

class OpenNi2Preview final : public LivePreview {
 public:
  explicit OpenNi2Preview(std::unique_ptr<OpenNi2Stream> stream) : stream_(std::move(stream)) {}
  Intrinsics intrinsics() const override { return stream_->intrinsics(); }
  Result<LiveSourceFrame> nextFrame(int timeoutMilliseconds) override {
    auto frame = stream_->next(timeoutMilliseconds);
    if (!frame) return frame.status();
    return LiveSourceFrame{.depth = std::move(frame->depth),
                           .timestamp = static_cast<double>(frame->timestampMicroseconds) * 1e-6,
                           .skeleton = std::nullopt};
  }

 private:
  std::unique_ptr<OpenNi2Stream> stream_;
};

class LiveImporter final : public CaptureImporter {
 public:
  std::string name() const override { return "openni2_live"; }
  std::string description() const override {
    return "live OpenNI2 devices: openni2://<URI> (openni2://Dummy for OpenNI2's test device) "
           "records depth frames, and colour frames when the device has a colour stream";
  }
  std::vector<std::string> extensions() const override { return {std::string(kLivePrefix)}; }
  std::vector<PluginOptionInfo> options() const override {
    return {{"frames", "depth frames to record (default 30)"},
            {"record_oni", "also write the frames to this .oni file through openni::Recorder"},
            {"colour",
             "1 records the colour stream when the device has one, 0 leaves it out "
             "(default 1)"},
            {"registration",
             "1 asks the device to register its depth to its colour camera, so the cloud can "
             "take the camera's colours; an error when it cannot (default 0: as the device "
             "is set)"}};
  }
  std::vector<std::string> liveSources() const override {
    std::vector<std::string> sources;
    auto devices = listOpenNi2Devices();
    if (!devices) return sources;
    for (const auto& device : *devices) {
      sources.push_back(std::string(kLivePrefix) + device.uri + "  (" + device.vendor + " " +
                        device.name + ")");
    }
    return sources;
  }
  bool canOpen(const std::filesystem::path& path) const override {
    return path.string().rfind(kLivePrefix, 0) == 0;
  }
  Result<std::unique_ptr<LivePreview>> openPreview(
      const std::string& source, const PluginOptions& /*options*/) const override {
    if (!canOpen(source)) {
      return Status(StatusCode::InvalidArgument, "not an openni2:// source: " + source);
    }
    // Depth only: the preview shows the cloud, and a colour stream would only cost time.
    auto stream = OpenNi2Stream::open(source.substr(kLivePrefix.size()), false);
    if (!stream) return stream.status();
    return std::unique_ptr<LivePreview>(
        std::make_unique<OpenNi2Preview>(std::move(stream).value()));
  }
  Result<Capture> open(const std::filesystem::path& path,
                       const PluginOptions& options) const override {
    LiveRecordingOptions recording;
    auto frames = options.number("frames", 30.0);
    if (!frames) return frames.status();
    if (*frames < 1.0 || *frames > 1e6 || *frames != std::floor(*frames)) {
      return Status(StatusCode::InvalidArgument, "option frames must be an integer 1..1000000");
    }
    recording.frames = static_cast<std::int64_t>(*frames);
    if (auto oni = options.text("record_oni")) recording.oniFile = *oni;
    auto colour = flagOption(options, "colour", true);
    if (!colour) return colour.status();
    recording.colour = *colour;
    auto registration = flagOption(options, "registration", false);
    if (!registration) return registration.status();
    recording.registration = *registration;
    return recordOpenNi2Device(path.string().substr(kLivePrefix.size()), recording);
  }
};

void registerOpenNi2(PluginRegistrar* registrar) {
  registrar->addImporter(std::make_shared<OniImporter>());
  registrar->addImporter(std::make_shared<LiveImporter>());
}

}  // namespace
}  // namespace segue::plugins

SEGUE_PLUGIN("openni2", "1.0", "OpenNI2 .oni recordings and live devices",
             &segue::plugins::registerOpenNi2)
