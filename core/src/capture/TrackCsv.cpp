#include "TrackCsv.h"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <system_error>
#include <vector>

#include "segue/capture/NativeFormat.h"
#include "segue/util/AtomicFile.h"

namespace segue {
namespace {

// A field as a message shows it: control characters (a NUL in a broken file) as \xNN, so that
// what is wrong is visible, and at most 40 characters of it.
std::string shown(std::string_view field) {
  std::string out;
  for (const char c : field.substr(0, 40)) {
    if (static_cast<unsigned char>(c) < 0x20U || c == 0x7F) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02X",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += escaped;
    } else {
      out += c;
    }
  }
  if (field.size() > 40) out += "...";
  return out;
}

constexpr std::array<const char*, kTrackCsvColumnsPerJoint> kJointColumnSuffixes{"_x", "_y", "_z",
                                                                                 "_state", "_conf"};

std::size_t columnCount(const JointSet& joints) {
  return 2 + kTrackCsvColumnsPerJoint * static_cast<std::size_t>(joints.size());
}

std::string columnName(const JointSet& joints, std::size_t column) {
  if (column == 0) return "frame";
  if (column == 1) return "timestamp";
  const std::size_t joint = (column - 2) / kTrackCsvColumnsPerJoint;
  return joints.joint(static_cast<int>(joint)).name +
         kJointColumnSuffixes[(column - 2) % kTrackCsvColumnsPerJoint];
}

// Fills `fields` (reused between rows, so a row costs no allocation).
void splitFields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

// Parses a whole field as T (float, double or int64); false when it is not exactly a number.
template <typename T>
bool parseNumber(std::string_view field, T& value) {
  const char* end = field.data() + field.size();
  const auto [stop, error] = std::from_chars(field.data(), end, value);
  return error == std::errc() && stop == end;
}

class RowParser {
 public:
  RowParser(const std::filesystem::path& file, const JointSet& joints)
      : file_(file.string()), joints_(joints), expectedColumns_(columnCount(joints)) {}

  Status fail(std::int64_t line, std::int64_t frame, std::size_t column,
              const std::string& message) const {
    return Status(
        StatusCode::Malformed, message,
        Location{.file = file_,
                 .line = line,
                 .frame = frame,
                 .field = column < expectedColumns_ ? "column " + columnName(joints_, column)
                                                    : std::string()});
  }

  Status checkHeader(std::string_view line) const {
    const std::string expected = trackCsvHeader(joints_);
    if (line == expected) return Status::ok();
    std::vector<std::string_view> found;
    splitFields(line, found);
    const std::string why =
        "header must be 'frame,timestamp' then x, y, z, state, conf for each "
        "of the " +
        std::to_string(joints_.size()) + " joints of " + joints_.name();
    if (found.size() != expectedColumns_) {
      return fail(1, -1, expectedColumns_,
                  "header has " + std::to_string(found.size()) + " columns; expected " +
                      std::to_string(expectedColumns_) + " (" + why + ")");
    }
    for (std::size_t c = 0; c < found.size(); ++c) {
      if (found[c] != columnName(joints_, c)) {
        return fail(1, -1, expectedColumns_,
                    "header column " + std::to_string(c + 1) + " is '" + shown(found[c]) +
                        "'; expected '" + columnName(joints_, c) + "' (" + why + ")");
      }
    }
    return fail(1, -1, expectedColumns_, why);
  }

