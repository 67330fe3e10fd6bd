#include "C3dReader.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace segue::plugins {
namespace {

constexpr std::size_t kBlock = 512;

enum class Processor : std::uint8_t { Intel = 84, Dec = 85, Mips = 86 };

// Numbers in the processor's byte order and float format.
class Numbers {
 public:
  Numbers(std::span<const std::uint8_t> bytes, Processor processor)
      : bytes_(bytes), processor_(processor) {}

  bool has(std::size_t at, std::size_t size) const {
    return at <= bytes_.size() && size <= bytes_.size() - at;
  }
  std::uint16_t u16(std::size_t at) const {
    const auto a = bytes_[at];
    const auto b = bytes_[at + 1];
    return processor_ == Processor::Mips ? static_cast<std::uint16_t>(a << 8U | b)
                                         : static_cast<std::uint16_t>(b << 8U | a);
  }
  std::int16_t i16(std::size_t at) const { return static_cast<std::int16_t>(u16(at)); }
  std::int8_t i8(std::size_t at) const { return static_cast<std::int8_t>(bytes_[at]); }
  std::uint8_t u8(std::size_t at) const { return bytes_[at]; }
  float f32(std::size_t at) const {
    const std::uint8_t* p = bytes_.data() + at;
    std::uint32_t bits = 0;
    switch (processor_) {
      case Processor::Intel:
        bits = std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8U | std::uint32_t{p[2]} << 16U |
               std::uint32_t{p[3]} << 24U;
        return std::bit_cast<float>(bits);
      case Processor::Mips:
        bits = std::uint32_t{p[3]} | std::uint32_t{p[2]} << 8U | std::uint32_t{p[1]} << 16U |
               std::uint32_t{p[0]} << 24U;
        return std::bit_cast<float>(bits);
      case Processor::Dec: {
        // VAX F floating point: the 16-bit halves swapped relative to IEEE, and an exponent
        // bias two higher (a factor of 4).
        bits = std::uint32_t{p[2]} | std::uint32_t{p[3]} << 8U | std::uint32_t{p[0]} << 16U |
               std::uint32_t{p[1]} << 24U;
        return std::bit_cast<float>(bits) / 4.0F;
      }
    }
    return 0.0F;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  Processor processor_;
};

struct Parameter {
  int type = 0;  // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dimensions;
  std::size_t data = 0;  // offset of the values in the file
  std::size_t count() const {
    std::size_t n = 1;
    for (const int d : dimensions)
      n *= static_cast<std::size_t>(d);
    return n;
  }
};

std::string numberText(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::string upper(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return text;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\0'))
    text.pop_back();
  std::size_t first = 0;
  while (first < text.size() && text[first] == ' ')
    ++first;
  return text.substr(first);
}

class ParameterSection {
 public:
  // Reads the linked group and parameter records that start at `at`.
  Status read(const Numbers& numbers, std::size_t at, const Location& where) {
    std::map<int, std::string> groups;
    struct Pending {
      int group;
      std::string name;
      Parameter parameter;
    };
    std::vector<Pending> pending;
    for (int record = 0; record < 65536; ++record) {
      if (!numbers.has(at, 2)) {
        return Status(StatusCode::Truncated,
                      "the parameter section ends inside a record at byte " + std::to_string(at),
                      where);
      }
      const int nameLength = std::abs(numbers.i8(at));
      const int id = numbers.i8(at + 1);
      if (nameLength == 0 || id == 0) break;  // the end of the section
      if (!numbers.has(at + 2, static_cast<std::size_t>(nameLength) + 2)) {
        return Status(StatusCode::Truncated,
                      "the parameter section ends inside a record at byte " + std::to_string(at),
                      where);
      }
      std::string name(static_cast<std::size_t>(nameLength), ' ');
      for (int c = 0; c < nameLength; ++c)
        name[static_cast<std::size_t>(c)] = static_cast<char>(numbers.u8(at + 2 + c));
      const std::size_t offsetField = at + 2 + static_cast<std::size_t>(nameLength);
      const int next = numbers.i16(offsetField);
      if (id < 0) {
        groups[-id] = upper(trimmed(name));
      } else {
        Parameter parameter;
        std::size_t cursor = offsetField + 2;
        if (!numbers.has(cursor, 2)) {
          return Status(StatusCode::Truncated, "parameter " + name + " ends before its type",
                        where);
        }
        parameter.type = numbers.i8(cursor);
        const int dimensionCount = numbers.u8(cursor + 1);
        cursor += 2;
        if (parameter.type != -1 && parameter.type != 1 && parameter.type != 2 &&
            parameter.type != 4) {
          return Status(StatusCode::Malformed,
                        "parameter " + name + " has type " + std::to_string(parameter.type) +
                            " (C3D knows -1, 1, 2 and 4) at byte " + std::to_string(at),
                        where);
        }
        if (!numbers.has(cursor, static_cast<std::size_t>(dimensionCount))) {
          return Status(StatusCode::Truncated, "parameter " + name + " ends in its dimensions",
                        where);
        }
        for (int d = 0; d < dimensionCount; ++d)
          parameter.dimensions.push_back(numbers.u8(cursor + static_cast<std::size_t>(d)));
        cursor += static_cast<std::size_t>(dimensionCount);
        parameter.data = cursor;
        const std::size_t bytes =
            parameter.count() * static_cast<std::size_t>(std::abs(parameter.type));
        if (!numbers.has(cursor, bytes)) {
          return Status(StatusCode::Truncated,
                        "parameter " + name + " needs " + std::to_string(bytes) +
                            " bytes of values past the end of the file",
                        where);
        }
        pending.push_back({id, upper(trimmed(name)), parameter});
      }
      if (next <= 0) break;  // the last record
      at = offsetField + static_cast<std::size_t>(next);
    }
    for (const Pending& p : pending) {
      const auto group = groups.find(p.group);
      if (group != groups.end()) parameters_[group->second + ":" + p.name] = p.parameter;
    }
    return Status::ok();
  }

  const Parameter* find(const std::string& key) const {
    const auto it = parameters_.find(key);
    return it == parameters_.end() ? nullptr : &it->second;
  }

  std::optional<double> number(const Numbers& numbers, const std::string& key) const {
    const Parameter* p = find(key);
    if (p == nullptr || p->count() == 0) return std::nullopt;
    switch (p->type) {
      case 1:
        return static_cast<double>(numbers.u8(p->data));
      case 2:
        return static_cast<double>(numbers.u16(p->data));  // counts: unsigned
      case 4:
        return static_cast<double>(numbers.f32(p->data));
      default:
        return std::nullopt;
    }
  }

  // A character parameter's strings: dimensions (width, count), or one string of width.
  std::vector<std::string> strings(const Numbers& numbers, const std::string& key) const {
    std::vector<std::string> values;
    const Parameter* p = find(key);
    if (p == nullptr || p->type != -1 || p->dimensions.empty()) return values;
    const auto width = static_cast<std::size_t>(p->dimensions[0]);
    const std::size_t count =
        p->dimensions.size() >= 2 ? p->count() / std::max<std::size_t>(width, 1) : 1;
    for (std::size_t i = 0; i < count; ++i) {
      std::string value(width, ' ');
      for (std::size_t c = 0; c < width; ++c)
        value[c] = static_cast<char>(numbers.u8(p->data + i * width + c));
      values.push_back(trimmed(value));
    }
    return values;
  }

 private:
  std::map<std::string, Parameter> parameters_;
};

}  // namespace

Result<C3dTrial> parseC3d(std::span<const std::uint8_t> bytes, const std::string& sourceName,
                          const C3dOptions& options) {
  const Location where{.file = sourceName};
  if (bytes.size() < kBlock) {
    return Status(StatusCode::Truncated,
                  "a C3D file starts with a 512-byte header block; this one has " +
                      std::to_string(bytes.size()) + " bytes",
                  where);
  }
  if (bytes[1] != 0x50) {
    return Status(StatusCode::Malformed, "not a C3D file: its second byte is not 0x50", where);
  }
  const std::size_t parameterStart = (static_cast<std::size_t>(bytes[0]) - 1) * kBlock;
  if (bytes[0] == 0 || parameterStart + 4 > bytes.size()) {
    return Status(StatusCode::Truncated,
                  "the parameter section (block " + std::to_string(bytes[0]) +
                      ") is beyond the end of the file",
                  where);
  }
  const int processorCode = bytes[parameterStart + 3];
  if (processorCode < 84 || processorCode > 86) {
    return Status(StatusCode::Malformed,
                  "unknown processor type " + std::to_string(processorCode) +
                      " (84 Intel, 85 DEC, 86 MIPS) at byte " + std::to_string(parameterStart + 3),
                  where);
  }
  const auto processor = static_cast<Processor>(processorCode);
  const Numbers numbers(bytes, processor);
  ParameterSection parameters;
  SEGUE_RETURN_IF_ERROR(parameters.read(numbers, parameterStart + 4, where));

  C3dTrial trial;
  trial.processor = processor == Processor::Intel ? "Intel"
                    : processor == Processor::Dec ? "DEC"
                                                  : "MIPS";
  const std::int64_t headerPoints = numbers.u16(2);
  const std::int64_t analogPerFrame = numbers.u16(4);
  const std::int64_t first = numbers.u16(6);
  const std::int64_t last = numbers.u16(8);
  double scale = numbers.f32(12);
  std::int64_t dataStart = numbers.u16(16);
  double rate = numbers.f32(20);
  // Counts read from the parameters (a float parameter may hold anything) must be whole words.
  const auto count = [](std::optional<double> value, std::int64_t fallback) {
    return value && *value >= 0.0 && *value <= 65535.0 ? static_cast<std::int64_t>(*value)
                                                       : fallback;
  };
  const std::int64_t points = count(parameters.number(numbers, "POINT:USED"), headerPoints);
  scale = parameters.number(numbers, "POINT:SCALE").value_or(scale);
  rate = parameters.number(numbers, "POINT:RATE").value_or(rate);
  dataStart = count(parameters.number(numbers, "POINT:DATA_START"), dataStart);
  if (last < first) {
    return Status(StatusCode::Malformed,
                  "the header's last frame " + std::to_string(last) + " is before its first " +
                      std::to_string(first),
                  where);
  }
  std::int64_t declared = last - first + 1;
  // POINT:FRAMES holds counts past 65535 frames (as an unsigned word or a float).
  if (const auto frames = parameters.number(numbers, "POINT:FRAMES");
      frames && *frames > static_cast<double>(declared) && *frames < 1e9) {
    declared = static_cast<std::int64_t>(*frames);
  }
  if (!std::isfinite(scale) || scale == 0.0) {
    return Status(StatusCode::Malformed,
                  "POINT:SCALE is " + numberText(scale) + " (it must be a non-zero number)", where);
  }
  if (!plausibleFrameRate(rate)) {
    return Status(StatusCode::Malformed,
                  "the point rate " + numberText(rate) + " Hz is not a frame rate", where);
  }
  trial.floatStorage = scale < 0.0;
  trial.rate = rate;
  trial.firstFrame = first;
  trial.declaredFrames = declared;
  trial.units = trimmed(parameters.strings(numbers, "POINT:UNITS").empty()
                            ? std::string()
                            : parameters.strings(numbers, "POINT:UNITS").front());
  if (const auto right = parameters.strings(numbers, "POINT:X_SCREEN"); !right.empty())
    trial.rightAxis = upper(right.front());
  if (const auto up = parameters.strings(numbers, "POINT:Y_SCREEN"); !up.empty())
    trial.upAxis = upper(up.front());

  trial.labels = parameters.strings(numbers, "POINT:LABELS");
  for (const std::string& more : parameters.strings(numbers, "POINT:LABELS2"))
    trial.labels.push_back(more);
  trial.labels.resize(static_cast<std::size_t>(points));
  for (std::size_t i = 0; i < trial.labels.size(); ++i) {
    if (trial.labels[i].empty()) trial.labels[i] = "marker_" + std::to_string(i + 1);
  }
  // Duplicate labels get a suffix (_2, _3, ...): joint names must be unique.
  std::set<std::string> taken;
  for (std::string& label : trial.labels) {
    const std::string base = label;
    for (int copy = 2; !taken.insert(label).second; ++copy)
      label = base + "_" + std::to_string(copy);
  }

  const std::size_t word = trial.floatStorage ? 4 : 2;
  const std::size_t frameBytes =
      (static_cast<std::size_t>(points) * 4 + static_cast<std::size_t>(analogPerFrame)) * word;
  const std::size_t dataOffset =
      dataStart > 0 ? static_cast<std::size_t>(dataStart - 1) * kBlock : 0;
  if (dataStart <= 0 || dataOffset > bytes.size()) {
    return Status(
        StatusCode::Truncated,
        "the data (block " + std::to_string(dataStart) + ") is beyond the end of the file", where);
  }
  if (frameBytes == 0) {
    return Status(StatusCode::Malformed, "the file has neither points nor analog samples", where);
  }
  const auto available = static_cast<std::int64_t>((bytes.size() - dataOffset) / frameBytes);
  std::int64_t frames = declared;
  if (available < declared) {
    if (!options.keepTruncated || available == 0) {
      return Status(StatusCode::Truncated,
                    "the header declares " + std::to_string(declared) +
                        " frames but the file holds data for " + std::to_string(available) +
                        " (it ends at byte " + std::to_string(bytes.size()) + ")" +
                        (available > 0 ? "; the importer option truncated=keep (--option "
                                         "truncated=keep) reads those " +
                                             std::to_string(available)
                                       : std::string()),
                    where);
    }
    frames = available;
  }
  trial.frames = frames;
  const std::size_t samples = static_cast<std::size_t>(frames) * static_cast<std::size_t>(points);
  trial.points.resize(samples);
  trial.measured.resize(samples);
  trial.residuals.resize(samples);
  for (std::int64_t f = 0; f < frames; ++f) {
    const std::size_t frameAt = dataOffset + static_cast<std::size_t>(f) * frameBytes;
    for (std::int64_t p = 0; p < points; ++p) {
      const std::size_t at = frameAt + static_cast<std::size_t>(p) * 4 * word;
      const std::size_t sample = static_cast<std::size_t>(f * points + p);
      Eigen::Vector3f position;
      double residualWord = 0.0;
      if (trial.floatStorage) {
        position = {numbers.f32(at), numbers.f32(at + 4), numbers.f32(at + 8)};
        residualWord = numbers.f32(at + 12);
      } else {
        position = Eigen::Vector3f(static_cast<float>(numbers.i16(at) * scale),
                                   static_cast<float>(numbers.i16(at + 2) * scale),
                                   static_cast<float>(numbers.i16(at + 4) * scale));
        residualWord = numbers.i16(at + 6);
      }
      // A negative residual word: the marker was not seen.
      const bool seen = residualWord >= 0.0 && position.allFinite();
      trial.points[sample] = seen ? position : Eigen::Vector3f::Zero();
      trial.measured[sample] = seen ? 1 : 0;
      trial.residuals[sample] =
          seen ? static_cast<float>(
                     (static_cast<std::int64_t>(std::min(residualWord, 65535.0)) & 0xFF) *
                     std::abs(scale))
               : -1.0F;
    }
  }
  return trial;
}

Result<C3dTrial> readC3d(const std::filesystem::path& file, const C3dOptions& options) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Status(StatusCode::IoError, "cannot open", {.file = file.string()});
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) return Status(StatusCode::IoError, "cannot read", {.file = file.string()});
  return parseC3d(bytes, file.string(), options);
}

