// PNG images through libpng: 16-bit greyscale depth and 8-bit RGB colour.
//
// libpng reports errors by longjmp. Jumping over a C++ object with a destructor is undefined,
// so every libpng call sits in a small C-style function (decodePng, encodePng) whose frame
// holds only plain pointers and integers; C++ objects live in the callers.

#include <png.h>

#include <bit>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>
#include <vector>

#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

struct PngDiagnostics {
  char message[256];
  png_uint_32 width;
  png_uint_32 height;
  int bitDepth;
  int colourType;
  int endOfFile;  // the read failed because the file ended
};

void onPngError(png_structp png, png_const_charp message) {
  auto* diagnostics = static_cast<PngDiagnostics*>(png_get_error_ptr(png));
  std::snprintf(diagnostics->message, sizeof(diagnostics->message), "%s", message);
  png_longjmp(png, 1);
}

void onPngWarning(png_structp /*png*/, png_const_charp /*message*/) {
  // Warnings (an unknown ancillary chunk, a bad gamma value) do not affect the depth values.
}

enum class DecodeOutcome { Ok, HeaderOk, NotPng, ShortSignature, WrongKind, WrongSize, Failed };

constexpr bool kLittleEndianHost = std::endian::native == std::endian::little;

// The one PNG layout each kind of image is stored as.
struct PngLayout {
  int bitDepth;
  int colourType;
  std::size_t bytesPerPixel;
};
constexpr PngLayout kDepthLayout{16, PNG_COLOR_TYPE_GRAY, 2};
constexpr PngLayout kColourLayout{8, PNG_COLOR_TYPE_RGB, 3};

// Reads a PNG of exactly that layout and size into `pixels` (caller-allocated, width * height
// pixels, 16-bit samples in host byte order). With `pixels` null it checks the header only
// (HeaderOk), so the caller allocates only for an image it will accept.
DecodeOutcome decodePng(std::FILE* file, std::uint8_t* pixels, PngLayout layout,
                        png_uint_32 expectedWidth, png_uint_32 expectedHeight,
                        PngDiagnostics* diagnostics) {
  unsigned char signature[8];
  const std::size_t signatureBytes = std::fread(signature, 1, sizeof(signature), file);
  if (signatureBytes < sizeof(signature)) {
    static const unsigned char kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    const bool prefix = std::memcmp(signature, kSignature, signatureBytes) == 0;
    return prefix ? DecodeOutcome::ShortSignature : DecodeOutcome::NotPng;
  }
  if (png_sig_cmp(signature, 0, sizeof(signature)) != 0) return DecodeOutcome::NotPng;

  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, diagnostics, onPngError, onPngWarning);
  if (png == nullptr) return DecodeOutcome::Failed;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return DecodeOutcome::Failed;
  }
  if (setjmp(png_jmpbuf(png)) != 0) {
    diagnostics->endOfFile = std::feof(file) != 0 ? 1 : 0;
    png_destroy_read_struct(&png, &info, nullptr);
    return DecodeOutcome::Failed;
  }
  png_init_io(png, file);
  png_set_sig_bytes(png, static_cast<int>(sizeof(signature)));
  png_read_info(png, info);
  int interlace = 0;
  png_get_IHDR(png, info, &diagnostics->width, &diagnostics->height, &diagnostics->bitDepth,
               &diagnostics->colourType, &interlace, nullptr, nullptr);
  if (diagnostics->bitDepth != layout.bitDepth || diagnostics->colourType != layout.colourType) {
    png_destroy_read_struct(&png, &info, nullptr);
    return DecodeOutcome::WrongKind;
  }
  if (diagnostics->width != expectedWidth || diagnostics->height != expectedHeight) {
    png_destroy_read_struct(&png, &info, nullptr);
    return DecodeOutcome::WrongSize;
  }
  if (pixels == nullptr) {
    png_destroy_read_struct(&png, &info, nullptr);
    return DecodeOutcome::HeaderOk;
  }
  // PNG stores 16-bit samples big-endian.
  if (layout.bitDepth == 16 && kLittleEndianHost) png_set_swap(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const std::size_t rowBytes = std::size_t{expectedWidth} * layout.bytesPerPixel;
  for (int pass = 0; pass < passes; ++pass) {
    for (png_uint_32 row = 0; row < expectedHeight; ++row) {
      png_read_row(png, pixels + std::size_t{row} * rowBytes, nullptr);
    }
  }
  // Reading to IEND checks the remaining chunks, so a file cut after its pixels is reported.
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return DecodeOutcome::Ok;
}

