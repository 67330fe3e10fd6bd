// Writes a native capture folder (docs/native-format.md). Everything goes into a temporary
// sibling folder that is synced and renamed into place at the end, so the target is either the
// complete new capture or whatever was there before.

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <system_error>

#include "FrameFilePattern.h"
#include "JointSetJson.h"
#include "TrackCsv.h"
#include "segue/capture/NativeFormat.h"
#include "segue/util/AtomicFile.h"

namespace segue {
namespace {

constexpr const char* kDepthFolder = "depth";
constexpr const char* kColourFolder = "colour";
constexpr const char* kFramePattern = "%06d.png";

// Flushes a file's or folder's contents to the disk (rename is only durable after this).
Status syncToDisk(const std::filesystem::path& path, bool directory) {
  const int descriptor = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (directory ? O_DIRECTORY : 0));
  if (descriptor < 0) {
    return Status(StatusCode::IoError, std::string("cannot open to sync: ") + std::strerror(errno),
                  Location{.file = path.string()});
  }
  const bool synced = ::fsync(descriptor) == 0;
  const int syncError = errno;
  ::close(descriptor);
  if (synced) return Status::ok();
  return Status(StatusCode::IoError, std::string("fsync failed: ") + std::strerror(syncError),
                Location{.file = path.string()});
}

// Removes the temporary folder unless the write was committed.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(std::filesystem::path path) : path_(std::move(path)) {}
  ~TemporaryFolder() {
    if (path_.empty()) return;
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }
  void release() { path_.clear(); }

 private:
  std::filesystem::path path_;
};

// ".name.writing-<pid>-<n>" beside the target: same file system, so rename is atomic.
Result<std::filesystem::path> createSiblingFolder(const std::filesystem::path& target,
                                                  const char* purpose) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path parent = target.parent_path();
  // What a writer killed here before (kill -9, a power cut) left behind goes first.
  removeStaleTemporaries(parent.empty() ? std::filesystem::path(".") : parent,
                         "." + target.filename().string() + "." + purpose + "-");
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::filesystem::path candidate =
        parent / ("." + target.filename().string() + "." + purpose + "-" +
                  std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)));
    std::error_code error;
    if (std::filesystem::create_directory(candidate, error)) return candidate;
    if (error) {
      return Status(StatusCode::IoError, "cannot create a temporary folder: " + error.message(),
                    Location{.file = candidate.string()});
    }
  }
  return Status(StatusCode::IoError, "cannot find a free temporary folder name",
                Location{.file = target.string()});
}

// Safe, unique file names for the track CSVs ("sensor.csv", "ground_truth.csv").
std::vector<std::string> trackFileNames(const Capture& capture) {
  std::vector<std::string> names;
  std::set<std::string> used;
  for (const SkeletonTrack& track : capture.tracks()) {
    std::string stem;
    for (const char c : track.name()) {
      const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '-' || c == '_';
      stem += safe ? c : '_';
    }
    if (stem.empty()) stem = "track";
    std::string name = stem + ".csv";
    for (int n = 2; !used.insert(name).second; ++n)
      name = stem + "_" + std::to_string(n) + ".csv";
    names.push_back(name);
  }
  return names;
}

Status checkWritable(const Capture& capture) {
  if (Status valid = capture.validate(); !valid) {
    return Status(StatusCode::InvalidArgument,
                  "capture '" + capture.name() + "' is not consistent: " + valid.describe());
  }
  const std::int64_t frames = capture.frameCount();
  for (const FrameMarker& marker : capture.markers()) {
    if (marker.frame < 0 || marker.frame >= frames) {
      return Status(StatusCode::InvalidArgument,
                    "marker '" + marker.label + "' lies outside the capture's frames",
                    Location{.frame = marker.frame});
    }
  }
  for (const FrameSegment& segment : capture.segments()) {
    if (segment.first < 0 || segment.last < segment.first || segment.last >= frames) {
      return Status(StatusCode::InvalidArgument,
                    "segment '" + segment.label + "' is not a frame range of the capture",
                    Location{.frame = segment.first});
    }
  }
  return Status::ok();
}

