// The colour stream of a capture: exact round trips through the native format (its own image
// size, lossless PNG), and every kind of damage named with its file and frame.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "RandomCapture.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

constexpr int kColourWidth = 12;
constexpr int kColourHeight = 9;

// Frame f: every byte from a hash of its position and f, so frames differ everywhere.
ColourFrame colourFrame(int f, int width = kColourWidth, int height = kColourHeight) {
  ColourFrame frame(width, height);
  std::uint32_t state = 2654435761U * static_cast<std::uint32_t>(f + 1);
  for (std::uint8_t& byte : frame.rgb()) {
    state = state * 1664525U + 1013904223U;
    byte = static_cast<std::uint8_t>(state >> 24U);
  }
  return frame;
}

Capture captureWithColour(std::int64_t frames, bool depth) {
  test::RandomCaptureSpec spec;
  spec.seed = 17;
  spec.frames = frames;
  spec.width = 8;
  spec.height = 6;
  spec.depth = depth;
  spec.roles = {TrackRole::Sensor};
  Capture capture = test::makeRandomCapture(spec);
  std::vector<ColourFrame> colour;
  for (int f = 0; f < frames; ++f)
    colour.push_back(colourFrame(f));
  capture.setColourSource(std::make_shared<InMemoryColourSource>(std::move(colour)));
  return capture;
}

TEST(ColourStream, RoundTripsExactlyBesideDepthWithItsOwnSize) {
  const Capture original = captureWithColour(4, true);
  ASSERT_TRUE(original.validate().isOk());
  test::ScratchDir scratch("colour-roundtrip");
  const auto folder = scratch / "capture";
  ASSERT_TRUE(writeNativeCapture(original, folder).isOk());
  EXPECT_TRUE(std::filesystem::exists(folder / "colour" / "000003.png"));
  nlohmann::json document;
  std::ifstream(folder / "capture.json") >> document;
  EXPECT_EQ(document["streams"]["colour"]["width"], kColourWidth);
  EXPECT_EQ(document["streams"]["colour"]["height"], kColourHeight);
  EXPECT_EQ(document["streams"]["colour"]["folder"], "colour");

  auto back = readNativeCapture(folder);
  ASSERT_TRUE(back) << back.status().describe();
  test::expectSameCapture(original, *back);
  ASSERT_TRUE(back->hasColour());
  EXPECT_EQ(back->colourSource()->width(), kColourWidth);
  EXPECT_EQ(back->colourSource()->height(), kColourHeight);
  for (int f = 0; f < 4; ++f) {
    auto frame = back->colourFrame(f);
    ASSERT_TRUE(frame) << frame.status().describe();
    EXPECT_EQ(*frame, colourFrame(f)) << "frame " << f;
  }
  EXPECT_FALSE(back->colourFrame(4));
  EXPECT_FALSE(back->colourFrame(-1));
}

TEST(ColourStream, ACaptureOfColourAloneRoundTrips) {
  Capture original("colour only", 15.0);
  original.setColourSource(std::make_shared<InMemoryColourSource>(
      std::vector<ColourFrame>{colourFrame(0), colourFrame(1)}));
  EXPECT_EQ(original.frameCount(), 2);
  test::ScratchDir scratch("colour-only");
  ASSERT_TRUE(writeNativeCapture(original, scratch / "c").isOk());
  auto back = readNativeCapture(scratch / "c");
  ASSERT_TRUE(back) << back.status().describe();
  EXPECT_EQ(back->frameCount(), 2);
  EXPECT_FALSE(back->hasDepth());
  EXPECT_EQ(*back->colourFrame(1), colourFrame(1));
}

TEST(ColourStream, AFrameCountThatDisagreesIsRefused) {
  Capture capture = captureWithColour(3, true);
  capture.setColourSource(std::make_shared<InMemoryColourSource>(
      std::vector<ColourFrame>{colourFrame(0), colourFrame(1)}));
  const Status valid = capture.validate();
  EXPECT_EQ(valid.code(), StatusCode::Malformed);
  EXPECT_NE(valid.message().find("colour stream has 2 frames"), std::string::npos)
      << valid.describe();
  test::ScratchDir scratch("colour-mismatch");
  EXPECT_FALSE(writeNativeCapture(capture, scratch / "c").isOk());
  EXPECT_FALSE(std::filesystem::exists(scratch / "c"));
}

class ColourStreamBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(writeNativeCapture(captureWithColour(3, true), folder_).isOk());
  }

  // Opens, then reads every colour frame; the first problem.
  Status openAndReadColour() const {
    auto capture = readNativeCapture(folder_);
    if (!capture) return capture.status();
    for (std::int64_t f = 0; f < capture->frameCount(); ++f) {
      auto colour = capture->colourFrame(f);
      if (!colour) return colour.status();
    }
    return Status::ok();
  }

  void editJson(const std::function<void(nlohmann::json&)>& edit) const {
    nlohmann::json document;
    std::ifstream(folder_ / "capture.json") >> document;
    edit(document);
    std::ofstream(folder_ / "capture.json", std::ios::trunc) << document.dump(2);
  }

  static std::string describe(const Status& status) { return status.describe(); }

  test::ScratchDir scratch_{"colour-bad"};
  std::filesystem::path folder_ = scratch_ / "capture";
};

