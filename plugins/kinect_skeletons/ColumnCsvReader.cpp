#include "ColumnCsvReader.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>

#include "TextScanner.h"

namespace segue::plugins {
namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '"'))
    text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '"' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  return text;
}

// Cells split at the delimiter, except inside double quotes (RFC 4180: "a, b" is one cell). A
// quote inside a quoted cell ("") or a quote left open is refused: no number or column name
// Segue reads has one, so it means the row is not what it seems.
Result<std::vector<std::string_view>> splitCells(std::string_view line, char delimiter) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    std::size_t end = start;
    while (end < line.size() && line[end] == ' ')
      ++end;
    if (end < line.size() && line[end] == '"') {
      const std::size_t close = line.find('"', end + 1);
      if (close == std::string_view::npos) {
        return Status(StatusCode::Malformed, "cell " + std::to_string(cells.size() + 1) +
                                                 " opens a quote it never closes");
      }
      if (close + 1 < line.size() && line[close + 1] == '"') {
        return Status(StatusCode::Unsupported,
                      "cell " + std::to_string(cells.size() + 1) +
                          " holds a quote (\"\"): not a number or a column name");
      }
      end = close + 1;
    }
    end = line.find(delimiter, end);
    cells.push_back(trim(line.substr(start, end == std::string_view::npos ? end : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return cells;
}

// A UTF-8 byte order mark (spreadsheets write one) is not part of the first column's name.
std::string_view withoutByteOrderMark(std::string_view header) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (header.substr(0, kBom.size()) == kBom) header.remove_prefix(kBom.size());
  return header;
}

char delimiterOf(std::string_view header) {
  return header.find('\t') != std::string_view::npos ? '\t' : ',';
}

std::optional<TrackingState> parseState(std::string_view cell) {
  const std::string text = lower(cell);
  if (text == "2" || text == "tracked") return TrackingState::Tracked;
  if (text == "1" || text == "inferred") return TrackingState::Inferred;
  if (text == "0" || text == "nottracked" || text == "not_tracked") {
    return TrackingState::NotTracked;
  }
  return std::nullopt;
}

}  // namespace

Result<std::vector<std::string>> readCsvHeader(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line) || line.size() > (1U << 20U)) {
    return Status(StatusCode::Malformed, "no header row", Location{.file = file.string()});
  }
  const std::string_view header = withoutByteOrderMark(line);
  auto cells = splitCells(header, delimiterOf(header));
  if (!cells) return Status(cells.status()).within(Location{.file = file.string(), .line = 1});
  std::vector<std::string> names;
  for (std::string_view cell : *cells)
    names.emplace_back(cell);
  return names;
}

Result<ColumnMapping> kinectHeaderMapping(const std::vector<std::string>& header) {
  // Which built-in set names every joint the header mentions.
  std::map<std::string, JointColumns> byJoint;
  ColumnMapping mapping;
  for (const std::string& column : header) {
    const std::string key = lower(column);
    if (key == "time" || key == "time_s") mapping.timeColumn = column;
    if (key == "time_ms") mapping = ColumnMapping{.timeColumn = column, .secondsPerTimeUnit = 1e-3};
    if (key == "time_us") mapping = ColumnMapping{.timeColumn = column, .secondsPerTimeUnit = 1e-6};
    const auto separator = column.find_last_of("_.");
    if (separator == std::string::npos) continue;
    const std::string joint = column.substr(0, separator);
    const std::string axis = lower(column.substr(separator + 1));
    JointColumns& columns = byJoint[joint];
    columns.joint = joint;
    if (axis == "x") columns.x = column;
    if (axis == "y") columns.y = column;
    if (axis == "z") columns.z = column;
    if (axis == "state") columns.state = column;
  }
  for (auto& [joint, columns] : byJoint) {
    if (!columns.x.empty() && !columns.y.empty() && !columns.z.empty()) {
      mapping.joints.push_back(columns);
    }
  }
  if (mapping.joints.empty()) {
    return Status(StatusCode::Unsupported, "header names no <Joint>_X/_Y/_Z columns");
  }
  for (const char* setName : {"kinect_v2", "kinect_v1", "openni"}) {
    const JointSet* set = JointSet::builtIn(setName);
    const bool all = std::all_of(mapping.joints.begin(), mapping.joints.end(),
                                 [set](const JointColumns& c) { return set->indexOf(c.joint); });
    if (all) {
      mapping.jointSet = setName;
      return mapping;
    }
  }
  return Status(StatusCode::Unsupported,
                "joint columns do not all belong to one built-in joint set (e.g. " +
                    mapping.joints.front().joint + ")");
}