// Writes frames 0..frames-1 of one stream ("depth", "colour") into its own folder inside
// `captureFolder`, one file each through writeFrame(frame, file); progress counts the frames
// after `unitsBefore` of `totalUnits`.
template <typename WriteFrame>
Status writeStreamFolder(const char* streamName, std::int64_t frames,
                         const std::filesystem::path& captureFolder, std::int64_t unitsBefore,
                         std::int64_t totalUnits, const ProgressReporter& progress,
                         WriteFrame writeFrame) {
  const std::filesystem::path folder = captureFolder / streamName;
  std::error_code error;
  std::filesystem::create_directory(folder, error);
  if (error) {
    return Status(StatusCode::IoError,
                  std::string("cannot create the ") + streamName + " folder: " + error.message(),
                  Location{.file = folder.string()});
  }
  const FrameFilePattern pattern = FrameFilePattern::parse(kFramePattern).value();
  for (std::int64_t f = 0; f < frames; ++f) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "capture write cancelled");
    progress.report(static_cast<double>(unitsBefore + f) / static_cast<double>(totalUnits),
                    std::string("writing ") + streamName + " frame " + std::to_string(f + 1) +
                        " of " + std::to_string(frames));
    const std::filesystem::path file = folder / pattern.fileName(f);
    SEGUE_RETURN_IF_ERROR(writeFrame(f, file));
    SEGUE_RETURN_IF_ERROR(syncToDisk(file, false));
  }
  return syncToDisk(folder, true);
}

Status writeDepthFrames(const DepthSource& source, const std::filesystem::path& captureFolder,
                        int compressionLevel, std::int64_t totalUnits,
                        const ProgressReporter& progress) {
  const Intrinsics intrinsics = source.intrinsics();
  return writeStreamFolder(
      kDepthFolder, source.frameCount(), captureFolder, 0, totalUnits, progress,
      [&](std::int64_t f, const std::filesystem::path& file) -> Status {
        auto depth = source.read(f);
        if (!depth) {
          Status status = depth.status();
          return status.within(Location{.file = source.describe(), .frame = f});
        }
        if (depth->intrinsics() != intrinsics) {
          return Status(StatusCode::InvalidArgument,
                        "frame's intrinsics differ from the depth stream's; the format stores one "
                        "set of intrinsics per capture",
                        Location{.file = source.describe(), .frame = f});
        }
        return writeDepthPng(*depth, file, compressionLevel);
      });
}

Status writeColourFrames(const ColourSource& source, const std::filesystem::path& captureFolder,
                         int compressionLevel, std::int64_t unitsBefore, std::int64_t totalUnits,
                         const ProgressReporter& progress) {
  return writeStreamFolder(
      kColourFolder, source.frameCount(), captureFolder, unitsBefore, totalUnits, progress,
      [&](std::int64_t f, const std::filesystem::path& file) -> Status {
        auto colour = source.read(f);
        if (!colour) {
          Status status = colour.status();
          return status.within(Location{.file = source.describe(), .frame = f});
        }
        if (colour->width() != source.width() || colour->height() != source.height()) {
          return Status(StatusCode::InvalidArgument,
                        "colour frame is " + std::to_string(colour->width()) + "x" +
                            std::to_string(colour->height()) + " pixels; the stream's are " +
                            std::to_string(source.width()) + "x" + std::to_string(source.height()),
                        Location{.file = source.describe(), .frame = f});
        }
        return writeColourPng(*colour, file, compressionLevel);
      });
}