std::vector<std::vector<int>> plugInGaitSkeleton(const std::vector<std::string>& labels) {
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const std::size_t colon = labels[i].rfind(':');
    index[upper(colon == std::string::npos ? labels[i] : labels[i].substr(colon + 1))] =
        static_cast<int>(i);
  }
  // Kinect v1 order: HipCenter, Spine, ShoulderCenter, Head, then left arm, right arm, left
  // leg, right leg (shoulder, elbow, wrist, hand / hip, knee, ankle, foot).
  const std::vector<std::vector<std::string>> recipe = {{"LASI", "RASI", "LPSI", "RPSI"},
                                                        {"T10", "STRN"},
                                                        {"C7", "CLAV"},
                                                        {"LFHD", "RFHD", "LBHD", "RBHD"},
                                                        {"LSHO"},
                                                        {"LELB"},
                                                        {"LWRA", "LWRB"},
                                                        {"LFIN"},
                                                        {"RSHO"},
                                                        {"RELB"},
                                                        {"RWRA", "RWRB"},
                                                        {"RFIN"},
                                                        {"LASI", "LPSI"},
                                                        {"LKNE"},
                                                        {"LANK"},
                                                        {"LTOE"},
                                                        {"RASI", "RPSI"},
                                                        {"RKNE"},
                                                        {"RANK"},
                                                        {"RTOE"}};
  std::vector<std::vector<int>> joints;
  for (const auto& markers : recipe) {
    std::vector<int> found;
    for (const std::string& marker : markers) {
      const auto it = index.find(marker);
      if (it == index.end()) {
        found.clear();
        break;
      }
      found.push_back(it->second);
    }
    joints.push_back(found);
  }
  return joints;
}

