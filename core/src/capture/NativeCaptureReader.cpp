// Reads a native capture folder (docs/native-format.md). Everything in capture.json is
// checked, and every track read, before the Capture is built, so a failure leaves nothing.

#include <set>
#include <system_error>

#include "JointSetJson.h"
#include "JsonFields.h"
#include "PngColourSource.h"
#include "PngDepthSource.h"
#include "TrackCsv.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

constexpr std::uintmax_t kMaxCaptureJsonBytes = 64U << 20U;
constexpr const char* kFormatName = "segue-capture";

struct TrackEntry {
  std::string name;
  TrackRole role = TrackRole::Sensor;
  std::filesystem::path file;
  std::shared_ptr<const JointSet> joints;
};

// The parts of capture.json, checked, before any stream is touched.
struct CaptureDescription {
  std::string name;
  double fps = 0.0;
  std::int64_t frameCount = 0;
  std::optional<Intrinsics> intrinsics;
  std::optional<std::filesystem::path> depthFolder;
  std::optional<FrameFilePattern> depthPattern;
  struct ColourStream {
    std::filesystem::path folder;
    FrameFilePattern pattern;
    int width = 0;
    int height = 0;
    bool registered = false;  // to the depth pixels (see Capture::setColourSource)
  };
  std::optional<ColourStream> colour;
  std::vector<TrackEntry> tracks;
  std::vector<FrameMarker> markers;
  std::vector<FrameSegment> segments;
};

class DescriptionParser {
 public:
  explicit DescriptionParser(const std::filesystem::path& jsonFile) : fields_(jsonFile.string()) {}

  Result<CaptureDescription> parse(const Json& document) {
    SEGUE_RETURN_IF_ERROR(fields_.expectObject(document, ""));
    SEGUE_RETURN_IF_ERROR(parseHeader(document));
    if (const Json* jointSet = JsonFields::find(document, "joint_set")) {
      auto parsed = jointSetFromJson(*jointSet, "joint_set", fields_);
      if (!parsed) return parsed.status();
      captureJoints_ = std::move(parsed).value();
    }
    if (const Json* intrinsics = JsonFields::find(document, "intrinsics")) {
      SEGUE_RETURN_IF_ERROR(parseIntrinsics(*intrinsics));
    }
    auto streams = fields_.require(document, "streams", "");
    if (!streams) return streams.status();
    SEGUE_RETURN_IF_ERROR(fields_.expectObject(**streams, "streams"));
    if (const Json* depth = JsonFields::find(**streams, "depth")) {
      SEGUE_RETURN_IF_ERROR(parseDepth(*depth));
    }
    if (const Json* colour = JsonFields::find(**streams, "colour")) {
      SEGUE_RETURN_IF_ERROR(parseColour(*colour));
    }
    if (const Json* tracks = JsonFields::find(**streams, "tracks")) {
      SEGUE_RETURN_IF_ERROR(parseTracks(*tracks));
    }
    if (const Json* markers = JsonFields::find(document, "markers")) {
      SEGUE_RETURN_IF_ERROR(parseMarkers(*markers));
    }
    if (const Json* segments = JsonFields::find(document, "segments")) {
      SEGUE_RETURN_IF_ERROR(parseSegments(*segments));
    }
    if (!description_.depthFolder && !description_.colour && description_.tracks.empty() &&
        description_.frameCount != 0) {
      return fields_.fail("frame_count", "capture has no streams but declares " +
                                             std::to_string(description_.frameCount) + " frames");
    }
    return std::move(description_);
  }

 private:
  Result<std::string> stringMember(const Json& object, const char* key, const std::string& at) {
    auto member = fields_.require(object, key, at);
    if (!member) return member.status();
    return fields_.string(**member, JsonFields::join(at, key));
  }

