#pragma once
// H.264 in MP4 through FFmpeg's libraries (Debian's libavcodec with libx264): what talks and
// web pages play. Frames are RGB, top row first; sizes must be even (4:2:0 chroma).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "segue/util/Status.h"

namespace segue::render {

class Mp4Encoder {
 public:
  // `fps` may be fractional (a capture's 30.58 Hz); the stream keeps it exactly enough for
  // players (a rational of at most 100000).
  // `shownName` is the file messages name (the target, when `file` is its temporary).
  static Result<std::unique_ptr<Mp4Encoder>> open(const std::filesystem::path& file, int width,
                                                  int height, double fps,
                                                  const std::string& shownName = {});
  ~Mp4Encoder();
  Mp4Encoder(const Mp4Encoder&) = delete;
  Mp4Encoder& operator=(const Mp4Encoder&) = delete;

  // One frame: height rows of width RGB triples, `rowBytes` apart (negative: bottom-up rows).
  Status encode(const std::uint8_t* firstRow, std::ptrdiff_t rowBytes);
  // Flushes the encoder and writes the MP4 index; the file is complete after this.
  Status finish();

 private:
  struct Impl;
  Mp4Encoder() = default;
  std::unique_ptr<Impl> impl_;
};

}  // namespace segue::render
