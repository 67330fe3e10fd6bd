#include "DepthImageFolder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

#include "NearestInTime.h"
#include "TextScanner.h"
#include "segue/capture/NativeFormat.h"

namespace segue::plugins {
namespace {

enum class FrameKind { Raw, Png };

// Frames read on demand from their files; holds no mutable state, so read() is thread-safe.
class DepthFileSource final : public DepthSource {
 public:
  DepthFileSource(FrameKind kind, std::vector<std::filesystem::path> files,
                  DepthFolderSettings settings)
      : kind_(kind), files_(std::move(files)), settings_(settings) {}

  std::int64_t frameCount() const override { return static_cast<std::int64_t>(files_.size()); }
  Intrinsics intrinsics() const override { return settings_.intrinsics; }
  std::string describe() const override {
    return std::to_string(files_.size()) + (kind_ == FrameKind::Raw ? " raw" : " PNG") +
           " depth frames in " + files_.front().parent_path().string();
  }

  Result<DepthFrame> read(std::int64_t frame) const override {
    if (frame < 0 || frame >= frameCount()) {
      return Status(StatusCode::InvalidArgument, "frame out of range", Location{.frame = frame});
    }
    const auto& file = files_[static_cast<std::size_t>(frame)];
    auto read = kind_ == FrameKind::Raw ? readRawDepth(file, settings_.intrinsics)
                                        : readDepthPng(file, settings_.intrinsics);
    if (!read) return Status(read.status()).within(Location{.frame = frame});
    if (settings_.unitsPerMetre != 1000.0) rescale(read.value());
    return read;
  }

 private:
  // Stored units to millimetres; readings beyond the uint16 range become "no reading".
  void rescale(DepthFrame& depth) const {
    const double factor = 1000.0 / settings_.unitsPerMetre;
    for (std::uint16_t& value : depth.millimetres()) {
      const double millimetres = std::round(value * factor);
      value = millimetres > 65535.0 ? 0 : static_cast<std::uint16_t>(millimetres);
    }
  }

  FrameKind kind_;
  std::vector<std::filesystem::path> files_;
  DepthFolderSettings settings_;
};

// Colour images, one file per frame (a file may serve several frames), read on demand.
class ColourFileSource final : public ColourSource {
 public:
  ColourFileSource(std::vector<std::filesystem::path> files, int width, int height)
      : files_(std::move(files)), width_(width), height_(height) {}
  std::int64_t frameCount() const override { return static_cast<std::int64_t>(files_.size()); }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::string describe() const override {
    return "colour images in " + files_.front().parent_path().string();
  }
  Result<ColourFrame> read(std::int64_t frame) const override {
    if (frame < 0 || frame >= frameCount()) {
      return Status(StatusCode::InvalidArgument, "frame out of range", Location{.frame = frame});
    }
    auto read = readColourPng(files_[static_cast<std::size_t>(frame)], width_, height_);
    if (!read) return Status(read.status()).within(Location{.frame = frame});
    return read;
  }

 private:
  std::vector<std::filesystem::path> files_;
  int width_;
  int height_;
};

Status validateSettings(const DepthFolderSettings& settings) {
  SEGUE_RETURN_IF_ERROR(settings.intrinsics.validate());
  if (!(settings.unitsPerMetre > 0.0) || !std::isfinite(settings.unitsPerMetre)) {
    return Status(StatusCode::InvalidArgument, "depth scale must be a positive number");
  }
  if (!(settings.fps > 0.0) || !std::isfinite(settings.fps)) {
    return Status(StatusCode::InvalidArgument, "fps must be a positive number");
  }
  return Status::ok();
}

Result<Capture> makeCapture(FrameKind kind, std::vector<std::filesystem::path> files,
                            const DepthFolderSettings& settings, std::string name,
                            std::size_t cacheBytes) {
  if (files.empty()) return Status(StatusCode::NotFound, "no depth frames");
  SEGUE_RETURN_IF_ERROR(validateSettings(settings));
  const auto expectedBytes = static_cast<std::uintmax_t>(settings.intrinsics.width) *
                             static_cast<std::uintmax_t>(settings.intrinsics.height) * 2U;
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code error;
    const auto size = std::filesystem::file_size(files[i], error);
    const Location where{.file = files[i].string(), .frame = static_cast<std::int64_t>(i)};
    if (error) return Status(StatusCode::NotFound, "cannot read: " + error.message(), where);
    if (kind == FrameKind::Raw && size != expectedBytes) {
      return Status(StatusCode::Malformed,
                    "raw frame holds " + std::to_string(size) + " bytes; " +
                        std::to_string(settings.intrinsics.width) + " x " +
                        std::to_string(settings.intrinsics.height) + " uint16 needs " +
                        std::to_string(expectedBytes),
                    where);
    }
  }
  Capture capture(std::move(name), settings.fps);
  capture.setSourcePath(files.front().parent_path());
  capture.setDepthSource(std::make_shared<DepthFileSource>(kind, std::move(files), settings),
                         cacheBytes);
  return capture;
}

}  // namespace

bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool digitA = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool digitB = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (digitA && digitB) {
      std::size_t endA = i, endB = j;
      while (endA < a.size() && std::isdigit(static_cast<unsigned char>(a[endA])))
        ++endA;
      while (endB < b.size() && std::isdigit(static_cast<unsigned char>(b[endB])))
        ++endB;
      // Compare by value: strip leading zeros, then by length, then digit by digit.
      std::size_t startA = i, startB = j;
      while (startA + 1 < endA && a[startA] == '0')
        ++startA;
      while (startB + 1 < endB && b[startB] == '0')
        ++startB;
      if (endA - startA != endB - startB) return endA - startA < endB - startB;
      const int order = a.compare(startA, endA - startA, b, startB, endB - startB);
      if (order != 0) return order < 0;
      i = endA;
      j = endB;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

std::vector<std::filesystem::path> frameFiles(const std::filesystem::path& folder,
                                              const std::string& extension) {
  std::vector<std::filesystem::path> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == extension && entry.is_regular_file(error)) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) {
    return naturalLess(a.filename().string(), b.filename().string());
  });
  return files;
}

Result<DepthFolderSettings> readIntrinsicsFile(const std::filesystem::path& file,
                                               DepthFolderSettings settings) {
  auto text = readTextFile(file, std::uint64_t{1} << 16U);
  if (!text) return text.status();
  TextScanner lines(*text, file.string());
  while (!lines.atEnd()) {
    const std::int64_t line = lines.line();
    std::string_view content = lines.restOfLine();
    content = content.substr(0, content.find('#'));
    TextScanner words(content, file.string());
    if (words.atEnd()) continue;
    const std::string key(words.token());
    double value = 0.0;
    const Location where{.file = file.string(), .line = line, .field = key};
    if (!parseDouble(words.token(), value) || !words.atEnd()) {
      return Status(StatusCode::Malformed, "expected '<key> <number>'", where);
    }
    Intrinsics& k = settings.intrinsics;
    const auto asSize = [&](int& target) {
      if (value < 1.0 || value > 65536.0 || value != std::floor(value)) return false;
      target = static_cast<int>(value);
      return true;
    };
    bool ok = true;
    if (key == "width")
      ok = asSize(k.width);
    else if (key == "height")
      ok = asSize(k.height);
    else if (key == "fx")
      k.fx = value;
    else if (key == "fy")
      k.fy = value;
    else if (key == "cx")
      k.cx = value;
    else if (key == "cy")
      k.cy = value;
    else if (key == "depth_scale")
      settings.unitsPerMetre = value;
    else if (key == "fps")
      settings.fps = value;
    else {
      return Status(StatusCode::Malformed,
                    "unknown key (expected width, height, fx, fy, cx, cy, depth_scale, fps)",
                    where);
    }
    if (!ok) return Status(StatusCode::Malformed, "size must be an integer 1..65536", where);
  }
  if (Status valid = validateSettings(settings); !valid) {
    return valid.within(Location{.file = file.string()});
  }
  return settings;
}

