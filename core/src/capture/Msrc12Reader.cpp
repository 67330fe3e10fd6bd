#include "segue/capture/Msrc12Reader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace segue {
namespace {

// Larger files are not MSRC-12 recordings (an hour at 30 Hz is about 80 MB).
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{2} << 30U;
// A line holds 81 numbers, each at least one digit and one separator.
constexpr std::size_t kMinLineBytes = 2 * kMsrc12Columns - 1;
// Tags further than this outside the recording belong to another recording.
constexpr std::int64_t kTagSlackMicroseconds = 1'000'000;

Status readWholeFile(const std::filesystem::path& file, std::string& text) {
  const Location where{.file = file.string()};
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) {
    return Status(std::filesystem::exists(file) ? StatusCode::IoError : StatusCode::NotFound,
                  "cannot read: " + error.message(), where);
  }
  if (size > kMaxFileBytes) {
    return Status(StatusCode::Unsupported,
                  "file of " + std::to_string(size) + " bytes is larger than any MSRC-12 recording",
                  where);
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) return Status(StatusCode::IoError, "cannot open for reading", where);
  text.resize(static_cast<std::size_t>(size));
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) {
    return Status(StatusCode::IoError, "read fewer bytes than the file holds", where);
  }
  return Status::ok();
}

// Calls `visit(lineNumber, line)` for each line without its CR/LF; stops at a non-Ok status.
template <typename Visit>
Status forEachLine(std::string_view text, Visit&& visit) {
  std::int64_t number = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
    ++number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    SEGUE_RETURN_IF_ERROR(visit(number, line));
  }
  return Status::ok();
}

bool isBlank(std::string_view line) {
  return line.find_first_not_of(" \t") == std::string_view::npos;
}

// Splits on spaces and tabs into at most `limit` + 1 tokens (one more tells "too many").
std::size_t splitFields(std::string_view line,
                        std::array<std::string_view, kMsrc12Columns + 1>& out) {
  std::size_t count = 0;
  std::size_t position = 0;
  while (count < out.size()) {
    position = line.find_first_not_of(" \t", position);
    if (position == std::string_view::npos) break;
    const std::size_t end = std::min(line.find_first_of(" \t", position), line.size());
    out[count++] = line.substr(position, end - position);
    position = end;
  }
  return count;
}

// Number of whitespace-separated fields in the line (all of them, for messages).
std::size_t countFields(std::string_view line) {
  std::size_t count = 0;
  std::size_t position = 0;
  while ((position = line.find_first_not_of(" \t", position)) != std::string_view::npos) {
    ++count;
    position = std::min(line.find_first_of(" \t", position), line.size());
  }
  return count;
}

template <typename T>
bool parseWhole(std::string_view token, T& value) {
  const char* end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, value);
  return error == std::errc() && stop == end;
}

struct ParsedFrame {
  std::int64_t microseconds = 0;
  std::array<Eigen::Vector3f, kMsrc12Joints> positions;
  std::array<TrackingState, kMsrc12Joints> states;
  std::array<float, kMsrc12Joints> confidences;
};

Status parseFrameLine(std::string_view line, ParsedFrame& frame) {
  std::array<std::string_view, kMsrc12Columns + 1> fields;
  if (splitFields(line, fields) != kMsrc12Columns) {
    return Status(StatusCode::Malformed,
                  "expected 81 numbers (t, then x y z w for 20 joints), found " +
                      std::to_string(countFields(line)));
  }
  if (!parseWhole(fields[0], frame.microseconds)) {
    return Status(StatusCode::Malformed,
                  "time '" + std::string(fields[0]) + "' is not an integer number of microseconds",
                  Location{.field = "column 1"});
  }
  for (int joint = 0; joint < kMsrc12Joints; ++joint) {
    std::array<double, 4> xyzw{};
    for (int c = 0; c < 4; ++c) {
      const std::size_t column =
          1 + 4 * static_cast<std::size_t>(joint) + static_cast<std::size_t>(c);
      const std::string_view token = fields[column];
      if (!parseWhole(token, xyzw[static_cast<std::size_t>(c)]) ||
          !std::isfinite(xyzw[static_cast<std::size_t>(c)])) {
        return Status(StatusCode::Malformed, "'" + std::string(token) + "' is not a finite number",
                      Location{.field = "column " + std::to_string(column + 1) + " (" +
                                        JointSet::kinectV1().joint(joint).name + ")"});
      }
    }
    const auto j = static_cast<std::size_t>(joint);
    if (xyzw[3] == 0.0) {  // no skeleton in this frame
      frame.positions[j] = Eigen::Vector3f::Zero();
      frame.states[j] = TrackingState::NotTracked;
      frame.confidences[j] = 0.0F;
      continue;
    }
    // Kinect skeleton space (+x left, +y up, +z away) to the camera optical frame.
    frame.positions[j] = Eigen::Vector3f(static_cast<float>(-xyzw[0]), static_cast<float>(-xyzw[1]),
                                         static_cast<float>(xyzw[2]));
    frame.states[j] = TrackingState::Tracked;
    frame.confidences[j] = 1.0F;
  }
  return Status::ok();
}