bool encodePng(std::FILE* file, const std::uint8_t* pixels, PngLayout layout, png_uint_32 width,
               png_uint_32 height, int compressionLevel, PngDiagnostics* diagnostics) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, diagnostics, onPngError, onPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, compressionLevel);
  png_set_IHDR(png, info, width, height, layout.bitDepth, layout.colourType, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (layout.bitDepth == 16 && kLittleEndianHost) png_set_swap(png);
  const std::size_t rowBytes = std::size_t{width} * layout.bytesPerPixel;
  for (png_uint_32 row = 0; row < height; ++row) {
    png_write_row(png, pixels + std::size_t{row} * rowBytes);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

std::string sizeText(png_uint_32 width, png_uint_32 height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

const char* colourTypeName(int colourType) {
  switch (colourType) {
    case PNG_COLOR_TYPE_GRAY:
      return "greyscale";
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      return "greyscale with alpha";
    case PNG_COLOR_TYPE_RGB:
      return "RGB";
    case PNG_COLOR_TYPE_RGB_ALPHA:
      return "RGBA";
    case PNG_COLOR_TYPE_PALETTE:
      return "palette";
    default:
      return "unknown colour type";
  }
}

// What a caller of readPixels expects: the layout, the size (0 for any) and, for messages,
// what the image is ("depth image"), the rule its layout breaks and where its size came from.
struct PngExpectation {
  PngLayout layout;
  png_uint_32 width;
  png_uint_32 height;
  const char* imageName;
  const char* layoutRule;
  const char* sizeSource;
};

// Decodes `file` into `pixels` (resized to the image; Sample is the type of one sample).
template <typename Sample>
Status readPixels(const std::filesystem::path& file, const PngExpectation& expected,
                  std::vector<Sample>& pixels) {
  const Location here{.file = file.string()};
  std::error_code kind;
  if (std::filesystem::is_directory(file, kind)) {
    return Status(StatusCode::Malformed,
                  std::string(expected.imageName) + " is a folder, not a PNG file", here);
  }
  FilePtr handle(std::fopen(file.c_str(), "rb"));
  if (!handle) {
    const int error = errno;
    if (error == ENOENT) {
      return Status(StatusCode::NotFound, std::string(expected.imageName) + " does not exist",
                    here);
    }
    return Status(StatusCode::IoError, std::string("cannot open: ") + std::strerror(error), here);
  }
  PngDiagnostics diagnostics{};
  DecodeOutcome outcome = decodePng(handle.get(), nullptr, expected.layout, expected.width,
                                    expected.height, &diagnostics);
  if (outcome == DecodeOutcome::HeaderOk) {
    // The header matched: only now is the image's memory taken.
    pixels.resize(std::size_t{expected.width} * expected.height * expected.layout.bytesPerPixel /
                  sizeof(Sample));
    std::rewind(handle.get());
    diagnostics = PngDiagnostics{};
    outcome = decodePng(handle.get(), reinterpret_cast<std::uint8_t*>(pixels.data()),
                        expected.layout, expected.width, expected.height, &diagnostics);
  }
  switch (outcome) {
    case DecodeOutcome::Ok:
      return Status::ok();
    case DecodeOutcome::NotPng:
      return Status(StatusCode::Malformed, "not a PNG file (bad signature)", here);
    case DecodeOutcome::ShortSignature:
      return Status(StatusCode::Truncated, "file ends inside the PNG signature", here);
    case DecodeOutcome::WrongKind:
      return Status(StatusCode::Unsupported,
                    "PNG is " + std::to_string(diagnostics.bitDepth) + "-bit " +
                        colourTypeName(diagnostics.colourType) + "; " + expected.layoutRule,
                    here);
    case DecodeOutcome::WrongSize:
      return Status(StatusCode::Malformed,
                    "PNG is " + sizeText(diagnostics.width, diagnostics.height) + " pixels; " +
                        expected.sizeSource + " " + sizeText(expected.width, expected.height),
                    here);
    case DecodeOutcome::HeaderOk:  // only returned when no pixels are given
    case DecodeOutcome::Failed:
      break;
  }
  if (diagnostics.endOfFile != 0) {
    return Status(StatusCode::Truncated,
                  std::string("PNG ends early (") + diagnostics.message + ")", here);
  }
  if (diagnostics.message[0] == '\0') {
    return Status(StatusCode::IoError, "libpng could not allocate its state", here);
  }
  return Status(StatusCode::Malformed, std::string("bad PNG data: ") + diagnostics.message, here);
}

Status writePixels(const std::filesystem::path& file, const std::uint8_t* pixels, PngLayout layout,
                   int width, int height, int compressionLevel) {
  const Location here{.file = file.string()};
  if (compressionLevel < 0 || compressionLevel > 9) {
    return Status(StatusCode::InvalidArgument,
                  "PNG compression level " + std::to_string(compressionLevel) + " is outside 0..9",
                  here);
  }
  FilePtr handle(std::fopen(file.c_str(), "wb"));
  if (!handle) {
    return Status(StatusCode::IoError, std::string("cannot create: ") + std::strerror(errno), here);
  }
  PngDiagnostics diagnostics{};
  const bool encoded = encodePng(handle.get(), pixels, layout, static_cast<png_uint_32>(width),
                                 static_cast<png_uint_32>(height), compressionLevel, &diagnostics);
  const bool flushed = std::fflush(handle.get()) == 0 && std::ferror(handle.get()) == 0;
  const int flushError = errno;
  const bool closed = std::fclose(handle.release()) == 0;
  if (encoded && flushed && closed) return Status::ok();
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
  if (!encoded && diagnostics.message[0] != '\0') {
    return Status(StatusCode::IoError, std::string("cannot write PNG: ") + diagnostics.message,
                  here);
  }
  return Status(StatusCode::IoError, std::string("cannot write PNG: ") + std::strerror(flushError),
                here);
}

}  // namespace

Result<DepthFrame> readDepthPng(const std::filesystem::path& file, const Intrinsics& intrinsics) {
  if (Status valid = intrinsics.validate(); !valid) {
    return valid.within(Location{.file = file.string()});
  }
  const PngExpectation expected{kDepthLayout,
                                static_cast<png_uint_32>(intrinsics.width),
                                static_cast<png_uint_32>(intrinsics.height),
                                "depth image",
                                "depth images must be 16-bit greyscale (millimetres)",
                                "the capture's intrinsics expect"};
  std::vector<std::uint16_t> pixels;
  SEGUE_RETURN_IF_ERROR(readPixels(file, expected, pixels));
  return DepthFrame(intrinsics, std::move(pixels));
}

Status writeDepthPng(const DepthFrame& frame, const std::filesystem::path& file,
                     int compressionLevel) {
  if (frame.empty()) {
    return Status(StatusCode::InvalidArgument, "depth frame is empty",
                  Location{.file = file.string()});
  }
  return writePixels(file, reinterpret_cast<const std::uint8_t*>(frame.millimetres().data()),
                     kDepthLayout, frame.width(), frame.height(), compressionLevel);
}

Result<ColourFrame> readColourPng(const std::filesystem::path& file, int width, int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    return Status(StatusCode::InvalidArgument,
                  "colour image size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is outside 1..16384",
                  Location{.file = file.string()});
  }
  const PngExpectation expected{
      kColourLayout,  static_cast<png_uint_32>(width),   static_cast<png_uint_32>(height),
      "colour image", "colour images must be 8-bit RGB", "the colour stream's frames are"};
  std::vector<std::uint8_t> pixels;
  SEGUE_RETURN_IF_ERROR(readPixels(file, expected, pixels));
  return ColourFrame(width, height, std::move(pixels));
}

Status writeColourPng(const ColourFrame& frame, const std::filesystem::path& file,
                      int compressionLevel) {
  if (frame.empty()) {
    return Status(StatusCode::InvalidArgument, "colour frame is empty",
                  Location{.file = file.string()});
  }
  return writePixels(file, frame.rgb().data(), kColourLayout, frame.width(), frame.height(),
                     compressionLevel);
}

}  // namespace segue
