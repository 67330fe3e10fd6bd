#include "OniRecording.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>

namespace segue::plugins {
namespace {

constexpr std::size_t kFileHeaderSize = 24;
constexpr std::size_t kRecordHeaderSize = 28;
constexpr std::uint32_t kRecordMagic = 0x0052494EU;  // "NIR\0"
constexpr std::uint32_t kMaxFieldsSize = 1U << 20U;
constexpr std::uint32_t kMaxPayloadSize = 256U << 20U;

enum RecordType : std::uint32_t {
  kNodeAdded_1_0_0_4 = 0x02,
  kIntProperty = 0x03,
  kRealProperty = 0x04,
  kGeneralProperty = 0x06,
  kNewData = 0x0A,
  kEnd = 0x0B,
  kNodeAdded_1_0_0_5 = 0x0C,
  kNodeAdded = 0x0D,
};

// Little-endian reads from a record's fields, refusing to run past their end.
class FieldReader {
 public:
  FieldReader(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  bool u32(std::uint32_t& value) { return read(&value, 4); }
  bool u64(std::uint64_t& value) { return read(&value, 8); }
  bool f64(double& value) { return read(&value, 8); }
  bool bytes(void* out, std::size_t size) { return read(out, size); }
  // A length-prefixed string (the length counts the terminating zero).
  bool string(std::string& value) {
    std::uint32_t length = 0;
    if (!u32(length) || length == 0 || length > bytes_.size() - position_) return false;
    value.assign(reinterpret_cast<const char*>(bytes_.data() + position_), length - 1);
    position_ += length;
    return true;
  }

 private:
  bool read(void* out, std::size_t size) {
    if (size > bytes_.size() - position_) return false;
    std::memcpy(out, bytes_.data() + position_, size);  // the files are little-endian, as x86
    position_ += size;
    return true;
  }
  const std::vector<std::uint8_t>& bytes_;
  std::size_t position_ = 0;
};

OniStream* streamOf(OniRecording& recording, std::uint32_t nodeId) {
  for (OniStream& stream : recording.streams) {
    if (stream.nodeId == nodeId) return &stream;
  }
  return nullptr;
}

void applyProperty(OniStream& stream, std::uint32_t type, FieldReader& fields) {
  std::string name;
  std::uint32_t size = 0;
  if (!fields.string(name) || !fields.u32(size)) return;
  if (type == kIntProperty && size == 8) {
    std::uint64_t value = 0;
    if (fields.u64(value) && name == "oniPixelFormat") stream.pixelFormat = static_cast<int>(value);
  } else if (type == kGeneralProperty && name == "xnMapOutputMode" && size == 12) {
    std::uint32_t mode[3] = {};
    if (fields.bytes(mode, sizeof(mode)) && mode[0] <= 65536U && mode[1] <= 65536U) {
      stream.width = static_cast<int>(mode[0]);
      stream.height = static_cast<int>(mode[1]);
      stream.fps = static_cast<int>(mode[2] & 0xFFFFU);
    }
  } else if (type == kGeneralProperty && name == "xnFOV" && size == 16) {
    double fov[2] = {};
    if (fields.bytes(fov, sizeof(fov))) {
      stream.horizontalFov = std::isfinite(fov[0]) ? fov[0] : 0.0;
      stream.verticalFov = std::isfinite(fov[1]) ? fov[1] : 0.0;
    }
  }
}

}  // namespace

Result<std::vector<std::uint8_t>> readOniPayload(const OniRecording& recording,
                                                 const OniFrameRecord& record,
                                                 const Location& where) {
  std::ifstream in(recording.file, std::ios::binary);
  std::vector<std::uint8_t> payload(record.payloadSize);
  in.seekg(static_cast<std::streamoff>(record.payloadOffset));
  if (!in.read(reinterpret_cast<char*>(payload.data()),
               static_cast<std::streamsize>(payload.size()))) {
    return Status(StatusCode::Truncated, "file ends inside the frame", where);
  }
  return payload;
}

const OniStream* OniRecording::depth() const {
  for (const OniStream& stream : streams) {
    if (stream.kind == OniStreamKind::Depth) return &stream;
  }
  return nullptr;
}

const OniStream* OniRecording::colour() const {
  for (const OniStream& stream : streams) {
    if (stream.kind == OniStreamKind::Colour && !stream.frames.empty()) return &stream;
  }
  return nullptr;
}

Result<OniRecording> scanOniFile(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code error;
  const std::uint64_t fileSize = std::filesystem::file_size(file, error);
  if (error)
    return Status(StatusCode::NotFound, "cannot read: " + error.message(), Location{.file = name});
  std::ifstream in(file, std::ios::binary);
  char header[kFileHeaderSize] = {};
  if (!in.read(header, kFileHeaderSize)) {
    return Status(StatusCode::Truncated, "shorter than the 24-byte ONI header",
                  Location{.file = name});
  }
  if (std::memcmp(header, "NI10", 4) != 0) {
    return Status(StatusCode::Malformed, "not an ONI file (no NI10 signature)",
                  Location{.file = name});
  }
  OniRecording recording;
  recording.file = file;
  std::uint64_t offset = kFileHeaderSize;
  std::vector<std::uint8_t> fields;
  bool ended = false;
  while (!ended && offset + kRecordHeaderSize <= fileSize) {
    std::uint32_t head[5] = {};
    std::uint64_t undo = 0;
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(reinterpret_cast<char*>(head), sizeof(head)) ||
        !in.read(reinterpret_cast<char*>(&undo), sizeof(undo))) {
      break;
    }
    const auto [magic, type, nodeId, fieldsSize, payloadSize] =
        std::tuple{head[0], head[1], head[2], head[3], head[4]};
    const Location where{.file = name, .field = "record at byte " + std::to_string(offset)};
    if (magic != kRecordMagic) {
      return Status(StatusCode::Malformed, "record does not start with NIR", where);
    }
    if (fieldsSize < kRecordHeaderSize || fieldsSize > kMaxFieldsSize ||
        payloadSize > kMaxPayloadSize ||
        offset + fieldsSize + std::uint64_t{payloadSize} > fileSize) {
      return Status(StatusCode::Truncated,
                    "record of " + std::to_string(fieldsSize) + " + " +
                        std::to_string(payloadSize) + " bytes does not fit in the file",
                    where);
    }
    fields.resize(fieldsSize - kRecordHeaderSize);
    in.read(reinterpret_cast<char*>(fields.data()), static_cast<std::streamsize>(fields.size()));
    FieldReader reader(fields);
    switch (type) {
      case kNodeAdded:
      case kNodeAdded_1_0_0_5:
      case kNodeAdded_1_0_0_4: {
        OniStream stream;
        stream.nodeId = nodeId;
        std::uint32_t nodeType = 0;
        char codec[4] = {};
        if (!reader.string(stream.name) || !reader.u32(nodeType) || !reader.bytes(codec, 4)) {
          return Status(StatusCode::Malformed, "node record is too short", where);
        }
        stream.codec.assign(codec, 4);
        // OpenNI's node types: 2 depth, 3 image, 4 infrared.
        stream.kind = nodeType == 2   ? OniStreamKind::Depth
                      : nodeType == 3 ? OniStreamKind::Colour
                      : nodeType == 4 ? OniStreamKind::Infrared
                                      : OniStreamKind::Other;
        if (streamOf(recording, nodeId) == nullptr) recording.streams.push_back(stream);
        break;
      }
      case kIntProperty:
      case kGeneralProperty:
        if (OniStream* stream = streamOf(recording, nodeId)) applyProperty(*stream, type, reader);
        break;
      case kNewData: {
        OniStream* stream = streamOf(recording, nodeId);
        OniFrameRecord frame;
        if (stream == nullptr || !reader.u64(frame.timestampMicroseconds) ||
            !reader.u32(frame.frameId)) {
          return Status(StatusCode::Malformed, "frame record without its stream or fields", where);
        }
        frame.payloadOffset = offset + fieldsSize;
        frame.payloadSize = payloadSize;
        stream->frames.push_back(frame);
        break;
      }
      case kEnd:
        ended = true;
        break;
      default:
        break;  // other records (state, seek table, real and string properties)
    }
    offset += fieldsSize + std::uint64_t{payloadSize};
  }
  const OniStream* depth = recording.depth();
  if (depth == nullptr || depth->frames.empty()) {
    return Status(StatusCode::Malformed, "ONI file holds no depth frames", Location{.file = name});
  }
  if (depth->width < 1 || depth->height < 1) {
    return Status(StatusCode::Malformed, "depth stream has no resolution (xnMapOutputMode)",
                  Location{.file = name});
  }
  return recording;
}

Status decodeDepth16zWithTable(const std::uint8_t* data, std::size_t size,
                               std::vector<std::uint16_t>& out, std::size_t pixels) {
  out.clear();
  out.reserve(pixels);
  std::size_t position = 0;
  const auto u16 = [&](std::uint16_t& value) {
    if (size - position < 2) return false;
    value = static_cast<std::uint16_t>(data[position] | (data[position + 1] << 8U));
    position += 2;
    return true;
  };
  std::uint16_t tableSize = 0;
  if (!u16(tableSize) || size - position < std::size_t{tableSize} * 2U) {
    return Status(StatusCode::Truncated, "compressed frame ends inside its value table");
  }
  std::vector<std::uint16_t> table(tableSize);
  for (std::uint16_t& value : table)
    (void)u16(value);
  int index = 0;
  std::uint16_t first = 0;
  if (!u16(first)) return Status(StatusCode::Truncated, "compressed frame has no first value");
  index = first;
  const auto emit = [&]() -> bool {
    if (index < 0 || index >= tableSize || out.size() >= pixels) return false;
    out.push_back(table[static_cast<std::size_t>(index)]);
    return true;
  };
  const Status bad(StatusCode::Malformed,
                   "compressed depth refers outside its value table or holds too many pixels");
  if (!emit()) return bad;
  // A full index (15 bits, high byte first) or a one-byte difference (high bit set).
  const auto escaped = [&]() -> bool {
    if (position >= size) return false;
    const std::uint8_t byte = data[position++];
    if ((byte & 0x80U) != 0) {
      index -= static_cast<int>(byte) - 192;
    } else {
      if (position >= size) return false;
      index = (static_cast<int>(byte) << 8) + data[position++];
    }
    return emit();
  };
  while (position < size) {
    const std::uint8_t byte = data[position];
    if (byte < 0xE0U) {
      // Two differences of -6..+8 in the nibbles; 0xF in the low one escapes, 0xD pads.
      const int high = byte >> 4U, low = byte & 0x0FU;
      index -= high - 6;
      if (!emit()) return bad;
      ++position;
      if (low == 0x0F) {
        if (!escaped()) return bad;
      } else if (low != 0x0D) {
        index -= low - 6;
        if (!emit()) return bad;
      }
    } else if (byte == 0xFFU) {
      ++position;
      if (!escaped()) return bad;
    } else {
      // 0xE0 + n: the last value repeats 2n times.
      for (int repeat = 0; repeat < 2 * (byte - 0xE0); ++repeat) {
        if (!emit()) return bad;
      }
      ++position;
    }
  }
  if (out.size() != pixels) {
    return Status(StatusCode::Truncated, "compressed depth holds " + std::to_string(out.size()) +
                                             " pixels, expected " + std::to_string(pixels));
  }
  return Status::ok();
}

Result<DepthFrame> readOniDepthFrame(const OniRecording& recording, const OniStream& stream,
                                     std::int64_t index, const Intrinsics& intrinsics) {
  const Location where{.file = recording.file.string(), .frame = index};
  if (index < 0 || index >= static_cast<std::int64_t>(stream.frames.size())) {
    return Status(StatusCode::InvalidArgument, "frame out of range", where);
  }
  auto read = readOniPayload(recording, stream.frames[static_cast<std::size_t>(index)], where);
  if (!read) return read.status();
  const std::vector<std::uint8_t>& payload = *read;
  const std::size_t pixels =
      static_cast<std::size_t>(stream.width) * static_cast<std::size_t>(stream.height);
  std::vector<std::uint16_t> values;
  if (stream.codec == "16zT") {
    if (Status decoded = decodeDepth16zWithTable(payload.data(), payload.size(), values, pixels);
        !decoded) {
      return Status(decoded).within(where);
    }
  } else if (stream.codec == "NONE") {
    if (payload.size() != pixels * 2U) {
      return Status(StatusCode::Malformed, "uncompressed frame has the wrong size", where);
    }
    values.resize(pixels);
    std::memcpy(values.data(), payload.data(), payload.size());
  } else {
    return Status(StatusCode::Unsupported, "depth codec '" + stream.codec + "' is not read", where);
  }
  if (stream.pixelFormat == 101) {  // 100 micrometre units
    for (std::uint16_t& value : values)
      value = static_cast<std::uint16_t>(value / 10U);
  }
  return DepthFrame(intrinsics, std::move(values));
}

Intrinsics intrinsicsFromFieldOfView(int width, int height, double horizontalFov,
                                     double verticalFov) {
  constexpr double kDegrees = std::numbers::pi / 180.0;
  if (!(horizontalFov > 0.0 && horizontalFov < std::numbers::pi)) horizontalFov = 58.5 * kDegrees;
  if (!(verticalFov > 0.0 && verticalFov < std::numbers::pi)) verticalFov = 45.6 * kDegrees;
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = width / (2.0 * std::tan(horizontalFov / 2.0));
  k.fy = height / (2.0 * std::tan(verticalFov / 2.0));
  k.cx = width / 2.0;
  k.cy = height / 2.0;
  return k;
}

}  // namespace segue::plugins
