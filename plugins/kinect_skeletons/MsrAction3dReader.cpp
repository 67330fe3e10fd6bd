#include "MsrAction3dReader.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cctype>
#include <cmath>
#include <vector>

#include "JointOrder.h"
#include "TextScanner.h"

namespace segue::plugins {
namespace {

constexpr int kJoints = kMsrAction3dJoints;
constexpr int kValuesPerLine = 4;  // x y z confidence
// The real files are about 40 KB (a few seconds at 15 Hz); 16 MiB is hours of skeletons.
constexpr std::uint64_t kMaxFileBytes = std::uint64_t{16} << 20U;
constexpr std::string_view kNameSuffix = "_skeleton3d.txt";  // compared in lower case

// The order the files store a frame's joints in. Not the Kinect SDK's: with the SDK's order
// the bones of a take change length by up to 80%, with this one by 15% at most (the spine of a
// bending subject) and most not at all; the subjects' one-armed actions move "HandRight".
constexpr std::array<const char*, kJoints> kFileJointNames = {
    "ShoulderLeft", "ShoulderRight", "ShoulderCenter", "Spine",      "HipLeft",
    "HipRight",     "HipCenter",     "ElbowLeft",      "ElbowRight", "WristLeft",
    "WristRight",   "HandLeft",      "HandRight",      "KneeLeft",   "KneeRight",
    "AnkleLeft",    "AnkleRight",    "FootLeft",       "FootRight",  "Head"};

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

}  // namespace

std::string msrAction3dSequenceName(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  if (name.size() <= kNameSuffix.size()) return {};
  const std::size_t stemSize = name.size() - kNameSuffix.size();
  if (lower(name.substr(stemSize)) != kNameSuffix) return {};
  return name.substr(0, stemSize);
}

bool hasMsrAction3dName(const std::filesystem::path& file) {
  return !msrAction3dSequenceName(file).empty();
}

Result<Capture> readMsrAction3d(const std::filesystem::path& path,
                                const MsrAction3dOptions& options) {
  const std::string file = path.string();
  if (!(std::isfinite(options.fps) && options.fps > 0.0)) {
    return Status(StatusCode::InvalidArgument,
                  "fps must be a positive number, found " + std::to_string(options.fps),
                  Location{.file = file});
  }
  auto text = readTextFile(path, kMaxFileBytes);
  if (!text) return text.status();
  TextScanner scanner(*text, file);

  // Frame-major in kinectV1() order; they grow with the lines read, so with the file's size.
  const auto jointOrder = jointIndicesByName(JointSet::kinectV1(), kFileJointNames);
  std::vector<Eigen::Vector3f> positions;
  std::vector<TrackingState> states;
  std::vector<float> confidences;
  std::array<double, kValuesPerLine> values{};
  std::int64_t jointLines = 0;
  std::int64_t lastLine = 0;
  while (!scanner.atEnd()) {  // blank lines are skipped
    const std::int64_t line = scanner.line();
    const auto fileJoint = static_cast<std::size_t>(jointLines % kJoints);
    const Location where{.file = file,
                         .line = line,
                         .frame = jointLines / kJoints,
                         .field = std::string("joint ") + kFileJointNames[fileJoint]};
    TextScanner fields(scanner.restOfLine(), file);
    int count = 0;
    std::string_view confidenceToken;
    while (!fields.atEnd()) {
      const std::string_view token = fields.token();
      if (count < kValuesPerLine) {
        if (!parseDouble(token, values[static_cast<std::size_t>(count)])) {
          return Status(
              StatusCode::Malformed,
              "expected a finite number, found '" + std::string(token.substr(0, 40)) + "'", where);
        }
        if (count == kValuesPerLine - 1) confidenceToken = token;
      }
      ++count;
    }
    if (count != kValuesPerLine) {
      return Status(StatusCode::Malformed,
                    "expected 4 numbers (x y z confidence), found " + std::to_string(count), where);
    }
    const double c = values[3];
    if (!(c >= 0.0 && c <= 1.0)) {
      return Status(
          StatusCode::Malformed,
          "confidence must lie in [0, 1], found " + std::string(confidenceToken.substr(0, 40)),
          where);
    }

    if (fileJoint == 0) {  // a new frame
      positions.resize(positions.size() + kJoints, Eigen::Vector3f::Zero());
      states.resize(states.size() + kJoints, TrackingState::NotTracked);
      confidences.resize(confidences.size() + kJoints, 0.0F);
    }
    const std::size_t sample =
        positions.size() - kJoints + static_cast<std::size_t>(jointOrder[fileJoint]);
    // The sensor's origin is no place for a body joint: (0, 0, 0) stands for "not seen".
    const bool absent = values[0] == 0.0 && values[1] == 0.0 && values[2] == 0.0;
    positions[sample] = kinectToOptical(values[0], values[1], values[2]);
    // c = 0 marks joints the tracker placed from the others (the torso's centre line and the
    // feet nearly always): a position, but not an observation.
    const bool inferred = c == 0.0 && options.zeroConfidenceInferred;
    states[sample] = absent     ? TrackingState::NotTracked
                     : inferred ? TrackingState::Inferred
                                : TrackingState::Tracked;
    confidences[sample] = absent ? 0.0F : static_cast<float>(c);
    ++jointLines;
    lastLine = line;
  }
  if (jointLines == 0) {
    return Status(StatusCode::Malformed, "empty file: no joint lines", Location{.file = file});
  }
  if (jointLines % kJoints != 0) {
    return Status(StatusCode::Truncated,
                  std::to_string(jointLines) + " lines, not a whole number of 20-joint frames",
                  Location{.file = file, .line = lastLine, .frame = jointLines / kJoints});
  }

  const std::int64_t frames = jointLines / kJoints;
  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  track.reserve(frames);
  for (std::int64_t f = 0; f < frames; ++f) {
    const auto offset = static_cast<std::size_t>(f * kJoints);
    track.appendFrame(static_cast<double>(f) / options.fps,
                      std::span(positions).subspan(offset, kJoints),
                      std::span(states).subspan(offset, kJoints),
                      std::span(confidences).subspan(offset, kJoints));
  }
  std::string name = msrAction3dSequenceName(path);
  if (name.empty()) name = path.stem().string();
  Capture capture(name, options.fps);
  capture.setSourcePath(path);
  capture.addTrack(std::move(track));
  SEGUE_RETURN_IF_ERROR(capture.validate());
  return capture;
}

}  // namespace segue::plugins