  // Parses one data row into the caller's buffers.
  Status parseRow(std::string_view line, std::int64_t lineNumber, std::int64_t frame,
                  double previousTimestamp, double& timestamp,
                  std::vector<Eigen::Vector3f>& positions, std::vector<TrackingState>& states,
                  std::vector<float>& confidences) {
    std::vector<std::string_view>& fields = fields_;
    splitFields(line, fields);
    if (fields.size() != expectedColumns_) {
      return fail(lineNumber, frame, expectedColumns_,
                  "row has " + std::to_string(fields.size()) + " fields; expected " +
                      std::to_string(expectedColumns_) + " (frame, timestamp and " +
                      std::to_string(kTrackCsvColumnsPerJoint) + " per joint for the " +
                      std::to_string(joints_.size()) + " joints of " + joints_.name() + ")");
    }
    std::int64_t frameColumn = 0;
    if (!parseNumber(fields[0], frameColumn) || frameColumn != frame) {
      return fail(lineNumber, frame, 0,
                  "is '" + shown(fields[0]) + "'; expected " + std::to_string(frame) +
                      " (rows are consecutive frames from 0)");
    }
    if (!parseNumber(fields[1], timestamp) || !std::isfinite(timestamp)) {
      return fail(lineNumber, frame, 1,
                  "is '" + shown(fields[1]) + "'; expected a finite time in seconds");
    }
    if (frame > 0 && !(timestamp > previousTimestamp)) {
      return fail(lineNumber, frame, 1,
                  "timestamp " + std::string(fields[1]) +
                      " s is not after the previous row's; timestamps must increase");
    }
    for (std::size_t j = 0; j < positions.size(); ++j) {
      const std::size_t base = 2 + j * kTrackCsvColumnsPerJoint;
      for (std::size_t axis = 0; axis < 3; ++axis) {
        float coordinate = 0.0F;
        if (!parseNumber(fields[base + axis], coordinate) || !std::isfinite(coordinate)) {
          return fail(
              lineNumber, frame, base + axis,
              "is '" + shown(fields[base + axis]) + "'; expected a finite coordinate in metres");
        }
        positions[j][static_cast<Eigen::Index>(axis)] = coordinate;
      }
      const std::string_view state = fields[base + 3];
      if (state.size() != 1 || state[0] < '0' || state[0] > '2') {
        return fail(
            lineNumber, frame, base + 3,
            "is '" + shown(state) + "'; expected 0 (not tracked), 1 (inferred) or 2 (tracked)");
      }
      states[j] = static_cast<TrackingState>(state[0] - '0');
      float confidence = 0.0F;
      if (!parseNumber(fields[base + 4], confidence) ||
          !(confidence >= 0.0F && confidence <= 1.0F)) {
        return fail(lineNumber, frame, base + 4,
                    "is '" + shown(fields[base + 4]) + "'; expected a confidence in [0, 1]");
      }
      confidences[j] = confidence;
    }
    return Status::ok();
  }

 private:
  std::string file_;
  const JointSet& joints_;
  std::size_t expectedColumns_;
  std::vector<std::string_view> fields_;
};

void appendNumber(std::string& row, auto value) {
  std::array<char, 40> text{};
  const auto [end, error] = std::to_chars(text.data(), text.data() + text.size(), value);
  (void)error;  // 40 characters hold any float, double or int64
  row.append(text.data(), end);
}

bool nameFitsCsv(const std::string& name) {
  return name.find_first_of(",\"\r\n") == std::string::npos;
}

}  // namespace

std::string trackCsvHeader(const JointSet& joints) {
  std::string header = "frame,timestamp";
  for (const Joint& joint : joints.joints()) {
    for (const char* suffix : kJointColumnSuffixes) {
      header += ',';
      header += joint.name;
      header += suffix;
    }
  }
  return header;
}

