// Every kind of damage a native capture can have gives a Status that names the file, the line
// or frame, and what was expected; never a crash, never a half-built Capture.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "RandomCapture.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

using nlohmann::json;

class NativeFormatBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    test::RandomCaptureSpec spec;
    spec.seed = 9;
    spec.frames = 3;
    spec.width = 8;
    spec.height = 6;
    spec.roles = {TrackRole::Sensor};
    ASSERT_TRUE(writeNativeCapture(test::makeRandomCapture(spec), folder_).isOk());
  }

  std::filesystem::path file(const std::string& name) const { return folder_ / name; }

  void editJson(const std::function<void(json&)>& edit) const {
    json document;
    std::ifstream(file("capture.json")) >> document;
    edit(document);
    std::ofstream(file("capture.json"), std::ios::trunc) << document.dump(2);
  }

  std::vector<std::string> lines(const std::string& name) const {
    std::ifstream stream(file(name));
    std::vector<std::string> result;
    for (std::string line; std::getline(stream, line);)
      result.push_back(line);
    return result;
  }

  void writeLines(const std::string& name, const std::vector<std::string>& content) const {
    std::ofstream stream(file(name), std::ios::trunc);
    for (const auto& line : content)
      stream << line << '\n';
  }

  // Replaces field `column` (0-based) of 1-based line `line` of the sensor track.
  void setCsvField(int line, std::size_t column, const std::string& value) const {
    auto content = lines("sensor.csv");
    std::vector<std::string> fields;
    std::stringstream row(content[static_cast<std::size_t>(line - 1)]);
    for (std::string field; std::getline(row, field, ',');)
      fields.push_back(field);
    fields[column] = value;
    std::string joined;
    for (std::size_t i = 0; i < fields.size(); ++i)
      joined += (i ? "," : "") + fields[i];
    content[static_cast<std::size_t>(line - 1)] = joined;
    writeLines("sensor.csv", content);
  }

  Status open() const { return readNativeCapture(folder_).status(); }

  // Opens, then reads every depth frame; the first problem.
  Status openAndReadDepth() const {
    auto capture = readNativeCapture(folder_);
    if (!capture) return capture.status();
    for (std::int64_t f = 0; f < capture->frameCount(); ++f) {
      auto depth = capture->depthFrame(f);
      if (!depth) return depth.status();
    }
    return Status::ok();
  }

  static bool mentions(const Status& status, const std::string& text) {
    return status.describe().find(text) != std::string::npos;
  }

  test::ScratchDir scratch_{"native-bad"};
  std::filesystem::path folder_ = scratch_ / "capture";
};

TEST_F(NativeFormatBadInput, TheBaselineIsGood) {
  EXPECT_TRUE(openAndReadDepth().isOk());
}

TEST_F(NativeFormatBadInput, MissingFolder) {
  const Status status = readNativeCapture(scratch_ / "nowhere").status();
  EXPECT_EQ(status.code(), StatusCode::NotFound);
  EXPECT_EQ(status.where().file, (scratch_ / "nowhere").string());
}

TEST_F(NativeFormatBadInput, MissingCaptureJson) {
  std::filesystem::remove(file("capture.json"));
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::NotFound);
  EXPECT_EQ(status.where().file, file("capture.json").string());
  EXPECT_FALSE(isNativeCapture(folder_));
}

TEST_F(NativeFormatBadInput, MissingTrackFile) {
  std::filesystem::remove(file("sensor.csv"));
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::NotFound);
  EXPECT_EQ(status.where().file, file("sensor.csv").string());
}

TEST_F(NativeFormatBadInput, MissingDepthPngIsFoundAtOpenTime) {
  std::filesystem::remove(file("depth/000001.png"));
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::NotFound);
  EXPECT_EQ(status.where().frame, 1);
  EXPECT_EQ(status.where().file, file("depth/000001.png").string());
  EXPECT_TRUE(mentions(status, "declares 3 frames, the folder holds 2")) << status.describe();
}

TEST_F(NativeFormatBadInput, ADepthFrameThatIsAFolderIsSaidToBeOne) {
  std::filesystem::remove(file("depth/000001.png"));
  std::filesystem::create_directory(file("depth/000001.png"));
  const Status status = openAndReadDepth();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().file, file("depth/000001.png").string());
  EXPECT_TRUE(mentions(status, "is a folder, not a PNG file")) << status.describe();
}

TEST_F(NativeFormatBadInput, ExtraDepthPng) {
  std::filesystem::copy_file(file("depth/000000.png"), file("depth/000003.png"));
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_TRUE(mentions(status, "000003.png")) << status.describe();
}

TEST_F(NativeFormatBadInput, TruncatedPng) {
  std::filesystem::resize_file(file("depth/000001.png"),
                               std::filesystem::file_size(file("depth/000001.png")) / 2);
  const Status status = openAndReadDepth();
  EXPECT_EQ(status.code(), StatusCode::Truncated) << status.describe();
  EXPECT_EQ(status.where().frame, 1);
  EXPECT_EQ(status.where().file, file("depth/000001.png").string());
}