Result<DepthFrame> readRawDepth(const std::filesystem::path& file, const Intrinsics& intrinsics) {
  const Location where{.file = file.string()};
  SEGUE_RETURN_IF_ERROR(intrinsics.validate());
  const std::size_t pixels =
      static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
  std::error_code error;
  const auto size = std::filesystem::file_size(file, error);
  if (error) return Status(StatusCode::NotFound, "cannot read: " + error.message(), where);
  if (size != pixels * 2U) {
    return Status(StatusCode::Malformed,
                  "raw frame holds " + std::to_string(size) + " bytes, expected " +
                      std::to_string(pixels * 2U),
                  where);
  }
  std::ifstream in(file, std::ios::binary);
  std::vector<unsigned char> bytes(pixels * 2U);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::size_t>(in.gcount()) != bytes.size()) {
    return Status(StatusCode::Truncated, "file shorter than its size said", where);
  }
  std::vector<std::uint16_t> millimetres(pixels);
  for (std::size_t i = 0; i < pixels; ++i) {  // little-endian on disk, whatever the host
    millimetres[i] = static_cast<std::uint16_t>(bytes[2 * i] | (bytes[2 * i + 1] << 8U));
  }
  return DepthFrame(intrinsics, std::move(millimetres));
}

Result<Capture> openRawDepthFrames(std::vector<std::filesystem::path> files,
                                   const DepthFolderSettings& settings, std::string name,
                                   std::size_t cacheBytes) {
  return makeCapture(FrameKind::Raw, std::move(files), settings, std::move(name), cacheBytes);
}

Result<Capture> openPngDepthFrames(std::vector<std::filesystem::path> files,
                                   const DepthFolderSettings& settings, std::string name,
                                   std::size_t cacheBytes) {
  return makeCapture(FrameKind::Png, std::move(files), settings, std::move(name), cacheBytes);
}

double TimedFrames::fps() const {
  if (seconds.size() < 2 || !(seconds.back() > seconds.front())) return 0.0;
  return static_cast<double>(seconds.size() - 1) / (seconds.back() - seconds.front());
}

Result<TimedFrames> readTumFrameList(const std::filesystem::path& list) {
  auto text = readTextFile(list, std::uint64_t{64} << 20U);
  if (!text) return text.status();
  TextScanner lines(*text, list.string());
  TimedFrames frames;
  while (!lines.atEnd()) {
    const std::int64_t line = lines.line();
    std::string_view content = lines.restOfLine();
    if (content.empty() || content.front() == '#') continue;
    TextScanner words(content, list.string());
    double time = 0.0;
    if (!parseDouble(words.token(), time) || !std::isfinite(time)) {
      return Status(StatusCode::Malformed, "expected '<timestamp> <file>'",
                    Location{.file = list.string(), .line = line});
    }
    const std::string_view file = words.token();
    if (file.empty() || !words.atEnd() ||
        (!frames.seconds.empty() && !(time > frames.seconds.back()))) {
      return Status(StatusCode::Malformed,
                    "expected '<timestamp> <file>' with increasing timestamps",
                    Location{.file = list.string(), .line = line});
    }
    frames.seconds.push_back(time);
    frames.files.push_back(list.parent_path() / std::string(file));
  }
  if (frames.files.empty()) {
    return Status(StatusCode::Malformed, "lists no frames", Location{.file = list.string()});
  }
  return frames;
}

Status attachTumColour(Capture& capture, const TimedFrames& depth, const TimedFrames& colour) {
  const auto intrinsics = capture.intrinsics();
  if (!intrinsics) return Status(StatusCode::InvalidArgument, "the capture has no depth stream");
  if (colour.files.empty()) return Status(StatusCode::NotFound, "no colour images");
  const std::vector<std::int64_t> nearest = nearestInTime<double>(depth.seconds, colour.seconds);
  // Every listed image is there (a missing one is found now, not halfway through the work).
  for (std::size_t i = 0; i < colour.files.size(); ++i) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(colour.files[i], error)) {
      return Status(StatusCode::NotFound, "colour image listed in rgb.txt is missing",
                    Location{.file = colour.files[i].string()});
    }
  }
  std::vector<std::filesystem::path> files;
  files.reserve(nearest.size());
  for (const std::int64_t index : nearest)
    files.push_back(colour.files[static_cast<std::size_t>(index)]);
  auto source =
      std::make_shared<ColourFileSource>(std::move(files), intrinsics->width, intrinsics->height);
  auto first = source->read(0);
  if (!first) return first.status();
  capture.setColourSource(std::move(source), true);
  return Status::ok();
}

}  // namespace segue::plugins