namespace {

// The unit axis a screen axis names ("+X", "-Z"), in lab coordinates.
std::optional<Eigen::Vector3f> screenAxis(const std::string& text) {
  if (text.size() != 2 || (text[0] != '+' && text[0] != '-')) return std::nullopt;
  const float sign = text[0] == '-' ? -1.0F : 1.0F;
  switch (text[1]) {
    case 'X':
      return Eigen::Vector3f(sign, 0.0F, 0.0F);
    case 'Y':
      return Eigen::Vector3f(0.0F, sign, 0.0F);
    case 'Z':
      return Eigen::Vector3f(0.0F, 0.0F, sign);
    default:
      return std::nullopt;
  }
}

}  // namespace

Result<Capture> c3dToCapture(const C3dTrial& trial, const std::string& name,
                             const C3dOptions& options, const std::string& sourceName) {
  const Location where{.file = sourceName};
  double metresPerUnit = options.metresPerUnit;
  if (metresPerUnit <= 0.0) {
    const std::string units = upper(trial.units);
    if (units == "MM" || units.empty())
      metresPerUnit = 0.001;  // the common default
    else if (units == "CM")
      metresPerUnit = 0.01;
    else if (units == "M")
      metresPerUnit = 1.0;
    else {
      return Status(StatusCode::Unsupported,
                    "POINT:UNITS is '" + trial.units +
                        "'; give the option metres_per_unit to say what it means",
                    where);
    }
  }
  const auto right = screenAxis(trial.rightAxis);
  const auto up = screenAxis(trial.upAxis);
  if (!right || !up || std::abs(right->dot(*up)) > 0.5F) {
    return Status(StatusCode::Malformed,
                  "POINT:X_SCREEN '" + trial.rightAxis + "' and POINT:Y_SCREEN '" + trial.upAxis +
                      "' are not two different axes",
                  where);
  }
  // Lab to optical: right stays x, up becomes -y, and z points away from the viewer of the
  // screen the two axes describe.
  Eigen::Matrix3f rotation;
  rotation.row(0) = *right;
  rotation.row(1) = -*up;
  rotation.row(2) = -right->cross(*up);
  const auto markers = static_cast<int>(trial.labels.size());
  std::vector<Eigen::Vector3f> optical(trial.points.size());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::int64_t seen = 0;
  for (std::size_t i = 0; i < trial.points.size(); ++i) {
    optical[i] = rotation * (trial.points[i] * static_cast<float>(metresPerUnit));
    if (trial.measured[i] != 0) {
      sum += optical[i].cast<double>();
      ++seen;
    }
  }
  // The lab's floor (up = 0) 1 m below the camera; the markers' centre straight ahead.
  const Eigen::Vector3d centre =
      seen > 0 ? Eigen::Vector3d(sum / static_cast<double>(seen)) : Eigen::Vector3d::Zero();
  const Eigen::Vector3f shift(static_cast<float>(-centre.x()), 1.0F,
                              static_cast<float>(options.cameraDistance - centre.z()));
  for (auto& p : optical)
    p += shift;

  // The markers: a root at their centroid, each marker a joint under it.
  std::vector<Joint> joints{{.name = "centroid", .parent = -1, .anatomy = Anatomy::Other}};
  for (const std::string& label : trial.labels)
    joints.push_back({.name = label == "centroid" ? "centroid_marker" : label,
                      .parent = 0,
                      .anatomy = Anatomy::Other});
  auto markerSet = JointSet::create("c3d_markers", joints);
  if (!markerSet) {
    Status failed = markerSet.status();
    return failed.within(where);
  }
  const auto pig = plugInGaitSkeleton(trial.labels);
  const auto pigJoints =
      std::count_if(pig.begin(), pig.end(), [](const auto& m) { return !m.empty(); });
  const bool landmarks = pigJoints >= 12;
  SkeletonTrack markerTrack("markers", landmarks ? TrackRole::Derived : TrackRole::Sensor,
                            std::make_shared<const JointSet>(std::move(markerSet).value()));
  SkeletonTrack skeleton("landmarks", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  markerTrack.reserve(trial.frames);
  std::vector<Eigen::Vector3f> positions;
  std::vector<TrackingState> states;
  std::vector<float> confidences;
  for (std::int64_t f = 0; f < trial.frames; ++f) {
    const std::size_t row = static_cast<std::size_t>(f) * static_cast<std::size_t>(markers);
    positions.assign(static_cast<std::size_t>(markers) + 1, Eigen::Vector3f::Zero());
    states.assign(positions.size(), TrackingState::NotTracked);
    confidences.assign(positions.size(), 0.0F);
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    int counted = 0;
    for (int m = 0; m < markers; ++m) {
      if (trial.measured[row + static_cast<std::size_t>(m)] == 0) continue;
      positions[static_cast<std::size_t>(m) + 1] = optical[row + static_cast<std::size_t>(m)];
      states[static_cast<std::size_t>(m) + 1] = TrackingState::Tracked;
      confidences[static_cast<std::size_t>(m) + 1] = 1.0F;
      centroid += optical[row + static_cast<std::size_t>(m)];
      ++counted;
    }
    if (counted > 0) {
      positions[0] = centroid / static_cast<float>(counted);
      states[0] = TrackingState::Inferred;
      confidences[0] = 1.0F;
    }
    const double time = static_cast<double>(f) / trial.rate;
    markerTrack.appendFrame(time, positions, states, confidences);
    if (!landmarks) continue;
    positions.assign(pig.size(), Eigen::Vector3f::Zero());
    states.assign(pig.size(), TrackingState::NotTracked);
    confidences.assign(pig.size(), 0.0F);
    for (std::size_t j = 0; j < pig.size(); ++j) {
      if (pig[j].empty()) continue;
      Eigen::Vector3f mean = Eigen::Vector3f::Zero();
      bool complete = true;
      for (const int m : pig[j]) {
        complete = complete && trial.measured[row + static_cast<std::size_t>(m)] != 0;
        mean += optical[row + static_cast<std::size_t>(m)];
      }
      if (!complete) continue;
      positions[j] = mean / static_cast<float>(pig[j].size());
      states[j] = TrackingState::Tracked;
      confidences[j] = 1.0F;
    }
    skeleton.appendFrame(time, positions, states, confidences);
  }
  Capture capture(name, trial.rate);
  if (landmarks) capture.addTrack(std::move(skeleton));
  capture.addTrack(std::move(markerTrack));
  return capture;
}

}  // namespace segue::plugins
