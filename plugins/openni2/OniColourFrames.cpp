// Colour frames of ONI recordings: raw RGB888, YUV422 and grey frames converted to RGB, and
// JPEG frames decoded through libjpeg.
//
// libjpeg reports errors through a callback that must not return, so it longjmps back into
// decodeJpegRgb, whose frame holds only plain pointers and integers: jumping over a C++ object
// with a destructor is undefined.

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

// After <cstdio>: jpeglib.h uses FILE without including it.
#include <jpeglib.h>

#include "NearestInTime.h"
#include "OniRecording.h"

namespace segue::plugins {
namespace {

constexpr int kRgb888 = 200;
constexpr int kYuv422 = 201;  // U Y0 V Y1 per two pixels (UYVY)
constexpr int kGray8 = 202;
constexpr int kJpeg = 204;
constexpr int kYuyv = 205;  // Y0 U Y1 V per two pixels
constexpr int kMaxSide = 16384;

struct JpegErrorState {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void onJpegError(j_common_ptr info) {
  auto* state = reinterpret_cast<JpegErrorState*>(info->err);
  (*info->err->format_message)(info, state->message);
  std::longjmp(state->jump, 1);
}

void onJpegMessage(j_common_ptr /*info*/) {
  // Warnings (a corrupt marker libjpeg recovered from) do not stop the frame.
}

enum class JpegOutcome { Ok, HeaderOk, WrongSize, Failed };

// Decodes a JPEG of exactly width x height into `rgb` (width * height * 3 bytes). With `rgb`
// null it reads the header only, so memory is taken only for a frame of the expected size.
JpegOutcome decodeJpegRgb(const std::uint8_t* data, std::size_t size, std::uint8_t* rgb, int width,
                          int height, JpegErrorState* errors) {
  jpeg_decompress_struct info;
  info.err = jpeg_std_error(&errors->manager);
  errors->manager.error_exit = onJpegError;
  errors->manager.output_message = onJpegMessage;
  errors->message[0] = '\0';
  if (setjmp(errors->jump) != 0) {
    jpeg_destroy_decompress(&info);
    return JpegOutcome::Failed;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, data, static_cast<unsigned long>(size));
  jpeg_read_header(&info, TRUE);
  if (static_cast<int>(info.image_width) != width ||
      static_cast<int>(info.image_height) != height) {
    jpeg_destroy_decompress(&info);
    return JpegOutcome::WrongSize;
  }
  if (rgb == nullptr) {
    jpeg_destroy_decompress(&info);
    return JpegOutcome::HeaderOk;
  }
  info.out_color_space = JCS_RGB;
  jpeg_start_decompress(&info);
  const std::size_t rowBytes = static_cast<std::size_t>(width) * 3U;
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = rgb + static_cast<std::size_t>(info.output_scanline) * rowBytes;
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return JpegOutcome::Ok;
}

std::uint8_t clampByte(int value) {
  return static_cast<std::uint8_t>(std::clamp(value, 0, 255));
}

// ITU-R BT.601, as the sensors' YUV422 output uses.
void yuvToRgb(int y, int u, int v, std::uint8_t* rgb) {
  const int c = y - 16, d = u - 128, e = v - 128;
  rgb[0] = clampByte((298 * c + 409 * e + 128) >> 8);
  rgb[1] = clampByte((298 * c - 100 * d - 208 * e + 128) >> 8);
  rgb[2] = clampByte((298 * c + 516 * d + 128) >> 8);
}

Status convertRaw(std::span<const std::uint8_t> payload, int pixelFormat, int width, int height,
                  std::vector<std::uint8_t>& rgb) {
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t bytesPerPixel = pixelFormat == kRgb888 ? 3U : pixelFormat == kGray8 ? 1U : 2U;
  if (payload.size() != pixels * bytesPerPixel) {
    return Status(StatusCode::Malformed,
                  "uncompressed colour frame holds " + std::to_string(payload.size()) + " bytes; " +
                      std::to_string(width) + "x" + std::to_string(height) + " pixels need " +
                      std::to_string(pixels * bytesPerPixel));
  }
  rgb.resize(pixels * 3U);
  if (pixelFormat == kRgb888) {
    std::copy(payload.begin(), payload.end(), rgb.begin());
  } else if (pixelFormat == kGray8) {
    for (std::size_t i = 0; i < pixels; ++i)
      rgb[i * 3] = rgb[i * 3 + 1] = rgb[i * 3 + 2] = payload[i];
  } else {
    if (width % 2 != 0) {
      return Status(StatusCode::Malformed, "YUV422 frames need an even width");
    }
    // Two pixels share one U and one V sample.
    const bool uyvy = pixelFormat == kYuv422;
    for (std::size_t pair = 0; pair < pixels / 2; ++pair) {
      const std::uint8_t* in = payload.data() + pair * 4;
      const int y0 = uyvy ? in[1] : in[0], y1 = uyvy ? in[3] : in[2];
      const int u = uyvy ? in[0] : in[1], v = uyvy ? in[2] : in[3];
      yuvToRgb(y0, u, v, rgb.data() + pair * 6);
      yuvToRgb(y1, u, v, rgb.data() + pair * 6 + 3);
    }
  }
  return Status::ok();
}

}  // namespace

Result<ColourFrame> decodeColourFrame(std::span<const std::uint8_t> data, bool jpeg,
                                      int pixelFormat, int width, int height) {
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide) {
    return Status(StatusCode::Malformed, "colour stream's resolution " + std::to_string(width) +
                                             "x" + std::to_string(height) + " is outside 1..16384");
  }
  std::vector<std::uint8_t> rgb;
  if (jpeg) {
    JpegErrorState errors{};
    JpegOutcome outcome = decodeJpegRgb(data.data(), data.size(), nullptr, width, height, &errors);
    if (outcome == JpegOutcome::HeaderOk) {
      rgb.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3U);
      outcome = decodeJpegRgb(data.data(), data.size(), rgb.data(), width, height, &errors);
    }
    if (outcome == JpegOutcome::WrongSize) {
      return Status(StatusCode::Malformed, "JPEG colour frame's size differs from the stream's " +
                                               std::to_string(width) + "x" +
                                               std::to_string(height));
    }
    if (outcome != JpegOutcome::Ok) {
      return Status(StatusCode::Malformed, std::string("bad JPEG colour frame: ") + errors.message);
    }
  } else {
    if (pixelFormat != kRgb888 && pixelFormat != kYuv422 && pixelFormat != kGray8 &&
        pixelFormat != kYuyv) {
      return Status(StatusCode::Unsupported, "colour pixel format " + std::to_string(pixelFormat) +
                                                 " is not read (RGB888, YUV422, YUYV and GRAY8 "
                                                 "are)");
    }
    SEGUE_RETURN_IF_ERROR(convertRaw(data, pixelFormat, width, height, rgb));
  }
  return ColourFrame(width, height, std::move(rgb));
}