TEST_F(ColourStreamBadInput, TheBaselineIsGood) {
  EXPECT_TRUE(openAndReadColour().isOk());
}

TEST_F(ColourStreamBadInput, AMissingFrameFileIsFoundAtOpenTime) {
  std::filesystem::remove(folder_ / "colour" / "000001.png");
  const Status status = readNativeCapture(folder_).status();
  EXPECT_EQ(status.code(), StatusCode::NotFound);
  EXPECT_EQ(status.where().frame, 1);
  EXPECT_NE(describe(status).find("colour frame file 000001.png is missing"), std::string::npos)
      << describe(status);
}

TEST_F(ColourStreamBadInput, ADepthImageInTheColourFolderIsNamed) {
  std::filesystem::copy_file(folder_ / "depth" / "000002.png", folder_ / "colour" / "000002.png",
                             std::filesystem::copy_options::overwrite_existing);
  const Status status = openAndReadColour();
  EXPECT_EQ(status.code(), StatusCode::Unsupported);
  EXPECT_EQ(status.where().frame, 2);
  EXPECT_NE(status.where().file.find("colour/000002.png"), std::string::npos) << describe(status);
  EXPECT_NE(describe(status).find("colour images must be 8-bit RGB"), std::string::npos)
      << describe(status);
}

TEST_F(ColourStreamBadInput, AFrameOfAnotherSizeIsNamed) {
  ASSERT_TRUE(writeColourPng(colourFrame(0, 4, 3), folder_ / "colour" / "000000.png").isOk());
  const Status status = openAndReadColour();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().frame, 0);
  EXPECT_NE(describe(status).find("PNG is 4x3 pixels; the colour stream's frames are 12x9"),
            std::string::npos)
      << describe(status);
}

TEST_F(ColourStreamBadInput, ATruncatedFrameIsNamed) {
  const auto png = folder_ / "colour" / "000001.png";
  std::filesystem::resize_file(png, std::filesystem::file_size(png) / 2);
  const Status status = openAndReadColour();
  EXPECT_EQ(status.code(), StatusCode::Truncated);
  EXPECT_EQ(status.where().frame, 1);
}

TEST_F(ColourStreamBadInput, BadStreamDescriptionsAreNamed) {
  editJson([](nlohmann::json& j) { j["streams"]["colour"].erase("width"); });
  Status status = readNativeCapture(folder_).status();
  EXPECT_FALSE(status.isOk());
  EXPECT_NE(describe(status).find("streams.colour"), std::string::npos) << describe(status);
  editJson([](nlohmann::json& j) { j["streams"]["colour"]["width"] = 0; });
  status = readNativeCapture(folder_).status();
  EXPECT_NE(describe(status).find("width must lie in 1..16384"), std::string::npos)
      << describe(status);
  editJson([](nlohmann::json& j) {
    j["streams"]["colour"]["width"] = kColourWidth;
    j["streams"]["colour"]["folder"] = "../elsewhere";
  });
  status = readNativeCapture(folder_).status();
  EXPECT_NE(describe(status).find("must be a relative path inside the capture folder"),
            std::string::npos)
      << describe(status);
  editJson([](nlohmann::json& j) {
    j["streams"]["colour"]["folder"] = "colour";
    j["streams"]["colour"]["registered"] = "yes";
  });
  status = readNativeCapture(folder_).status();
  EXPECT_NE(describe(status).find("streams.colour.registered: malformed: expected true or false"),
            std::string::npos)
      << describe(status);
}

TEST(ColourStream, RegistrationToTheDepthRoundTripsAndIsOffUnlessSaid) {
  test::ScratchDir scratch("colour-registered");
  Capture unregistered = captureWithColour(2, true);
  EXPECT_FALSE(unregistered.colourRegisteredToDepth());
  ASSERT_TRUE(writeNativeCapture(unregistered, scratch / "off").isOk());
  EXPECT_FALSE(readNativeCapture(scratch / "off")->colourRegisteredToDepth());

  Capture registered = captureWithColour(2, true);
  registered.setColourSource(std::make_shared<InMemoryColourSource>(
                                 std::vector<ColourFrame>{colourFrame(0), colourFrame(1)}),
                             true);
  ASSERT_TRUE(registered.colourRegisteredToDepth());
  ASSERT_TRUE(writeNativeCapture(registered, scratch / "on").isOk());
  nlohmann::json document;
  std::ifstream(scratch / "on" / "capture.json") >> document;
  EXPECT_EQ(document["streams"]["colour"]["registered"], true);
  EXPECT_TRUE(readNativeCapture(scratch / "on")->colourRegisteredToDepth());

  // Files written before the key existed say nothing: not registered.
  document["streams"]["colour"].erase("registered");
  std::ofstream(scratch / "on" / "capture.json", std::ios::trunc) << document.dump(2);
  auto older = readNativeCapture(scratch / "on");
  ASSERT_TRUE(older) << older.status().describe();
  EXPECT_FALSE(older->colourRegisteredToDepth());
  // Without a colour stream there is nothing registered.
  registered.setColourSource(nullptr, true);
  EXPECT_FALSE(registered.colourRegisteredToDepth());
}

}  // namespace
}  // namespace segue