nlohmann::ordered_json describeCapture(const Capture& capture,
                                       const std::vector<std::string>& trackFiles) {
  nlohmann::ordered_json json;
  json["format"] = "segue-capture";
  json["version"] = kNativeFormatVersion;
  json["name"] = capture.name();
  json["fps"] = capture.fps();
  json["frame_count"] = capture.frameCount();
  const JointSet* captureJoints =
      capture.tracks().empty() ? nullptr : &capture.tracks().front().jointSet();
  if (captureJoints != nullptr) json["joint_set"] = jointSetToJson(*captureJoints);
  if (const auto k = capture.intrinsics()) {
    json["intrinsics"] = {{"width", k->width}, {"height", k->height}, {"fx", k->fx},
                          {"fy", k->fy},       {"cx", k->cx},         {"cy", k->cy}};
  }
  nlohmann::ordered_json streams = nlohmann::ordered_json::object();
  if (capture.hasDepth()) streams["depth"] = {{"folder", kDepthFolder}, {"pattern", kFramePattern}};
  if (capture.hasColour()) {
    streams["colour"] = {{"folder", kColourFolder},
                         {"pattern", kFramePattern},
                         {"width", capture.colourSource()->width()},
                         {"height", capture.colourSource()->height()},
                         {"registered", capture.colourRegisteredToDepth()}};
  }
  nlohmann::ordered_json tracks = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < capture.tracks().size(); ++i) {
    const SkeletonTrack& track = capture.tracks()[i];
    nlohmann::ordered_json entry = {
        {"name", track.name()}, {"role", toString(track.role())}, {"file", trackFiles[i]}};
    if (!(track.jointSet() == *captureJoints))
      entry["joint_set"] = jointSetToJson(track.jointSet());
    tracks.push_back(std::move(entry));
  }
  streams["tracks"] = std::move(tracks);
  json["streams"] = std::move(streams);
  nlohmann::ordered_json markers = nlohmann::ordered_json::array();
  for (const FrameMarker& marker : capture.markers()) {
    markers.push_back({{"frame", marker.frame}, {"label", marker.label}});
  }
  json["markers"] = std::move(markers);
  nlohmann::ordered_json segments = nlohmann::ordered_json::array();
  for (const FrameSegment& segment : capture.segments()) {
    segments.push_back(
        {{"first", segment.first}, {"last", segment.last}, {"label", segment.label}});
  }
  json["segments"] = std::move(segments);
  return json;
}

Status writeTextFile(const std::filesystem::path& file, const std::string& text) {
  {
    std::ofstream stream(file, std::ios::binary | std::ios::trunc);
    stream.write(text.data(), static_cast<std::streamsize>(text.size()));
    stream.close();
    if (!stream) {
      return Status(StatusCode::IoError, "cannot write", Location{.file = file.string()});
    }
  }
  return syncToDisk(file, false);
}

// Puts the finished folder in place of `target`, keeping the old one until the new one is in.
Status commit(const std::filesystem::path& finished, const std::filesystem::path& target) {
  std::error_code error;
  if (!std::filesystem::exists(target, error)) {
    std::filesystem::rename(finished, target, error);
    if (error) {
      return Status(StatusCode::IoError, "cannot move the capture into place: " + error.message(),
                    Location{.file = target.string()});
    }
    return syncToDisk(target.parent_path(), true);
  }
  // One system call swaps the new folder and the old (Linux 3.15+): at every moment the target
  // is one whole capture or the other. The old one, now under the finished name, goes after.
  if (::renameat2(AT_FDCWD, finished.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    Status synced = syncToDisk(target.parent_path(), true);
    std::filesystem::remove_all(finished, error);
    return synced;
  }
  if (errno != EINVAL && errno != ENOSYS) {
    return Status(StatusCode::IoError,
                  std::string("cannot swap the capture into place: ") + std::strerror(errno),
                  Location{.file = target.string()});
  }
  // A file system that cannot exchange: the old folder aside, then the new one in. A crash
  // between the two leaves the old capture complete beside the target, as ".name.replaced-*"
  // (docs/native-format.md).
  auto old = createSiblingFolder(target, "replaced");
  if (!old) return old.status();
  std::filesystem::rename(target, *old, error);  // onto the empty placeholder: POSIX allows it
  if (error) {
    return Status(StatusCode::IoError, "cannot move the old capture aside: " + error.message(),
                  Location{.file = target.string()});
  }
  std::filesystem::rename(finished, target, error);
  if (error) {
    std::error_code restoreError;
    std::filesystem::rename(*old, target, restoreError);
    return Status(StatusCode::IoError, "cannot move the capture into place: " + error.message(),
                  Location{.file = target.string()});
  }
  Status synced = syncToDisk(target.parent_path(), true);
  std::filesystem::remove_all(*old, error);
  return synced;
}

}  // namespace

