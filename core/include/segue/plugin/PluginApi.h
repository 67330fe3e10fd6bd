#pragma once
// The plugin API (docs/plugins.md): what an importer, exporter or pose metric implements, and
// the one C entry point a plugin library exports. A plugin sees only this header and the core
// data types it names (Capture, SkeletonTrack, JointSet, Status).

#include <Eigen/Core>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/capture/Capture.h"
#include "segue/util/Status.h"

namespace segue {

// Raised whenever an interface below changes shape; the loader refuses other versions.
inline constexpr int kPluginApiVersion = 3;

// Named options a user passes to an importer or exporter ("scale=0.01", "width=640").
// Values stay text so each plugin parses (and validates) what it understands.
class PluginOptions {
 public:
  PluginOptions() = default;
  explicit PluginOptions(std::map<std::string, std::string> values) : values_(std::move(values)) {}

  void set(std::string key, std::string value) { values_[std::move(key)] = std::move(value); }
  bool contains(const std::string& key) const { return values_.count(key) != 0; }
  std::optional<std::string> text(const std::string& key) const {
    const auto it = values_.find(key);
    if (it == values_.end()) return std::nullopt;
    return it->second;
  }
  // The option as a number; an error naming the option when it is present but not a number.
  Result<double> number(const std::string& key, double fallback) const {
    const auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    double value = 0.0;
    const std::string& raw = it->second;
    const auto [end, error] = std::from_chars(raw.data(), raw.data() + raw.size(), value);
    if (error != std::errc() || end != raw.data() + raw.size()) {
      return Status(StatusCode::InvalidArgument,
                    "option " + key + " must be a number, got '" + raw + "'");
    }
    return value;
  }
  const std::map<std::string, std::string>& values() const { return values_; }

  // Bytes the opened capture may hold in its depth frame cache.
  std::size_t cacheBytes = Capture::kDefaultCacheBytes;

 private:
  std::map<std::string, std::string> values_;
};

// An option a plugin understands, listed by `segue plugins`.
struct PluginOptionInfo {
  std::string name;
  std::string description;  // includes the default
};

// A skeleton a live source's own tracker found in a depth frame (a device with a body tracker),
// in the Kinect v1 joint order (JointSet::kinectV1()), camera frame, metres.
struct LiveSkeleton {
  std::vector<Eigen::Vector3f> positions;
  std::vector<TrackingState> states;
};

// One frame of a live source: its depth, when the device took it, and the skeleton its tracker
// found, if it has one (OpenNI2 has none: Segue fits one, see LivePersonStream).
struct LiveSourceFrame {
  DepthFrame depth;
  double timestamp = 0.0;  // seconds on the device's clock; increasing
  std::optional<LiveSkeleton> skeleton;
};

// A live source streaming for a preview or a live loop: a device opened, nothing recorded. Used
// from one thread at a time; destroying it closes the device.
class LivePreview {
 public:
  virtual ~LivePreview() = default;
  virtual Intrinsics intrinsics() const = 0;
  // The next frame; an error when none comes within the timeout.
  virtual Result<LiveSourceFrame> nextFrame(int timeoutMilliseconds) = 0;
  // Whether frames carry the source's own skeletons (a body tracker), so none need fitting.
  virtual bool givesSkeletons() const { return false; }
};

// Opens captures of one format. canOpen() must be cheap (extension plus a look at the first
// bytes); open() reads everything it needs and fails with a Status, never half a capture.
class CaptureImporter {
 public:
  virtual ~CaptureImporter() = default;
  virtual std::string name() const = 0;         // unique: "msrc12"
  virtual std::string description() const = 0;  // "MSRC-12 Kinect v1 skeleton (.csv + .tagstream)"
  // Lower-case with the dot (".csv"); "/" for formats that are folders.
  virtual std::vector<std::string> extensions() const = 0;
  virtual std::vector<PluginOptionInfo> options() const { return {}; }
  virtual bool canOpen(const std::filesystem::path& path) const = 0;
  virtual Result<Capture> open(const std::filesystem::path& path,
                               const PluginOptions& options) const = 0;
  // Sources that are not files (live devices: "openni2://<uri>"), for listing; may take a
  // moment, so it is called only when a user asks.
  virtual std::vector<std::string> liveSources() const { return {}; }
  // Streams a live source (one canOpen() accepts) without recording it, for a preview.
  virtual Result<std::unique_ptr<LivePreview>> openPreview(const std::string& source,
                                                           const PluginOptions& options) const {
    (void)options;
    return Status(StatusCode::Unsupported, name() + " offers no live preview of " + source);
  }
};

// Writes a capture, or one of its skeleton tracks, to a file of another format.
class CaptureExporter {
 public:
  virtual ~CaptureExporter() = default;
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  virtual std::vector<std::string> extensions() const = 0;
  virtual std::vector<PluginOptionInfo> options() const { return {}; }
  // `track` is one of capture.tracks(), or null for "the exporter's choice" (usually the
  // sensor track).
  virtual Status write(const Capture& capture, const SkeletonTrack* track,
                       const std::filesystem::path& path, const PluginOptions& options) const = 0;
};

// A distance between two poses of the same joint set (alternatives to DistPose).
class PoseMetric {
 public:
  virtual ~PoseMetric() = default;
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  virtual Result<double> distance(const JointSet& joints, std::span<const Eigen::Vector3f> a,
                                  std::span<const Eigen::Vector3f> b) const = 0;
};

// What a plugin's registration function is handed. Everything a plugin adds is kept only when
// registration returns normally; a plugin that throws leaves nothing behind.
class PluginRegistrar {
 public:
  virtual ~PluginRegistrar() = default;
  virtual void addImporter(std::shared_ptr<const CaptureImporter> importer) = 0;
  virtual void addExporter(std::shared_ptr<const CaptureExporter> exporter) = 0;
  virtual void addMetric(std::shared_ptr<const PoseMetric> metric) = 0;
};

}  // namespace segue

