#include "CloudHeaderCheck.h"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace segue::plugins {
namespace {

constexpr std::size_t kMaxHeaderBytes = 1U << 16U;
constexpr std::uint64_t kMaxPoints = std::uint64_t{1} << 31U;

// The header lines (up to and including the `last` keyword's line) and the byte offset after.
struct HeaderText {
  std::vector<std::string> lines;
  std::uint64_t dataOffset = 0;
  std::uint64_t fileSize = 0;
};

Result<HeaderText> readHeader(const std::filesystem::path& file, const std::string& last) {
  const Location where{.file = file.string()};
  std::error_code error;
  HeaderText header;
  header.fileSize = std::filesystem::file_size(file, error);
  if (error) return Status(StatusCode::NotFound, "cannot read: " + error.message(), where);
  std::ifstream in(file, std::ios::binary);
  std::string line;
  std::uint64_t offset = 0;
  while (offset < kMaxHeaderBytes && std::getline(in, line)) {
    offset += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (unsigned char c : line) {
      if (c < 0x20 && c != '\t') {
        return Status(StatusCode::Malformed, "header holds binary data",
                      Location{.file = file.string(),
                               .line = static_cast<std::int64_t>(header.lines.size()) + 1});
      }
    }
    header.lines.push_back(line);
    if (line.rfind(last, 0) == 0) {
      header.dataOffset = offset;
      return header;
    }
  }
  return Status(StatusCode::Malformed, "no '" + last + "' line in the first 64 KiB", where);
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream stream(line);
  std::vector<std::string> out;
  for (std::string word; stream >> word;)
    out.push_back(word);
  return out;
}

bool parseCount(const std::string& text, std::uint64_t& value) {
  if (text.empty() || text.size() > 19 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  value = std::stoull(text);
  return true;
}

// Every word of an ASCII body is a number (nan and inf included). PCL's reader crashes on some
// bodies that are not (a header keyword such as COLUMNS among the rows), so they are refused
// here, naming the line.
Status checkAsciiBody(const std::filesystem::path& file, std::uint64_t dataOffset,
                      std::int64_t firstLine) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(dataOffset));
  std::string line;
  for (std::int64_t lineNumber = firstLine; std::getline(in, line); ++lineNumber) {
    std::string_view rest(line);
    while (true) {
      const std::size_t begin = rest.find_first_not_of(" \t\r");
      if (begin == std::string_view::npos) break;
      rest.remove_prefix(begin);
      const std::string_view word = rest.substr(0, rest.find_first_of(" \t\r"));
      rest.remove_prefix(word.size());
      double value = 0.0;
      const auto parsed = std::from_chars(word.data(), word.data() + word.size(), value);
      // from_chars reads nan and inf too; out of range is PCL's to judge.
      const bool number =
          (parsed.ec == std::errc() || parsed.ec == std::errc::result_out_of_range) &&
          parsed.ptr == word.data() + word.size();
      if (!number) {
        return Status(StatusCode::Malformed,
                      "'" + std::string(word.substr(0, 40)) + "' in the data is not a number",
                      Location{.file = file.string(), .line = lineNumber});
      }
    }
  }
  return Status::ok();
}

}  // namespace