TEST_F(NativeFormatBadInput, EightBitPng) {
  std::filesystem::copy_file(test::testDataDir() / "bad" / "grey8_4x3.png",
                             file("depth/000002.png"),
                             std::filesystem::copy_options::overwrite_existing);
  const Status status = openAndReadDepth();
  EXPECT_EQ(status.code(), StatusCode::Unsupported);
  EXPECT_EQ(status.where().frame, 2);
  EXPECT_TRUE(mentions(status, "16-bit greyscale")) << status.describe();
}

TEST_F(NativeFormatBadInput, RgbPng) {
  std::filesystem::copy_file(test::testDataDir() / "bad" / "rgb16_4x3.png",
                             file("depth/000000.png"),
                             std::filesystem::copy_options::overwrite_existing);
  const Status status = openAndReadDepth();
  EXPECT_EQ(status.code(), StatusCode::Unsupported);
  EXPECT_EQ(status.where().frame, 0);
  EXPECT_TRUE(mentions(status, "RGB")) << status.describe();
}

TEST_F(NativeFormatBadInput, PngSizeDiffersFromIntrinsics) {
  editJson([](json& j) { j["intrinsics"]["width"] = 9; });
  const Status status = openAndReadDepth();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().frame, 0);
  EXPECT_TRUE(mentions(status, "PNG is 8x6 pixels; the capture's intrinsics expect 9x6"))
      << status.describe();
}

TEST_F(NativeFormatBadInput, WrongJointCountInARow) {
  auto content = lines("sensor.csv");
  std::string& row = content[2];  // line 3, frame 1
  for (int i = 0; i < 5; ++i)
    row.erase(row.rfind(','));
  writeLines("sensor.csv", content);
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().file, file("sensor.csv").string());
  EXPECT_EQ(status.where().line, 3);
  EXPECT_EQ(status.where().frame, 1);
  EXPECT_TRUE(mentions(status, "row has 97 fields; expected 102")) << status.describe();
}

TEST_F(NativeFormatBadInput, NanInACsv) {
  setCsvField(2, 2, "nan");
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().line, 2);
  EXPECT_EQ(status.where().field, "column HipCenter_x");
  EXPECT_TRUE(mentions(status, "expected a finite coordinate")) << status.describe();
}

TEST_F(NativeFormatBadInput, InfinityInACsv) {
  setCsvField(4, 2 + 5 * 3 + 2, "-inf");
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().line, 4);
  EXPECT_EQ(status.where().field, "column Head_z");
}

TEST_F(NativeFormatBadInput, TextInACsv) {
  setCsvField(3, 1, "soon");
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().field, "column timestamp");
}

TEST_F(NativeFormatBadInput, NonMonotonicTimestamps) {
  const auto content = lines("sensor.csv");
  const std::string previous = content[1].substr(content[1].find(',') + 1);
  setCsvField(3, 1, previous.substr(0, previous.find(',')));
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().line, 3);
  EXPECT_TRUE(mentions(status, "timestamps must increase")) << status.describe();
}

TEST_F(NativeFormatBadInput, BadStateAndConfidence) {
  setCsvField(2, 5, "3");
  Status status = open();
  EXPECT_EQ(status.where().field, "column HipCenter_state");
  EXPECT_TRUE(mentions(status, "expected 0 (not tracked), 1 (inferred) or 2 (tracked)"));
  // A NUL in a field (a broken file) is shown, not printed raw.
  setCsvField(2, 5, std::string("2\0", 2));
  status = open();
  EXPECT_TRUE(mentions(status, "is '2\\x00'")) << status.describe();
  setCsvField(2, 5, "2");
  setCsvField(2, 6, "1.5");
  status = open();
  EXPECT_EQ(status.where().field, "column HipCenter_conf");
  EXPECT_TRUE(mentions(status, "confidence in [0, 1]"));
}

TEST_F(NativeFormatBadInput, RowsOutOfOrder) {
  setCsvField(3, 0, "2");
  const Status status = open();
  EXPECT_EQ(status.where().field, "column frame");
  EXPECT_TRUE(mentions(status, "expected 1")) << status.describe();
}

TEST_F(NativeFormatBadInput, WrongHeader) {
  auto content = lines("sensor.csv");
  content[0].replace(content[0].find("Head_x"), 6, "Nose_x");
  writeLines("sensor.csv", content);
  const Status status = open();
  EXPECT_EQ(status.where().line, 1);
  EXPECT_TRUE(mentions(status, "is 'Nose_x'; expected 'Head_x'")) << status.describe();
}

TEST_F(NativeFormatBadInput, FrameCountMismatchWithATrack) {
  auto content = lines("sensor.csv");
  content.pop_back();
  writeLines("sensor.csv", content);
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_TRUE(mentions(status, "file holds 2 frames; capture.json declares 3"))
      << status.describe();
}

TEST_F(NativeFormatBadInput, FrameCountMismatchWithTheDepthStream) {
  editJson([](json& j) {
    j["frame_count"] = 2;
    j["markers"] = json::array();  // the last one lay on frame 2
  });
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_TRUE(mentions(status, "beyond the 2 frames")) << status.describe();
}

