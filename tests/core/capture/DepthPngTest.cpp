#include <gtest/gtest.h>

#include "RandomCapture.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

std::filesystem::path fixture(const std::string& name) {
  return test::testDataDir() / "bad" / name;
}

Intrinsics sized(int width, int height) {
  return Intrinsics{.width = width, .height = height, .fx = 5.0, .fy = 5.0, .cx = 1.5, .cy = 1.0};
}

TEST(DepthPng, ReadsSixteenBitGreyscaleInMillimetres) {
  auto depth = readDepthPng(fixture("grey16_4x3.png"), sized(4, 3));
  ASSERT_TRUE(depth.isOk()) << depth.status().describe();
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u)
      EXPECT_EQ(depth->at(u, v), (v * 4 + u + 1) * 1000) << u << "," << v;
  }
  EXPECT_EQ(depth->intrinsics(), sized(4, 3));
}

TEST(DepthPng, ReadsInterlacedImages) {
  auto depth = readDepthPng(fixture("grey16_adam7_5x4.png"), sized(5, 4));
  ASSERT_TRUE(depth.isOk()) << depth.status().describe();
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 5; ++u)
      EXPECT_EQ(depth->at(u, v), v * 5 + u + 100) << u << "," << v;
  }
}

TEST(DepthPng, RoundTripsEveryValueAtEveryCompressionLevel) {
  test::SplitMix64 random(7);
  const DepthFrame original = test::makeRandomDepth(random, Intrinsics::kinectV1());
  test::ScratchDir scratch("depth-png");
  for (int level : {0, 3, 9}) {
    const auto file = scratch / ("level" + std::to_string(level) + ".png");
    ASSERT_TRUE(writeDepthPng(original, file, level).isOk());
    auto back = readDepthPng(file, Intrinsics::kinectV1());
    ASSERT_TRUE(back.isOk()) << back.status().describe();
    EXPECT_TRUE(*back == original) << "level " << level;
  }
}

TEST(DepthPng, EightBitIsUnsupported) {
  auto depth = readDepthPng(fixture("grey8_4x3.png"), sized(4, 3));
  ASSERT_EQ(depth.status().code(), StatusCode::Unsupported);
  EXPECT_NE(depth.status().message().find("8-bit greyscale"), std::string::npos)
      << depth.status().describe();
  EXPECT_NE(depth.status().message().find("must be 16-bit greyscale"), std::string::npos);
  EXPECT_EQ(depth.status().where().file, fixture("grey8_4x3.png").string());
}

TEST(DepthPng, ColourIsUnsupported) {
  auto depth = readDepthPng(fixture("rgb16_4x3.png"), sized(4, 3));
  ASSERT_EQ(depth.status().code(), StatusCode::Unsupported);
  EXPECT_NE(depth.status().message().find("16-bit RGB"), std::string::npos)
      << depth.status().describe();
}

TEST(DepthPng, TruncatedFileIsReported) {
  auto depth = readDepthPng(fixture("truncated_4x3.png"), sized(4, 3));
  ASSERT_EQ(depth.status().code(), StatusCode::Truncated) << depth.status().describe();
  EXPECT_EQ(depth.status().where().file, fixture("truncated_4x3.png").string());
}

TEST(DepthPng, FileCutAfterThePixelsIsTruncated) {
  // Everything but the final IEND chunk: the pixels decode, the file is still incomplete.
  test::ScratchDir scratch("depth-png-cut");
  const auto whole = scratch / "whole.png";
  ASSERT_TRUE(writeDepthPng(DepthFrame(sized(4, 3)), whole).isOk());
  const auto size = std::filesystem::file_size(whole);
  std::filesystem::resize_file(whole, size - 12);
  EXPECT_EQ(readDepthPng(whole, sized(4, 3)).status().code(), StatusCode::Truncated);
  std::filesystem::resize_file(whole, 5);
  EXPECT_EQ(readDepthPng(whole, sized(4, 3)).status().code(), StatusCode::Truncated);
}

TEST(DepthPng, NonPngIsMalformed) {
  auto depth = readDepthPng(fixture("not_a_png.png"), sized(4, 3));
  EXPECT_EQ(depth.status().code(), StatusCode::Malformed);
  EXPECT_NE(depth.status().message().find("not a PNG"), std::string::npos);
}

TEST(DepthPng, SizeMustMatchTheIntrinsics) {
  auto depth = readDepthPng(fixture("grey16_4x3.png"), sized(5, 3));
  ASSERT_EQ(depth.status().code(), StatusCode::Malformed);
  EXPECT_NE(depth.status().message().find("PNG is 4x3 pixels"), std::string::npos)
      << depth.status().describe();
  EXPECT_NE(depth.status().message().find("expect 5x3"), std::string::npos);
}

TEST(DepthPng, MissingFileIsNotFound) {
  auto depth = readDepthPng(fixture("no_such_frame.png"), sized(4, 3));
  EXPECT_EQ(depth.status().code(), StatusCode::NotFound);
  EXPECT_EQ(depth.status().where().file, fixture("no_such_frame.png").string());
}

TEST(DepthPng, WriteRejectsBadArguments) {
  test::ScratchDir scratch("depth-png-args");
  EXPECT_EQ(writeDepthPng(DepthFrame(sized(4, 3)), scratch / "a.png", 10).code(),
            StatusCode::InvalidArgument);
  EXPECT_EQ(writeDepthPng(DepthFrame(), scratch / "b.png").code(), StatusCode::InvalidArgument);
  EXPECT_EQ(writeDepthPng(DepthFrame(sized(4, 3)), scratch / "missing" / "c.png").code(),
            StatusCode::IoError);
  EXPECT_FALSE(std::filesystem::exists(scratch / "a.png"));
}

}  // namespace
}  // namespace segue