std::int64_t closestFrame(const std::vector<std::int64_t>& times, std::int64_t t) {
  const auto after = std::lower_bound(times.begin(), times.end(), t);
  if (after == times.begin()) return 0;
  if (after == times.end()) return static_cast<std::int64_t>(times.size()) - 1;
  const auto before = after - 1;
  // Ties go to the earlier frame.
  return static_cast<std::int64_t>((t - *before <= *after - t ? before : after) - times.begin());
}

Status readTagstream(const std::filesystem::path& file, const std::vector<std::int64_t>& times,
                     std::vector<FrameMarker>& markers) {
  std::string text;
  SEGUE_RETURN_IF_ERROR(readWholeFile(file, text));
  bool sawHeader = false;
  Status status = forEachLine(text, [&](std::int64_t number, std::string_view line) -> Status {
    const Location where{.file = file.string(), .line = number};
    if (isBlank(line)) return Status::ok();
    if (!sawHeader) {
      sawHeader = true;
      if (line != "XQPCTick;Tag") {
        return Status(StatusCode::Malformed,
                      "expected the header 'XQPCTick;Tag', found '" + std::string(line) + "'",
                      where);
      }
      return Status::ok();
    }
    const std::size_t separator = line.find(';');
    std::int64_t tick = 0;
    if (separator == std::string_view::npos || !parseWhole(line.substr(0, separator), tick) ||
        tick < 0 || tick > std::numeric_limits<std::int64_t>::max() / 1000) {
      return Status(StatusCode::Malformed,
                    "expected 'tick;gesture' with a non-negative integer tick, found '" +
                        std::string(line) + "'",
                    where);
    }
    std::string_view tag = line.substr(separator + 1);
    tag.remove_prefix(std::min(tag.find_first_not_of(" \t"), tag.size()));
    const std::string_view gesture = tag.substr(0, tag.find_first_of(" \t"));
    if (gesture.empty()) return Status(StatusCode::Malformed, "the tag has no gesture id", where);
    const std::int64_t microseconds = msrc12TickToMicroseconds(tick);
    if (microseconds < times.front() - kTagSlackMicroseconds ||
        microseconds > times.back() + kTagSlackMicroseconds) {
      return Status(StatusCode::Malformed,
                    "tag at " + std::to_string(microseconds) + " us lies outside the recording (" +
                        std::to_string(times.front()) + " .. " + std::to_string(times.back()) +
                        " us)",
                    where);
    }
    markers.push_back(FrameMarker{closestFrame(times, microseconds), std::string(gesture)});
    return Status::ok();
  });
  if (status.isOk() && !sawHeader) {
    status = Status(StatusCode::Truncated, "empty tag file", Location{.file = file.string()});
  }
  return status;
}

}  // namespace

std::int64_t msrc12TickToMicroseconds(std::int64_t tick) {
  return (tick * 1000 + 49875 / 2) / 49875;
}