Result<ColourFrame> readOniColourFrame(const OniRecording& recording, const OniStream& stream,
                                       std::int64_t index) {
  const Location where{.file = recording.file.string(), .frame = index};
  if (index < 0 || index >= static_cast<std::int64_t>(stream.frames.size())) {
    return Status(StatusCode::InvalidArgument, "colour frame out of range", where);
  }
  const bool jpeg = stream.codec == "JPEG" || stream.pixelFormat == kJpeg;
  if (!jpeg && stream.codec != "NONE") {
    return Status(StatusCode::Unsupported, "colour codec '" + stream.codec + "' is not read",
                  where);
  }
  auto read = readOniPayload(recording, stream.frames[static_cast<std::size_t>(index)], where);
  if (!read) return read.status();
  auto decoded = decodeColourFrame(*read, jpeg, stream.pixelFormat, stream.width, stream.height);
  if (!decoded) return Status(decoded.status()).within(where);
  return decoded;
}

std::vector<std::int64_t> colourFrameForEachDepthFrame(const OniStream& depth,
                                                       const OniStream& colour) {
  const auto times = [](const OniStream& stream) {
    std::vector<std::uint64_t> microseconds;
    microseconds.reserve(stream.frames.size());
    for (const OniFrameRecord& frame : stream.frames)
      microseconds.push_back(frame.timestampMicroseconds);
    return microseconds;
  };
  const std::vector<std::uint64_t> depthTimes = times(depth), colourTimes = times(colour);
  return nearestInTime<std::uint64_t>(depthTimes, colourTimes);
}

}  // namespace segue::plugins