  // A relative path that stays inside the capture folder.
  Result<std::filesystem::path> insidePath(const Json& object, const char* key,
                                           const std::string& at) {
    auto text = stringMember(object, key, at);
    if (!text) return text.status();
    const std::filesystem::path path(*text);
    bool escapes = path.empty() || path.is_absolute() || path.has_root_name();
    for (const auto& part : path)
      escapes = escapes || part == "..";
    if (escapes) {
      return fields_.fail(JsonFields::join(at, key),
                          "'" + *text + "' must be a relative path inside the capture folder");
    }
    return path;
  }

  Status parseHeader(const Json& document) {
    auto format = stringMember(document, "format", "");
    if (!format) return format.status();
    if (*format != kFormatName) {
      return fields_.fail("format", "format is '" + *format + "'; expected '" + kFormatName + "'",
                          StatusCode::Unsupported);
    }
    auto versionMember = fields_.require(document, "version", "");
    if (!versionMember) return versionMember.status();
    auto version = fields_.integer(**versionMember, "version");
    if (!version) return version.status();
    if (*version != kNativeFormatVersion) {
      return fields_.fail("version",
                          "format version " + std::to_string(*version) +
                              " is not supported; this build reads version " +
                              std::to_string(kNativeFormatVersion),
                          StatusCode::Unsupported);
    }
    auto name = stringMember(document, "name", "");
    if (!name) return name.status();
    description_.name = *name;
    auto fpsMember = fields_.require(document, "fps", "");
    if (!fpsMember) return fpsMember.status();
    auto fps = fields_.number(**fpsMember, "fps");
    if (!fps) return fps.status();
    if (!plausibleFrameRate(*fps)) {
      return fields_.fail("fps", "fps must lie in (0, 10000] frames per second");
    }
    description_.fps = *fps;
    auto framesMember = fields_.require(document, "frame_count", "");
    if (!framesMember) return framesMember.status();
    auto frames = fields_.integer(**framesMember, "frame_count");
    if (!frames) return frames.status();
    if (*frames < 0) return fields_.fail("frame_count", "frame_count must not be negative");
    description_.frameCount = *frames;
    return Status::ok();
  }

  Status parseIntrinsics(const Json& value) {
    SEGUE_RETURN_IF_ERROR(fields_.expectObject(value, "intrinsics"));
    Intrinsics k;
    for (auto [key, target] : {std::pair{"width", &k.width}, std::pair{"height", &k.height}}) {
      auto member = fields_.require(value, key, "intrinsics");
      if (!member) return member.status();
      auto number = fields_.integer(**member, JsonFields::join("intrinsics", key));
      if (!number) return number.status();
      if (*number < 1 || *number > 16384) {
        return fields_.fail(JsonFields::join("intrinsics", key),
                            std::string(key) + " must lie in 1..16384");
      }
      *target = static_cast<int>(*number);
    }
    for (auto [key, target] : {std::pair{"fx", &k.fx}, std::pair{"fy", &k.fy},
                               std::pair{"cx", &k.cx}, std::pair{"cy", &k.cy}}) {
      auto member = fields_.require(value, key, "intrinsics");
      if (!member) return member.status();
      auto number = fields_.number(**member, JsonFields::join("intrinsics", key));
      if (!number) return number.status();
      *target = *number;
    }
    if (Status valid = k.validate(); !valid) {
      return fields_.fail("intrinsics", valid.message());
    }
    description_.intrinsics = k;
    return Status::ok();
  }

  Status parseDepth(const Json& value) {
    SEGUE_RETURN_IF_ERROR(fields_.expectObject(value, "streams.depth"));
    auto folder = insidePath(value, "folder", "streams.depth");
    if (!folder) return folder.status();
    auto patternText = stringMember(value, "pattern", "streams.depth");
    if (!patternText) return patternText.status();
    auto pattern = FrameFilePattern::parse(*patternText);
    if (!pattern)
      return fields_.fail("streams.depth.pattern", pattern.status().message(),
                          StatusCode::Unsupported);
    if (!description_.intrinsics) {
      return fields_.fail("intrinsics", "a capture with a depth stream needs \"intrinsics\"");
    }
    description_.depthFolder = *folder;
    description_.depthPattern = std::move(pattern).value();
    return Status::ok();
  }

