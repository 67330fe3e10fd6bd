#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>

// After <cstdio>: jpeglib.h uses FILE without including it.
#include <jpeglib.h>

#include "OniRecording.h"
#include "OpenNi2Device.h"
#include "OpenNi2TestMain.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue::plugins {
namespace {

std::vector<std::uint16_t> pixelsOf(const DepthFrame& frame) {
  return {frame.millimetres().begin(), frame.millimetres().end()};
}

TEST(Oni16z, DecodesTableDifferencesEscapesAndRuns) {
  // Table {0, 1000, 1001, 2000}; first index 1; then: nibbles (index -= nibble - 6: 5 -> +1,
  // 6 -> +0) = 0x56,
  // a run 0xE1 (two more of the last), 0xFF escape with a full index 0x0000, and a nibble
  // byte whose low half pads (0xD).
  const std::vector<std::uint8_t> bytes = {4,    0, 0, 0,    0xE8, 0x03, 0xE9, 0x03, 0xD0,
                                           0x07, 1, 0, 0x56, 0xE1, 0xFF, 0x00, 0x00, 0x3D};
  std::vector<std::uint16_t> out;
  ASSERT_TRUE(decodeDepth16zWithTable(bytes.data(), bytes.size(), out, 7).isOk());
  // 1000, 1001 (+1), 1001 (+0), 1001, 1001 (run), 0 (index 0), 2000 (+3).
  EXPECT_EQ(out, (std::vector<std::uint16_t>{1000, 1001, 1001, 1001, 1001, 0, 2000}));
  // One pixel too many, or an index past the table, is refused.
  EXPECT_FALSE(decodeDepth16zWithTable(bytes.data(), bytes.size(), out, 6).isOk());
  std::vector<std::uint8_t> outside = bytes;
  outside[10] = 9;
  EXPECT_FALSE(decodeDepth16zWithTable(outside.data(), outside.size(), out, 7).isOk());
}

// A JPEG of a width x height image of one colour, through libjpeg.
std::vector<std::uint8_t> solidJpeg(int width, int height, const std::uint8_t rgb[3]) {
  jpeg_compress_struct info;
  jpeg_error_mgr errors;
  info.err = jpeg_std_error(&errors);
  jpeg_create_compress(&info);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&info, &buffer, &size);
  info.image_width = static_cast<JDIMENSION>(width);
  info.image_height = static_cast<JDIMENSION>(height);
  info.input_components = 3;
  info.in_color_space = JCS_RGB;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, 95, TRUE);
  jpeg_start_compress(&info, TRUE);
  std::vector<std::uint8_t> row(static_cast<std::size_t>(width) * 3);
  for (int u = 0; u < width; ++u)
    std::copy(rgb, rgb + 3, row.begin() + u * 3);
  while (info.next_scanline < info.image_height) {
    JSAMPROW rows[] = {row.data()};
    jpeg_write_scanlines(&info, rows, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  std::vector<std::uint8_t> bytes(buffer, buffer + size);
  std::free(buffer);
  return bytes;
}

TEST(OniColour, DecodesRawYuvGreyAndJpegFramesToRgb) {
  const std::vector<std::uint8_t> rgb = {10, 20, 30, 40, 50, 60};
  auto raw = decodeColourFrame(rgb, false, 200, 2, 1);
  ASSERT_TRUE(raw) << raw.status().describe();
  EXPECT_EQ(std::vector<std::uint8_t>(raw->rgb().begin(), raw->rgb().end()), rgb);
  // BT.601 video range: Y 16 is black, 235 white; U = V = 128 carries no colour.
  const std::vector<std::uint8_t> uyvy = {128, 16, 128, 235};
  auto yuv = decodeColourFrame(uyvy, false, 201, 2, 1);
  ASSERT_TRUE(yuv) << yuv.status().describe();
  EXPECT_EQ(std::vector<std::uint8_t>(yuv->rgb().begin(), yuv->rgb().end()),
            (std::vector<std::uint8_t>{0, 0, 0, 255, 255, 255}));
  const std::vector<std::uint8_t> yuyv = {16, 128, 235, 128};
  auto swapped = decodeColourFrame(yuyv, false, 205, 2, 1);
  ASSERT_TRUE(swapped);
  EXPECT_EQ(*swapped, *yuv);
  auto grey = decodeColourFrame(std::vector<std::uint8_t>{7, 200}, false, 202, 2, 1);
  ASSERT_TRUE(grey);
  EXPECT_EQ(std::vector<std::uint8_t>(grey->rgb().begin(), grey->rgb().end()),
            (std::vector<std::uint8_t>{7, 7, 7, 200, 200, 200}));

  const std::uint8_t orange[3] = {200, 100, 50};
  const auto jpeg = solidJpeg(16, 8, orange);
  auto decoded = decodeColourFrame(jpeg, true, 200, 16, 8);
  ASSERT_TRUE(decoded) << decoded.status().describe();
  for (std::size_t i = 0; i < decoded->byteSize(); ++i) {
    EXPECT_NEAR(decoded->rgb()[i], orange[i % 3], 3) << "byte " << i;
  }

  // Wrong sizes, unknown formats and broken JPEGs are errors, not crashes.
  EXPECT_EQ(decodeColourFrame(rgb, false, 200, 3, 1).status().code(), StatusCode::Malformed);
  EXPECT_EQ(decodeColourFrame(rgb, false, 203, 2, 1).status().code(), StatusCode::Unsupported);
  EXPECT_EQ(decodeColourFrame(jpeg, true, 200, 8, 8).status().code(), StatusCode::Malformed);
  std::vector<std::uint8_t> cut(jpeg.begin(), jpeg.begin() + static_cast<long>(jpeg.size() / 3));
  EXPECT_FALSE(decodeColourFrame(cut, true, 200, 16, 8)) << "a JPEG cut short decoded";
  EXPECT_FALSE(decodeColourFrame(rgb, true, 200, 2, 1));
}

TEST(OpenNi2, DummyRecordToOniThenPlaybackAndSeekFrameAccurately) {
  test::ScratchDir scratch("oni");
  const auto oni = scratch / "dummy.oni";
  LiveRecordingOptions options;
  options.frames = 20;
  options.oniFile = oni;
  auto live = recordOpenNi2Device("Dummy", options);
  if (!live && live.status().code() == StatusCode::NotFound) {
    GTEST_SKIP() << "OpenNI2 Dummy device unavailable: " << live.status().describe();
  }
  ASSERT_TRUE(live) << live.status().describe();
  ASSERT_EQ(live->frameCount(), 20);
  const Intrinsics k = *live->intrinsics();
  EXPECT_EQ(k.width, 320);
  EXPECT_EQ(k.height, 240);
  EXPECT_DOUBLE_EQ(k.cx, 160.0);

  auto recording = scanOniFile(oni);
  ASSERT_TRUE(recording) << recording.status().describe();
  const OniStream* depth = recording->depth();
  ASSERT_NE(depth, nullptr);
  EXPECT_EQ(depth->codec, "16zT");
  EXPECT_EQ(depth->width, 320);
  EXPECT_EQ(depth->fps, 30);
  // The recorder starts and stops around the reads: it holds the live frames give or take
  // one at either end.
  const auto recorded = static_cast<std::int64_t>(depth->frames.size());
  ASSERT_GE(recorded, 18);
  ASSERT_LE(recorded, 22);

  // Sequential decode; the recorded frames' numbers and timestamps are consecutive.
  std::vector<std::vector<std::uint16_t>> sequential;
  for (std::int64_t f = 0; f < recorded; ++f) {
    auto frame = readOniDepthFrame(*recording, *depth, f, k);
    ASSERT_TRUE(frame) << frame.status().describe();
    sequential.push_back(pixelsOf(*frame));
    if (f > 0) {
      EXPECT_EQ(depth->frames[static_cast<std::size_t>(f)].frameId,
                depth->frames[static_cast<std::size_t>(f - 1)].frameId + 1);
      EXPECT_GT(depth->frames[static_cast<std::size_t>(f)].timestampMicroseconds,
                depth->frames[static_cast<std::size_t>(f - 1)].timestampMicroseconds);
    }
  }
  // The Dummy device's frames differ from one another, so equality below identifies a frame.
  EXPECT_NE(sequential[0], sequential[5]);
  // Live frame i is recorded frame i - shift, for one shift, wherever both exist.
  const auto liveFrame = [&](std::int64_t f) { return pixelsOf(**live->depthFrame(f)); };
  std::int64_t shift = 99;
  for (std::int64_t candidate = -2; candidate <= 2 && shift == 99; ++candidate) {
    if (candidate >= 0 && candidate < recorded && sequential[0] == liveFrame(candidate)) {
      shift = candidate;
    }
    if (candidate < 0 && sequential[static_cast<std::size_t>(-candidate)] == liveFrame(0)) {
      shift = candidate;
    }
  }
  ASSERT_NE(shift, 99) << "the recording and the live frames do not line up";
  std::int64_t matched = 0;
  for (std::int64_t f = 0; f < 20; ++f) {
    const std::int64_t r = f - shift;
    if (r < 0 || r >= recorded) continue;
    EXPECT_EQ(liveFrame(f), sequential[static_cast<std::size_t>(r)]) << "frame " << f;
    ++matched;
  }
  EXPECT_GE(matched, 18);
  // Seeks in any order return exactly the frame asked for.
  for (std::int64_t f : std::initializer_list<std::int64_t>{17, 3, recorded - 1, 0, 11, 11}) {
    auto frame = readOniDepthFrame(*recording, *depth, f, k);
    ASSERT_TRUE(frame);
    EXPECT_EQ(pixelsOf(*frame), sequential[static_cast<std::size_t>(f)]) << "seek to " << f;
  }
  EXPECT_FALSE(readOniDepthFrame(*recording, *depth, recorded, k));

  // The Dummy device's colour stream is recorded beside the depth, and stored losslessly in
  // the .oni: every live colour frame is one of the recorded ones.
  ASSERT_TRUE(live->hasColour());
  const OniStream* colour = recording->colour();
  ASSERT_NE(colour, nullptr);
  EXPECT_EQ(colour->width, live->colourSource()->width());
  EXPECT_EQ(colour->height, live->colourSource()->height());
  std::vector<ColourFrame> recordedColour;
  for (std::size_t f = 0; f < colour->frames.size(); ++f) {
    auto frame = readOniColourFrame(*recording, *colour, static_cast<std::int64_t>(f));
    ASSERT_TRUE(frame) << frame.status().describe();
    recordedColour.push_back(std::move(frame).value());
  }
  for (std::int64_t f = 2; f < 18; ++f) {
    auto frame = live->colourFrame(f);
    ASSERT_TRUE(frame);
    EXPECT_NE(std::find(recordedColour.begin(), recordedColour.end(), *frame), recordedColour.end())
        << "live colour frame " << f << " is not in the recording";
  }

  // Live -> native format -> read back: the same frames.
  const auto native = scratch / "dummy_native";
  ASSERT_TRUE(writeNativeCapture(*live, native).isOk());
  auto reread = readNativeCapture(native);
  ASSERT_TRUE(reread) << reread.status().describe();
  ASSERT_EQ(reread->frameCount(), 20);
  EXPECT_EQ(pixelsOf(**reread->depthFrame(13)), pixelsOf(**live->depthFrame(13)));
  ASSERT_TRUE(reread->hasColour());
  EXPECT_EQ(*reread->colourFrame(13), *live->colourFrame(13));
}

TEST(OpenNi2, BadOniFilesAreDiagnosed) {
  test::ScratchDir scratch("bad-oni");
  std::ofstream(scratch / "short.oni") << "NI1";
  auto truncated = scanOniFile(scratch / "short.oni");
  ASSERT_FALSE(truncated);
  EXPECT_EQ(truncated.status().code(), StatusCode::Truncated);
  std::ofstream(scratch / "other.oni") << std::string(64, 'x');
  auto other = scanOniFile(scratch / "other.oni");
  ASSERT_FALSE(other);
  EXPECT_NE(other.status().message().find("NI10"), std::string::npos);
}

TEST(OpenNi2, IntrinsicsFromFieldOfView) {
  // OpenNI2's PS1080 depth: 58.5 x 45.6 degrees; at 640 x 480, fx = 320 / tan(29.25 deg).
  const Intrinsics k = intrinsicsFromFieldOfView(640, 480, 1.0210176, 0.7958701);
  EXPECT_NEAR(k.fx, 571.4, 0.2);
  EXPECT_NEAR(k.fy, 570.9, 0.1);  // 240 / tan(22.8 deg)
  EXPECT_DOUBLE_EQ(k.cx, 320.0);
  EXPECT_DOUBLE_EQ(k.cy, 240.0);
}

}  // namespace
}  // namespace segue::plugins

int main(int argc, char** argv) {
  return segue::test::runOpenNi2Tests(argc, argv, "openni2_test");
}