TEST_F(NativeFormatBadInput, HugeFrameCountIsCheckedAgainstTheDisk) {
  editJson([](json& j) { j["frame_count"] = 1000000000000000LL; });
  Status status = open();
  EXPECT_EQ(status.code(), StatusCode::NotFound);
  EXPECT_TRUE(mentions(status, "the folder holds 3 of them")) << status.describe();

  editJson([](json& j) { j["streams"].erase("depth"); });
  status = open();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().file, file("sensor.csv").string());
  EXPECT_TRUE(mentions(status, "can hold at most")) << status.describe();
}

TEST_F(NativeFormatBadInput, UnknownFormatVersion) {
  editJson([](json& j) { j["version"] = 2; });
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Unsupported);
  EXPECT_EQ(status.where().field, "version");
  EXPECT_TRUE(mentions(status, "this build reads version 1")) << status.describe();
}

TEST_F(NativeFormatBadInput, OtherFormat) {
  editJson([](json& j) { j["format"] = "segue-session"; });
  EXPECT_EQ(open().code(), StatusCode::Unsupported);
}

TEST_F(NativeFormatBadInput, MalformedJson) {
  const auto fixture = test::testDataDir() / "bad" / "malformed_json";
  const Status status = readNativeCapture(fixture).status();
  EXPECT_EQ(status.code(), StatusCode::Malformed);
  EXPECT_EQ(status.where().file, (fixture / "capture.json").string());
  EXPECT_EQ(status.where().line, 6);
  EXPECT_TRUE(mentions(status, "invalid JSON")) << status.describe();
}

TEST_F(NativeFormatBadInput, MissingOrMistypedMembers) {
  editJson([](json& j) { j.erase("fps"); });
  Status status = open();
  EXPECT_EQ(status.where().field, "fps");
  EXPECT_TRUE(mentions(status, "required member \"fps\" is missing"));
  editJson([](json& j) { j["fps"] = "thirty"; });
  status = open();
  EXPECT_TRUE(mentions(status, "expected a number, found string")) << status.describe();
  editJson([](json& j) { j["fps"] = -30.0; });
  EXPECT_TRUE(mentions(open(), "fps must lie in (0, 10000]"));
  // No recording runs at 1e308 frames per second; sizes derived from it would not fit.
  editJson([](json& j) { j["fps"] = 1e308; });
  status = open();
  EXPECT_EQ(status.where().field, "fps");
  EXPECT_TRUE(mentions(status, "fps must lie in (0, 10000]")) << status.describe();
}

TEST_F(NativeFormatBadInput, UnknownRoleAndJointSet) {
  editJson([](json& j) { j["streams"]["tracks"][0]["role"] = "guess"; });
  Status status = open();
  EXPECT_EQ(status.where().field, "streams.tracks[0].role");
  editJson([](json& j) {
    j["streams"]["tracks"][0]["role"] = "sensor";
    j["joint_set"] = "kinect_v9";
  });
  status = open();
  EXPECT_EQ(status.where().field, "joint_set");
  EXPECT_TRUE(mentions(status, "unknown joint set 'kinect_v9'"));
}

TEST_F(NativeFormatBadInput, BadInlineJointSet) {
  editJson([](json& j) {
    j["joint_set"] = {
        {"name", "loop"},
        {"joints", json::array({{{"name", "A"}, {"parent", -1}}, {{"name", "B"}, {"parent", 1}}})}};
  });
  const Status status = open();
  EXPECT_EQ(status.where().field, "joint_set.joints[1].parent");
}

TEST_F(NativeFormatBadInput, PathsMustStayInsideTheFolder) {
  editJson([](json& j) { j["streams"]["tracks"][0]["file"] = "../sensor.csv"; });
  Status status = open();
  EXPECT_EQ(status.where().field, "streams.tracks[0].file");
  editJson([](json& j) {
    j["streams"]["tracks"][0]["file"] = "sensor.csv";
    j["streams"]["depth"]["folder"] = "/etc";
  });
  status = open();
  EXPECT_EQ(status.where().field, "streams.depth.folder");
}

TEST_F(NativeFormatBadInput, BadFramePattern) {
  editJson([](json& j) { j["streams"]["depth"]["pattern"] = "%s.png"; });
  const Status status = open();
  EXPECT_EQ(status.code(), StatusCode::Unsupported);
  EXPECT_EQ(status.where().field, "streams.depth.pattern");
}

TEST_F(NativeFormatBadInput, MarkerOutsideTheCapture) {
  editJson([](json& j) { j["markers"].push_back({{"frame", 3}, {"label", "late"}}); });
  EXPECT_EQ(open().where().field, "markers[2].frame");
  editJson([](json& j) {
    j["markers"] = json::array();
    j["segments"] = json::array({{{"first", 2}, {"last", 1}, {"label", "backwards"}}});
  });
  EXPECT_TRUE(mentions(open(), "segment ends"));
}

}  // namespace
}  // namespace segue