Result<ColumnMapping> readColumnMapping(const std::filesystem::path& file) {
  auto text = readTextFile(file, std::uint64_t{1} << 20U);
  if (!text) return text.status();
  ColumnMapping mapping;
  TextScanner lines(*text, file.string());
  while (!lines.atEnd()) {
    const std::int64_t lineNumber = lines.line();
    std::string_view content = lines.restOfLine();
    content = content.substr(0, content.find('#'));
    TextScanner words(content, file.string());
    const std::string keyword(words.token());
    std::vector<std::string> args;
    while (!words.atEnd())
      args.emplace_back(words.token());
    const Location where{.file = file.string(), .line = lineNumber};
    const auto numberArg = [&](std::size_t i, double& out) {
      return i < args.size() && parseDouble(args[i], out) && out > 0.0;
    };
    if (keyword.empty()) continue;
    if (keyword == "joint_set" && args.size() == 1) {
      if (JointSet::builtIn(args[0]) == nullptr) {
        return Status(StatusCode::Unsupported, "unknown joint set '" + args[0] + "'", where);
      }
      mapping.jointSet = args[0];
    } else if (keyword == "time" && (args.size() == 1 || args.size() == 2)) {
      mapping.timeColumn = args[0];
      if (args.size() == 2 && !numberArg(1, mapping.secondsPerTimeUnit)) {
        return Status(StatusCode::Malformed, "time unit must be a positive number", where);
      }
    } else if (keyword == "units" && args.size() == 1) {
      if (!numberArg(0, mapping.metresPerUnit)) {
        return Status(StatusCode::Malformed, "units must be a positive number", where);
      }
    } else if (keyword == "fps" && args.size() == 1) {
      if (!numberArg(0, mapping.fps) || !plausibleFrameRate(mapping.fps)) {
        return Status(StatusCode::Malformed, "fps must lie in (0, 10000]", where);
      }
    } else if (keyword == "space" && args.size() == 1 &&
               (args[0] == "kinect" || args[0] == "optical")) {
      mapping.kinectSpace = args[0] == "kinect";
    } else if (keyword == "joint" && (args.size() == 4 || args.size() == 5)) {
      mapping.joints.push_back(
          {args[0], args[1], args[2], args[3], args.size() == 5 ? args[4] : ""});
    } else {
      return Status(StatusCode::Malformed,
                    "expected joint_set, time, units, space, fps or joint with its arguments",
                    where);
    }
  }
  const JointSet* set = JointSet::builtIn(mapping.jointSet);
  for (const JointColumns& joint : mapping.joints) {
    if (!set->indexOf(joint.joint)) {
      return Status(StatusCode::Malformed,
                    "joint " + joint.joint + " is not in joint set " + mapping.jointSet,
                    Location{.file = file.string()});
    }
  }
  if (mapping.joints.empty()) {
    return Status(StatusCode::Malformed, "maps no joints", Location{.file = file.string()});
  }
  return mapping;
}