bool isMsrc12Csv(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::error_code error;
  if (extension != ".csv" || !std::filesystem::is_regular_file(file, error)) return false;
  std::ifstream in(file, std::ios::binary);
  std::string line;
  // A valid first line is under 1 kB; read at most a few kB.
  line.resize(4096);
  in.read(line.data(), static_cast<std::streamsize>(line.size()));
  line.resize(static_cast<std::size_t>(in.gcount()));
  const std::size_t end = line.find_first_of("\r\n");
  if (end == std::string::npos && line.size() == 4096) return false;
  ParsedFrame frame;
  return parseFrameLine(std::string_view(line).substr(0, end), frame).isOk();
}

std::optional<Msrc12Name> parseMsrc12Name(std::string_view stem) {
  // P<A>_<B>_<C>[A]_p<D>: four '_'-separated fields.
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t end = stem.find('_', start);
    fields.push_back(stem.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (fields.size() != 4 || fields[0].size() < 2 || fields[0][0] != 'P' || fields[3].size() < 2 ||
      fields[3][0] != 'p') {
    return std::nullopt;
  }
  auto number = [](std::string_view text, int& value) {
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    return error == std::errc() && end == text.data() + text.size();
  };
  std::string_view gestureText = fields[2];
  const bool twoInstructions = !gestureText.empty() && gestureText.back() == 'A';
  if (twoInstructions) gestureText.remove_suffix(1);
  Msrc12Name name;
  int first = 0;
  int second = 0;
  if (!number(fields[0].substr(1), first) || !number(fields[1], second) ||
      !number(gestureText, name.gesture) || !number(fields[3].substr(1), name.person)) {
    return std::nullopt;
  }
  if (name.gesture < 1 || name.gesture > 12 || name.person < 1) return std::nullopt;
  name.instruction =
      std::to_string(first) + "_" + std::to_string(second) + (twoInstructions ? "A" : "");
  return name;
}

Result<Capture> readMsrc12(const std::filesystem::path& csv) {
  std::string text;
  SEGUE_RETURN_IF_ERROR(readWholeFile(csv, text));

  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  std::vector<std::int64_t> times;
  const std::size_t maxFrames = std::min<std::size_t>(
      text.size() / kMinLineBytes + 1,
      static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1);
  track.reserve(static_cast<std::int64_t>(maxFrames));
  times.reserve(maxFrames);
  ParsedFrame frame;
  SEGUE_RETURN_IF_ERROR(forEachLine(text, [&](std::int64_t number, std::string_view line) {
    if (isBlank(line)) return Status::ok();
    const Location where{.file = csv.string(), .line = number};
    Status parsed = parseFrameLine(line, frame);
    if (!parsed.isOk()) return parsed.within(where);
    if (!times.empty() && frame.microseconds <= times.back()) {
      return Status(StatusCode::Malformed,
                    "time " + std::to_string(frame.microseconds) +
                        " us is not after the previous frame's " + std::to_string(times.back()),
                    where);
    }
    times.push_back(frame.microseconds);
    track.appendFrame(static_cast<double>(frame.microseconds - times.front()) * 1e-6,
                      frame.positions, frame.states, frame.confidences);
    return Status::ok();
  }));
  if (times.size() < 2) {
    return Status(StatusCode::Truncated,
                  "found " + std::to_string(times.size()) +
                      " frames; at least two are needed to tell the frame rate",
                  Location{.file = csv.string()});
  }

  // The Kinect drops frames now and then: the median step is the nominal rate.
  std::vector<std::int64_t> steps(times.size() - 1);
  for (std::size_t i = 1; i < times.size(); ++i)
    steps[i - 1] = times[i] - times[i - 1];
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2),
                   steps.end());
  const double fps = 1e6 / static_cast<double>(steps[steps.size() / 2]);

  Capture capture(csv.stem().string(), fps);
  capture.setSourcePath(csv);
  std::filesystem::path tags = csv;
  tags.replace_extension(".tagstream");
  std::error_code error;
  if (std::filesystem::exists(tags, error)) {
    SEGUE_RETURN_IF_ERROR(readTagstream(tags, times, capture.markers()));
  }
  capture.addTrack(std::move(track));
  SEGUE_RETURN_IF_ERROR(capture.validate());
  return capture;
}

}  // namespace segue