Result<SkeletonTrack> readTrackCsv(const std::filesystem::path& file, std::string name,
                                   TrackRole role, std::shared_ptr<const JointSet> joints,
                                   std::int64_t expectedFrames) {
  const Location here{.file = file.string()};
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    return Status(StatusCode::NotFound, "track file does not exist", here);
  }
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) return Status(StatusCode::IoError, "cannot read: " + error.message(), here);
  // Every row holds at least one character per field plus its separators.
  const std::uintmax_t minRowBytes = 2 * columnCount(*joints);
  const std::uintmax_t maxRows = (size + 1) / minRowBytes;
  if (expectedFrames < 0 || static_cast<std::uintmax_t>(expectedFrames) > maxRows) {
    return Status(StatusCode::Malformed,
                  "capture.json declares " + std::to_string(expectedFrames) +
                      " frames but this file of " + std::to_string(size) +
                      " bytes can hold at most " + std::to_string(maxRows) + " rows",
                  here);
  }
  std::ifstream stream(file, std::ios::binary);
  if (!stream) return Status(StatusCode::IoError, "cannot open for reading", here);

  RowParser parser(file, *joints);
  std::string line;
  if (!std::getline(stream, line)) {
    return Status(StatusCode::Truncated, "file is empty; expected the header line",
                  Location{.file = here.file, .line = 1});
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  SEGUE_RETURN_IF_ERROR(parser.checkHeader(line));

  SkeletonTrack track(std::move(name), role, joints);
  track.reserve(expectedFrames);
  const auto jointCount = static_cast<std::size_t>(joints->size());
  std::vector<Eigen::Vector3f> positions(jointCount);
  std::vector<TrackingState> states(jointCount);
  std::vector<float> confidences(jointCount);
  std::int64_t lineNumber = 1;
  std::int64_t frame = 0;
  double previousTimestamp = 0.0;
  while (std::getline(stream, line)) {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (frame >= expectedFrames) {
      return Status(
          StatusCode::Malformed,
          "more rows than the " + std::to_string(expectedFrames) + " frames capture.json declares",
          Location{.file = here.file, .line = lineNumber, .frame = frame});
    }
    double timestamp = 0.0;
    SEGUE_RETURN_IF_ERROR(parser.parseRow(line, lineNumber, frame, previousTimestamp, timestamp,
                                          positions, states, confidences));
    track.appendFrame(timestamp, positions, states, confidences);
    previousTimestamp = timestamp;
    ++frame;
  }
  if (stream.bad()) return Status(StatusCode::IoError, "read failed", here);
  if (frame != expectedFrames) {
    return Status(StatusCode::Malformed,
                  "file holds " + std::to_string(frame) + " frames; capture.json declares " +
                      std::to_string(expectedFrames),
                  Location{.file = here.file, .line = lineNumber});
  }
  return track;
}

Status writeTrackCsv(const SkeletonTrack& track, const std::filesystem::path& file) {
  const Location here{.file = file.string()};
  for (const Joint& joint : track.jointSet().joints()) {
    if (!nameFitsCsv(joint.name)) {
      return Status(StatusCode::InvalidArgument,
                    "joint name '" + joint.name + "' holds a comma, quote or line break",
                    Location{.file = here.file, .field = "track " + track.name()});
    }
  }
  if (Status valid = track.validate(); !valid) {
    return Status(StatusCode::InvalidArgument, valid.message(), valid.where()).within(here);
  }
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    for (int j = 0; j < track.jointCount(); ++j) {
      if (!track.position(f, j).allFinite()) {
        return Status(StatusCode::InvalidArgument,
                      "position of a not-tracked joint is NaN or infinite; the format stores "
                      "finite numbers only",
                      Location{.file = here.file,
                               .frame = f,
                               .field = "track " + track.name() + ", joint " +
                                        track.jointSet().joint(j).name});
      }
    }
  }
  // Rows go out in blocks of about 1 MB; every write, the flush and the close are checked.
  AtomicFileWriter out(file);
  std::string block = trackCsvHeader(track.jointSet());
  block += '\n';
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    appendNumber(block, f);
    block += ',';
    appendNumber(block, track.timestamp(f));
    const auto positions = track.positions(f);
    const auto states = track.states(f);
    const auto confidences = track.confidences(f);
    for (std::size_t j = 0; j < positions.size(); ++j) {
      for (Eigen::Index axis = 0; axis < 3; ++axis) {
        block += ',';
        appendNumber(block, positions[j][axis]);
      }
      block += ',';
      block += static_cast<char>('0' + static_cast<int>(states[j]));
      block += ',';
      appendNumber(block, confidences[j]);
    }
    block += '\n';
    if (block.size() > (1U << 20U)) {
      SEGUE_RETURN_IF_ERROR(out.append(block));
      block.clear();
    }
  }
  SEGUE_RETURN_IF_ERROR(out.append(block));
  return out.commit();
}

Status exportTrackCsv(const SkeletonTrack& track, const std::filesystem::path& file) {
  // Written beside the target, then renamed over it: a reader never sees half a file.
  return writeTrackCsv(track, file);
}

}  // namespace segue