Result<Capture> readColumnCsv(const std::filesystem::path& file, const ColumnMapping& mapping) {
  const std::string name = file.string();
  const JointSet* set = JointSet::builtIn(mapping.jointSet);
  if (set == nullptr) {
    return Status(StatusCode::InvalidArgument, "unknown joint set " + mapping.jointSet,
                  Location{.file = name});
  }
  auto text = readTextFile(file);
  if (!text) return text.status();
  TextScanner lines(*text, name);
  const std::string_view headerLine = withoutByteOrderMark(lines.restOfLine());
  const char delimiter = delimiterOf(headerLine);
  const auto headerCells = splitCells(headerLine, delimiter);
  if (!headerCells) {
    return Status(headerCells.status()).within(Location{.file = name, .line = 1});
  }
  const std::vector<std::string_view>& header = *headerCells;
  const auto columnOf = [&](const std::string& column) -> Result<int> {
    if (column.empty()) return -1;
    const auto it = std::find(header.begin(), header.end(), column);
    if (it == header.end()) {
      return Status(StatusCode::Malformed, "header has no column '" + column + "'",
                    Location{.file = name, .line = 1});
    }
    return static_cast<int>(it - header.begin());
  };
  struct Columns {
    int joint, x, y, z, state;
  };
  std::vector<Columns> columns;
  for (const JointColumns& joint : mapping.joints) {
    Columns c{*set->indexOf(joint.joint), 0, 0, 0, -1};
    for (auto [target, columnName] : {std::pair{&c.x, &joint.x},
                                      {&c.y, &joint.y},
                                      {&c.z, &joint.z},
                                      {&c.state, &joint.state}}) {
      auto index = columnOf(*columnName);
      if (!index) return index.status();
      *target = *index;
    }
    columns.push_back(c);
  }
  auto timeColumn = columnOf(mapping.timeColumn);
  if (!timeColumn) return timeColumn.status();

  const int joints = set->size();
  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(*set));
  std::vector<Eigen::Vector3f> positions(static_cast<std::size_t>(joints));
  std::vector<TrackingState> states(static_cast<std::size_t>(joints));
  std::vector<float> confidences(static_cast<std::size_t>(joints));
  std::int64_t frame = 0;
  while (!lines.atEnd()) {
    const std::int64_t lineNumber = lines.line();
    const Location where{.file = name, .line = lineNumber, .frame = frame};
    const auto split = splitCells(lines.restOfLine(), delimiter);
    if (!split) return Status(split.status()).within(where);
    const std::vector<std::string_view>& cells = *split;
    if (cells.size() != header.size()) {
      return Status(StatusCode::Malformed,
                    "expected " + std::to_string(header.size()) +
                        " cells as in the header, found " + std::to_string(cells.size()),
                    where);
    }
    std::fill(positions.begin(), positions.end(), Eigen::Vector3f::Zero());
    std::fill(states.begin(), states.end(), TrackingState::NotTracked);
    std::fill(confidences.begin(), confidences.end(), 0.0F);
    for (const Columns& c : columns) {
      const auto cell = [&](int index) { return cells[static_cast<std::size_t>(index)]; };
      if (cell(c.x).empty() && cell(c.y).empty() && cell(c.z).empty()) continue;
      double x = 0, y = 0, z = 0;
      if (!parseDouble(cell(c.x), x) || !parseDouble(cell(c.y), y) || !parseDouble(cell(c.z), z)) {
        return Status(StatusCode::Malformed, "coordinates must be finite numbers",
                      Location{.file = name,
                               .line = lineNumber,
                               .frame = frame,
                               .field = set->joint(c.joint).name});
      }
      TrackingState state = TrackingState::Tracked;
      if (c.state >= 0) {
        const auto parsed = parseState(cell(c.state));
        if (!parsed) {
          return Status(StatusCode::Malformed,
                        "tracking state must be Tracked, Inferred, NotTracked or 2, 1, 0",
                        Location{.file = name,
                                 .line = lineNumber,
                                 .frame = frame,
                                 .field = set->joint(c.joint).name});
        }
        state = *parsed;
      }
      const double s = mapping.metresPerUnit;
      const auto j = static_cast<std::size_t>(c.joint);
      positions[j] = mapping.kinectSpace
                         ? kinectToOptical(x * s, y * s, z * s)
                         : Eigen::Vector3f(static_cast<float>(x * s), static_cast<float>(y * s),
                                           static_cast<float>(z * s));
      states[j] = state;
      confidences[j] = state == TrackingState::Tracked    ? 1.0F
                       : state == TrackingState::Inferred ? 0.5F
                                                          : 0.0F;
    }
    double time = static_cast<double>(frame) / mapping.fps;
    if (*timeColumn >= 0) {
      double raw = 0.0;
      if (!parseDouble(cells[static_cast<std::size_t>(*timeColumn)], raw)) {
        return Status(StatusCode::Malformed, "time must be a finite number", where);
      }
      time = raw * mapping.secondsPerTimeUnit;
      if (!track.empty() && !(time > track.timestamps().back())) {
        return Status(StatusCode::Malformed, "time must increase from row to row", where);
      }
    }
    track.appendFrame(time, positions, states, confidences);
    ++frame;
  }
  if (track.empty())
    return Status(StatusCode::Malformed, "no rows after the header", Location{.file = name});
  double fps = mapping.fps;
  if (*timeColumn >= 0 && track.frameCount() > 1) {
    fps = static_cast<double>(track.frameCount() - 1) /
          (track.timestamps().back() - track.timestamps().front());
  }
  Capture capture(file.stem().string(), fps);
  capture.setSourcePath(file);
  capture.addTrack(std::move(track));
  SEGUE_RETURN_IF_ERROR(capture.validate());
  return capture;
}

}  // namespace segue::plugins