// --- the C entry point

extern "C" {

// Returned by the plugin's entry point. The loader checks apiVersion and abiCheck before it
// calls anything else, so a plugin built against another version of core is refused cleanly.
struct SeguePluginDescriptor {
  int apiVersion;           // kPluginApiVersion the plugin was built with
  std::uint32_t abiCheck;   // segueAbiCheck() of the plugin's build
  const char* name;         // unique plugin name: "kinect_skeletons"
  const char* version;      // the plugin's own version text
  const char* description;  // one line
  void (*registerAll)(segue::PluginRegistrar* registrar);
};

// The symbol every plugin library exports (see SEGUE_PLUGIN below).
typedef const SeguePluginDescriptor* (*SeguePluginEntryFunction)();
}

#define SEGUE_PLUGIN_ENTRY_NAME "segue_plugin_descriptor"

namespace segue {
// Sizes of the types that cross the boundary, so a plugin built against a different layout of
// core's types is refused instead of corrupting memory.
constexpr std::uint32_t segueAbiCheck() {
  return static_cast<std::uint32_t>(sizeof(Capture) * 131U + sizeof(SkeletonTrack) * 31U +
                                    sizeof(Status) * 7U + sizeof(PluginOptions));
}
}  // namespace segue

// Defines the entry point of a plugin library:
//   SEGUE_PLUGIN("depth_images", "1.0", "Depth image folders", &registerDepthImages)
#define SEGUE_PLUGIN(pluginName, pluginVersion, pluginDescription, registerFunction) \
  extern "C" __attribute__((visibility("default"))) const SeguePluginDescriptor*     \
  segue_plugin_descriptor() {                                                        \
    static const SeguePluginDescriptor descriptor{                                   \
        segue::kPluginApiVersion, segue::segueAbiCheck(), pluginName, pluginVersion, \
        pluginDescription,        registerFunction};                                 \
    return &descriptor;                                                              \
  }