  Status parseColour(const Json& value) {
    const std::string at = "streams.colour";
    SEGUE_RETURN_IF_ERROR(fields_.expectObject(value, at));
    auto folder = insidePath(value, "folder", at);
    if (!folder) return folder.status();
    auto patternText = stringMember(value, "pattern", at);
    if (!patternText) return patternText.status();
    auto pattern = FrameFilePattern::parse(*patternText);
    if (!pattern) {
      return fields_.fail(JsonFields::join(at, "pattern"), pattern.status().message(),
                          StatusCode::Unsupported);
    }
    int size[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
      const char* key = i == 0 ? "width" : "height";
      auto member = fields_.require(value, key, at);
      if (!member) return member.status();
      auto number = fields_.integer(**member, JsonFields::join(at, key));
      if (!number) return number.status();
      if (*number < 1 || *number > 16384) {
        return fields_.fail(JsonFields::join(at, key), std::string(key) + " must lie in 1..16384");
      }
      size[i] = static_cast<int>(*number);
    }
    bool registered = false;
    if (const Json* member = JsonFields::find(value, "registered")) {
      auto flag = fields_.boolean(*member, JsonFields::join(at, "registered"));
      if (!flag) return flag.status();
      registered = *flag;
    }
    description_.colour = CaptureDescription::ColourStream{*folder, std::move(pattern).value(),
                                                           size[0], size[1], registered};
    return Status::ok();
  }

  Status parseTracks(const Json& value) {
    SEGUE_RETURN_IF_ERROR(fields_.expectArray(value, "streams.tracks"));
    std::set<std::string> names;
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string at = JsonFields::index("streams.tracks", i);
      const Json& entry = value[i];
      SEGUE_RETURN_IF_ERROR(fields_.expectObject(entry, at));
      TrackEntry track;
      auto name = stringMember(entry, "name", at);
      if (!name) return name.status();
      if (name->empty()) return fields_.fail(JsonFields::join(at, "name"), "track name is empty");
      if (!names.insert(*name).second) {
        return fields_.fail(JsonFields::join(at, "name"),
                            "track name '" + *name + "' appears twice; names must be unique");
      }
      track.name = *name;
      auto role = stringMember(entry, "role", at);
      if (!role) return role.status();
      const auto parsedRole = trackRoleFromString(*role);
      if (!parsedRole) {
        return fields_.fail(
            JsonFields::join(at, "role"),
            "role is '" + *role + "'; expected sensor, reestimated, truth or derived");
      }
      track.role = *parsedRole;
      auto file = insidePath(entry, "file", at);
      if (!file) return file.status();
      track.file = *file;
      if (const Json* joints = JsonFields::find(entry, "joint_set")) {
        auto parsed = jointSetFromJson(*joints, JsonFields::join(at, "joint_set"), fields_);
        if (!parsed) return parsed.status();
        track.joints = std::move(parsed).value();
      } else if (captureJoints_) {
        track.joints = captureJoints_;
      } else {
        return fields_.fail("joint_set", "a capture with skeleton tracks needs \"joint_set\"");
      }
      description_.tracks.push_back(std::move(track));
    }
    return Status::ok();
  }

  Result<std::int64_t> frameMember(const Json& entry, const char* key, const std::string& at) {
    auto member = fields_.require(entry, key, at);
    if (!member) return member.status();
    auto frame = fields_.integer(**member, JsonFields::join(at, key));
    if (!frame) return frame.status();
    if (*frame < 0 || *frame >= description_.frameCount) {
      return fields_.fail(JsonFields::join(at, key),
                          "frame " + std::to_string(*frame) + " is outside the capture's 0.." +
                              std::to_string(description_.frameCount - 1));
    }
    return frame;
  }

  Status parseMarkers(const Json& value) {
    SEGUE_RETURN_IF_ERROR(fields_.expectArray(value, "markers"));
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string at = JsonFields::index("markers", i);
      SEGUE_RETURN_IF_ERROR(fields_.expectObject(value[i], at));
      auto frame = frameMember(value[i], "frame", at);
      if (!frame) return frame.status();
      auto label = stringMember(value[i], "label", at);
      if (!label) return label.status();
      description_.markers.push_back({*frame, *label});
    }
    return Status::ok();
  }

  Status parseSegments(const Json& value) {
    SEGUE_RETURN_IF_ERROR(fields_.expectArray(value, "segments"));
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string at = JsonFields::index("segments", i);
      SEGUE_RETURN_IF_ERROR(fields_.expectObject(value[i], at));
      auto first = frameMember(value[i], "first", at);
      if (!first) return first.status();
      auto last = frameMember(value[i], "last", at);
      if (!last) return last.status();
      if (*last < *first) {
        return fields_.fail(at, "segment ends (frame " + std::to_string(*last) +
                                    ") before it begins (frame " + std::to_string(*first) + ")");
      }
      auto label = stringMember(value[i], "label", at);
      if (!label) return label.status();
      description_.segments.push_back({*first, *last, *label});
    }
    return Status::ok();
  }

  JsonFields fields_;
  CaptureDescription description_;
  std::shared_ptr<const JointSet> captureJoints_;
};

}  // namespace

