#include "UtKinectReader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "TextScanner.h"

namespace segue::plugins {
namespace {

constexpr int kJoints = 20;
constexpr int kNumbersPerRow = 1 + 3 * kJoints;

struct LabelRange {
  std::string label;
  std::int64_t first = 0;
  std::int64_t last = 0;
};

// The ten "<action>: <start> <end>" lines under the sequence's name, or none when the
// sequence is not listed.
Result<std::vector<LabelRange>> readLabels(const std::filesystem::path& file,
                                           const std::string& sequence) {
  auto text = readTextFile(file, std::uint64_t{64} << 20U);
  if (!text) return text.status();
  TextScanner scanner(*text, file.string());
  std::vector<LabelRange> ranges;
  bool inSequence = false;
  while (!scanner.atEnd()) {
    const std::int64_t line = scanner.line();
    const std::string_view content = scanner.restOfLine();
    const auto colon = content.find(':');
    if (colon == std::string_view::npos) {
      std::string_view name = content;
      while (!name.empty() && (name.back() == ' ' || name.back() == '\t'))
        name.remove_suffix(1);
      if (inSequence) break;  // the next sequence's block begins
      inSequence = (name == sequence);
      continue;
    }
    if (!inSequence) continue;
    TextScanner numbers(content.substr(colon + 1), file.string());
    auto first = numbers.integer("start frame");
    auto last = numbers.integer("end frame");
    if (!first || !last || !numbers.atEnd() || *last < *first) {
      return Status(StatusCode::Malformed,
                    "expected '<action>: <start frame> <end frame>' with start <= end",
                    Location{.file = file.string(), .line = line});
    }
    ranges.push_back({std::string(content.substr(0, colon)), *first, *last});
  }
  return ranges;
}

}  // namespace

std::string utKinectSequenceName(const std::filesystem::path& jointsFile) {
  const std::string stem = jointsFile.stem().string();
  const std::string prefix = "joints_";
  if (stem.rfind(prefix, 0) != 0 || stem.size() == prefix.size()) return {};
  return stem.substr(prefix.size());
}

Result<Capture> readUtKinect(const std::filesystem::path& jointsFile,
                             const UtKinectOptions& options) {
  auto text = readTextFile(jointsFile);
  if (!text) return text.status();
  const std::string file = jointsFile.string();
  TextScanner scanner(*text, file);

  std::vector<std::int64_t> frameIndices;
  std::vector<Eigen::Vector3f> positions;  // frame-major
  std::array<double, kNumbersPerRow> row{};
  while (!scanner.atEnd()) {
    const std::int64_t line = scanner.line();
    TextScanner fields(scanner.restOfLine(), file);
    int count = 0;
    while (!fields.atEnd()) {
      const std::string_view token = fields.token();
      if (count >= kNumbersPerRow) {
        ++count;
        continue;
      }
      if (!parseDouble(token, row[static_cast<std::size_t>(count)])) {
        return Status(StatusCode::Malformed,
                      "expected a finite number, found '" + std::string(token.substr(0, 40)) + "'",
                      Location{.file = file, .line = line});
      }
      ++count;
    }
    if (count != kNumbersPerRow) {
      return Status(
          StatusCode::Malformed,
          "expected 61 numbers (frame index, 20 joints x y z), found " + std::to_string(count),
          Location{.file = file, .line = line});
    }
    const double index = row[0];
    if (index < 0.0 || index != std::floor(index) || index > 1.0e9) {
      return Status(StatusCode::Malformed, "frame index must be a non-negative integer",
                    Location{.file = file, .line = line});
    }
    const auto frameIndex = static_cast<std::int64_t>(index);
    if (!frameIndices.empty() && frameIndex < frameIndices.back()) {
      return Status(StatusCode::Malformed,
                    "frame index " + std::to_string(frameIndex) + " follows " +
                        std::to_string(frameIndices.back()) + ": rows must be in frame order",
                    Location{.file = file, .line = line});
    }
    if (!frameIndices.empty() && frameIndex == frameIndices.back()) {
      continue;  // the dataset stores some frames twice; the first row stands
    }
    frameIndices.push_back(frameIndex);
    for (int j = 0; j < kJoints; ++j) {
      const auto base = static_cast<std::size_t>(1 + 3 * j);
      positions.push_back(kinectToOptical(row[base], row[base + 1], row[base + 2]));
    }
  }
  if (frameIndices.empty()) {
    return Status(StatusCode::Malformed, "no skeleton rows", Location{.file = file});
  }

  const auto frames = static_cast<std::int64_t>(frameIndices.size());
  const double span =
      static_cast<double>(frameIndices.back() - frameIndices.front()) / kUtKinectSensorFps;
  const double fps = frames > 1 ? static_cast<double>(frames - 1) / span : kUtKinectSensorFps;
  std::string name = utKinectSequenceName(jointsFile);
  if (name.empty()) name = jointsFile.stem().string();

  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  track.reserve(frames);
  const std::vector<TrackingState> states(kJoints, TrackingState::Tracked);
  const std::vector<float> confidences(kJoints, 1.0F);
  for (std::int64_t f = 0; f < frames; ++f) {
    track.appendFrame(
        static_cast<double>(frameIndices[static_cast<std::size_t>(f)]) / kUtKinectSensorFps,
        std::span(positions).subspan(static_cast<std::size_t>(f * kJoints), kJoints), states,
        confidences);
  }

  Capture capture(name, fps);
  capture.setSourcePath(jointsFile);
  capture.addTrack(std::move(track));

  const std::filesystem::path labelFile =
      options.labels.value_or(jointsFile.parent_path() / "actionLabel.txt");
  std::error_code error;
  if (options.labels || std::filesystem::exists(labelFile, error)) {
    auto ranges = readLabels(labelFile, name);
    if (!ranges) return ranges.status();
    for (const LabelRange& range : *ranges) {
      // Stored frames inside the inclusive range of sensor frame indices.
      const auto begin = std::lower_bound(frameIndices.begin(), frameIndices.end(), range.first);
      const auto end = std::upper_bound(frameIndices.begin(), frameIndices.end(), range.last);
      if (begin == end) continue;  // no stored frame falls inside this action
      capture.segments().push_back(
          {begin - frameIndices.begin(), (end - frameIndices.begin()) - 1, range.label});
    }
  }
  SEGUE_RETURN_IF_ERROR(capture.validate());
  return capture;
}

}  // namespace segue::plugins