Status checkPcdHeader(const std::filesystem::path& file) {
  auto header = readHeader(file, "DATA");
  if (!header) return header.status();
  std::vector<std::string> fields, sizes, types, counts;
  std::uint64_t width = 0, height = 0, points = 0;
  bool haveWidth = false, haveHeight = false, havePoints = false;
  std::string data;
  std::int64_t lineNumber = 0;
  for (const std::string& line : header->lines) {
    ++lineNumber;
    const Location where{.file = file.string(), .line = lineNumber};
    auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string key = w[0];
    w.erase(w.begin());
    const auto single = [&](std::uint64_t& value, bool& seen) -> Status {
      if (w.size() != 1 || !parseCount(w[0], value)) {
        return Status(StatusCode::Malformed, key + " must be one non-negative integer", where);
      }
      seen = true;
      return Status::ok();
    };
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS")
      fields = w;
    else if (key == "SIZE")
      sizes = w;
    else if (key == "TYPE")
      types = w;
    else if (key == "COUNT")
      counts = w;
    else if (key == "WIDTH")
      SEGUE_RETURN_IF_ERROR(single(width, haveWidth));
    else if (key == "HEIGHT")
      SEGUE_RETURN_IF_ERROR(single(height, haveHeight));
    else if (key == "POINTS")
      SEGUE_RETURN_IF_ERROR(single(points, havePoints));
    else if (key == "DATA")
      data = w.empty() ? "" : w[0];
    else
      return Status(StatusCode::Malformed, "unknown PCD header keyword '" + key + "'", where);
  }
  const Location where{.file = file.string()};
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      (!counts.empty() && counts.size() != fields.size())) {
    return Status(StatusCode::Malformed, "FIELDS, SIZE, TYPE and COUNT must list the same fields",
                  where);
  }
  std::uint64_t pointBytes = 0;
  bool x = false, y = false, z = false;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    std::uint64_t size = 0, count = 1;
    if (!parseCount(sizes[i], size) || (size != 1 && size != 2 && size != 4 && size != 8) ||
        types[i].size() != 1 || std::strchr("IUF", types[i][0]) == nullptr ||
        (!counts.empty() && (!parseCount(counts[i], count) || count < 1 || count > 1U << 16U))) {
      return Status(StatusCode::Malformed, "field " + fields[i] + " has a bad SIZE, TYPE or COUNT",
                    where);
    }
    pointBytes += size * count;
    x = x || fields[i] == "x";
    y = y || fields[i] == "y";
    z = z || fields[i] == "z";
  }
  if (!x || !y || !z) {
    std::string listed;
    for (const std::string& field : fields)
      listed += (listed.empty() ? "" : " ") + field;
    return Status(StatusCode::Unsupported,
                  "cloud has no x y z fields (its fields: " + listed +
                      "): a feature or image cloud, not points in space; Segue opens clouds of "
                      "3-D points a depth camera made",
                  where);
  }
  if (!haveWidth || !havePoints) {
    return Status(StatusCode::Malformed, "header lacks WIDTH or POINTS", where);
  }
  if (!haveHeight) height = 1;
  if (points == 0 || points > kMaxPoints || width * height != points) {
    return Status(StatusCode::Malformed,
                  "POINTS " + std::to_string(points) + " must be WIDTH x HEIGHT and 1.." +
                      std::to_string(kMaxPoints),
                  where);
  }
  const std::uint64_t remaining = header->fileSize - header->dataOffset;
  if (data == "ascii") {
    if (remaining < points) {  // at least one character per point
      return Status(StatusCode::Truncated, "fewer bytes than declared points", where);
    }
    SEGUE_RETURN_IF_ERROR(checkAsciiBody(file, header->dataOffset,
                                         static_cast<std::int64_t>(header->lines.size()) + 1));
  } else if (data == "binary") {
    if (remaining < points * pointBytes) {
      return Status(StatusCode::Truncated,
                    "binary data holds " + std::to_string(remaining) + " bytes, " +
                        std::to_string(points) + " points need " +
                        std::to_string(points * pointBytes),
                    where);
    }
  } else if (data == "binary_compressed") {
    std::ifstream in(file, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(header->dataOffset));
    std::uint32_t sizes2[2] = {};
    if (remaining < 8 || !in.read(reinterpret_cast<char*>(sizes2), sizeof(sizes2)) ||
        sizes2[0] > remaining - 8 || sizes2[1] != points * pointBytes) {
      return Status(
          StatusCode::Malformed,
          "compressed block does not fit in the file or does not hold the declared points", where);
    }
  } else {
    return Status(StatusCode::Malformed, "DATA must be ascii, binary or binary_compressed", where);
  }
  return Status::ok();
}

Status checkPlyHeader(const std::filesystem::path& file) {
  auto header = readHeader(file, "end_header");
  if (!header) return header.status();
  const Location where{.file = file.string()};
  if (header->lines.empty() || header->lines.front() != "ply") {
    return Status(StatusCode::Malformed, "PLY files start with 'ply'", where);
  }
  std::string format;
  std::uint64_t vertices = 0, vertexBytes = 0;
  bool inVertex = false, sawVertex = false;
  std::vector<std::string> vertexProperties;
  std::int64_t lineNumber = 0;
  for (const std::string& line : header->lines) {
    ++lineNumber;
    const auto w = words(line);
    if (w.empty()) continue;
    const Location at{.file = file.string(), .line = lineNumber};
    if (w[0] == "format" && w.size() == 3) {
      format = w[1];
    } else if (w[0] == "element") {
      std::uint64_t count = 0;
      if (w.size() != 3 || !parseCount(w[2], count) || count > kMaxPoints) {
        return Status(StatusCode::Malformed, "element needs a name and a count 0..2^31", at);
      }
      inVertex = w[1] == "vertex";
      if (inVertex) {
        vertices = count;
        sawVertex = true;
      }
    } else if (w[0] == "property" && inVertex && w.size() == 3) {
      static const std::vector<std::pair<std::string, int>> kSizes = {
          {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
          {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
          {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
      int size = 0;
      for (const auto& [name, bytes] : kSizes) {
        if (name == w[1]) size = bytes;
      }
      if (size == 0) return Status(StatusCode::Malformed, "unknown property type " + w[1], at);
      vertexBytes += static_cast<std::uint64_t>(size);
      vertexProperties.push_back(w[2]);
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
    return Status(StatusCode::Malformed, "format must be ascii or binary", where);
  }
  if (!sawVertex || vertices == 0) return Status(StatusCode::Malformed, "no vertices", where);
  // PCL converts a vertex without x, y or z into undefined behaviour, not an error.
  for (const char* axis : {"x", "y", "z"}) {
    if (std::find(vertexProperties.begin(), vertexProperties.end(), axis) ==
        vertexProperties.end()) {
      return Status(StatusCode::Malformed,
                    std::string("the vertex element has no '") + axis + "' property", where);
    }
  }
  const std::uint64_t remaining = header->fileSize - header->dataOffset;
  if (format != "ascii" && remaining < vertices * vertexBytes) {
    return Status(StatusCode::Truncated,
                  "binary vertex data holds " + std::to_string(remaining) + " bytes, " +
                      std::to_string(vertices) + " vertices need " +
                      std::to_string(vertices * vertexBytes),
                  where);
  }
  return Status::ok();
}

}  // namespace segue::plugins