bool isNativeCapture(const std::filesystem::path& folder) {
  std::error_code error;
  return std::filesystem::is_directory(folder, error) &&
         std::filesystem::is_regular_file(folder / "capture.json", error);
}

Result<Capture> readNativeCapture(const std::filesystem::path& folder, std::size_t cacheBytes) {
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    return Status(StatusCode::NotFound, "capture folder does not exist",
                  Location{.file = folder.string()});
  }
  const std::filesystem::path jsonFile = folder / "capture.json";
  if (!std::filesystem::exists(jsonFile, error)) {
    return Status(StatusCode::NotFound, "capture.json is missing; not a native capture folder",
                  Location{.file = jsonFile.string()});
  }
  auto document = readJsonFile(jsonFile, kMaxCaptureJsonBytes);
  if (!document) return document.status();
  DescriptionParser parser(jsonFile);
  auto parsed = parser.parse(*document);
  if (!parsed) return parsed.status();
  CaptureDescription& description = *parsed;

  std::shared_ptr<const PngDepthSource> depth;
  if (description.depthFolder) {
    auto opened = PngDepthSource::open(folder / *description.depthFolder, *description.depthPattern,
                                       *description.intrinsics, description.frameCount);
    if (!opened) return opened.status();
    depth = std::move(opened).value();
  }
  std::shared_ptr<const PngColourSource> colour;
  if (description.colour) {
    auto opened = PngColourSource::open(folder / description.colour->folder,
                                        description.colour->pattern, description.colour->width,
                                        description.colour->height, description.frameCount);
    if (!opened) return opened.status();
    colour = std::move(opened).value();
  }
  std::vector<SkeletonTrack> tracks;
  tracks.reserve(description.tracks.size());
  for (TrackEntry& entry : description.tracks) {
    auto track = readTrackCsv(folder / entry.file, std::move(entry.name), entry.role,
                              std::move(entry.joints), description.frameCount);
    if (!track) return track.status();
    tracks.push_back(std::move(track).value());
  }

  Capture capture(description.name, description.fps);
  capture.setSourcePath(folder);
  for (SkeletonTrack& track : tracks)
    capture.addTrack(std::move(track));
  if (depth) capture.setDepthSource(std::move(depth), cacheBytes);
  if (colour) capture.setColourSource(std::move(colour), description.colour->registered);
  capture.markers() = std::move(description.markers);
  capture.segments() = std::move(description.segments);
  if (Status valid = capture.validate(); !valid) {
    return valid.within(Location{.file = jsonFile.string()});
  }
  return capture;
}

}  // namespace segue