Status writeNativeCapture(const Capture& capture, const std::filesystem::path& folder,
                          const NativeWriteOptions& options, const ProgressReporter& progress) {
  std::filesystem::path target = std::filesystem::absolute(folder).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/capture/"
  const Location here{.file = target.string()};
  SEGUE_RETURN_IF_ERROR(checkWritable(capture));
  if (options.pngCompressionLevel < 0 || options.pngCompressionLevel > 9) {
    return Status(StatusCode::InvalidArgument, "PNG compression level " +
                                                   std::to_string(options.pngCompressionLevel) +
                                                   " is outside 0..9");
  }
  std::error_code error;
  if (std::filesystem::exists(target, error)) {
    if (!options.overwrite) {
      return Status(StatusCode::InvalidArgument, "already exists; set overwrite to replace it",
                    here);
    }
    // Replacing is for captures only: a wrong path must never wipe an unrelated folder.
    const bool replaceable =
        isNativeCapture(target) ||
        (std::filesystem::is_directory(target, error) && std::filesystem::is_empty(target, error));
    if (!replaceable) {
      return Status(StatusCode::InvalidArgument,
                    "exists and is not a native capture folder; refusing to replace it", here);
    }
  }
  std::filesystem::create_directories(target.parent_path(), error);
  if (error) {
    return Status(StatusCode::IoError, "cannot create the parent folder: " + error.message(), here);
  }
  auto temporaryPath = createSiblingFolder(target, "writing");
  if (!temporaryPath) return temporaryPath.status();
  TemporaryFolder temporary(*temporaryPath);

  const std::int64_t depthFrames = capture.hasDepth() ? capture.depthSource()->frameCount() : 0;
  const std::int64_t colourFrames = capture.hasColour() ? capture.colourSource()->frameCount() : 0;
  const std::int64_t frameUnits = depthFrames + colourFrames;
  const std::int64_t totalUnits =
      std::max<std::int64_t>(1, frameUnits + static_cast<std::int64_t>(capture.tracks().size()));
  if (capture.hasDepth()) {
    SEGUE_RETURN_IF_ERROR(writeDepthFrames(*capture.depthSource(), temporary.path(),
                                           options.pngCompressionLevel, totalUnits, progress));
  }
  if (capture.hasColour()) {
    SEGUE_RETURN_IF_ERROR(writeColourFrames(*capture.colourSource(), temporary.path(),
                                            options.pngCompressionLevel, depthFrames, totalUnits,
                                            progress));
  }
  const std::vector<std::string> trackFiles = trackFileNames(capture);
  for (std::size_t i = 0; i < capture.tracks().size(); ++i) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "capture write cancelled");
    progress.report(static_cast<double>(frameUnits + static_cast<std::int64_t>(i)) /
                        static_cast<double>(totalUnits),
                    "writing track " + capture.tracks()[i].name());
    const std::filesystem::path file = temporary.path() / trackFiles[i];
    SEGUE_RETURN_IF_ERROR(writeTrackCsv(capture.tracks()[i], file));
    SEGUE_RETURN_IF_ERROR(syncToDisk(file, false));
  }
  SEGUE_RETURN_IF_ERROR(writeTextFile(temporary.path() / "capture.json",
                                      describeCapture(capture, trackFiles).dump(2) + "\n"));
  SEGUE_RETURN_IF_ERROR(syncToDisk(temporary.path(), true));
  if (progress.cancelled()) return Status(StatusCode::Cancelled, "capture write cancelled");
  SEGUE_RETURN_IF_ERROR(commit(temporary.path(), target));
  temporary.release();
  progress.report(1.0, "capture written");
  return Status::ok();
}

}  // namespace segue
