// The MSRC-12 reader on the real recordings in shared/data (skipped when absent) and on small
// broken files written here.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "TestPaths.h"
#include "segue/capture/Msrc12Reader.h"
#include "segue/session/Session.h"

namespace segue {
namespace {

int joint(const char* name) {
  return *JointSet::kinectV1().indexOf(name);
}

// Median over tracked frames of position(a).x - position(b).x.
double medianXDifference(const SkeletonTrack& track, int a, int b) {
  std::vector<double> differences;
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    if (track.states(f)[0] != TrackingState::Tracked) continue;
    differences.push_back(track.position(f, a).x() - track.position(f, b).x());
  }
  std::nth_element(differences.begin(), differences.begin() + differences.size() / 2,
                   differences.end());
  return differences[differences.size() / 2];
}

struct Recording {
  const char* name;
  std::int64_t frames;
  std::int64_t firstTag;
  std::int64_t lastTag;
  const char* gesture;
  double duration;  // last t minus first t of the csv, seconds
};

class Msrc12Recording : public ::testing::TestWithParam<Recording> {};

TEST_P(Msrc12Recording, ReadsFramesTagsAndConvertsToTheCameraFrame) {
  const Recording recording = GetParam();
  SEGUE_REQUIRE_SHARED_DATA(std::string("msrc12/") + recording.name + ".csv", csv);
  ASSERT_TRUE(isMsrc12Csv(csv));
  Result<Capture> capture = readMsrc12(csv);
  ASSERT_TRUE(capture.isOk()) << capture.status().describe();
  EXPECT_EQ(capture->name(), recording.name);
  ASSERT_EQ(capture->tracks().size(), 1U);
  const SkeletonTrack& track = capture->tracks()[0];
  EXPECT_EQ(track.frameCount(), recording.frames);
  EXPECT_EQ(track.jointSet().name(), "kinect_v1");
  EXPECT_EQ(track.role(), TrackRole::Sensor);
  // The median step is about 33.1 ms (30.2 Hz); dropped frames make the recording longer than
  // frames / fps. Time starts at 0.
  EXPECT_NEAR(capture->fps(), 30.2, 0.1);
  EXPECT_DOUBLE_EQ(track.timestamp(0), 0.0);
  EXPECT_NEAR(track.timestamp(track.frameCount() - 1), recording.duration, 1e-9);

  // The first 20 frames have no skeleton (w = 0); all later ones do.
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    const TrackingState expected = f < 20 ? TrackingState::NotTracked : TrackingState::Tracked;
    for (const TrackingState state : track.states(f))
      ASSERT_EQ(state, expected) << "frame " << f;
  }
  // +y is down: the head is above (smaller y than) the hip centre in every frame; the person
  // stands 2.7 - 3.1 m in front of the sensor.
  for (std::int64_t f = 20; f < track.frameCount(); ++f) {
    ASSERT_LT(track.position(f, joint("Head")).y(), track.position(f, joint("HipCenter")).y() - 0.4)
        << "frame " << f;
    ASSERT_GT(track.position(f, joint("HipCenter")).z(), 2.7F);
    ASSERT_LT(track.position(f, joint("HipCenter")).z(), 3.1F);
  }
  // The person faces the sensor, so their left side is on the image's right (+x): left joints
  // have larger x than right ones (shoulders by ~30 cm, hips by ~15 cm).
  EXPECT_GT(medianXDifference(track, joint("ShoulderLeft"), joint("ShoulderRight")), 0.25);
  EXPECT_GT(medianXDifference(track, joint("HipLeft"), joint("HipRight")), 0.1);
  EXPECT_GT(medianXDifference(track, joint("HandLeft"), joint("HandRight")), 0.2);

  // Ten tags, one per repetition, at the csv frame closest to each converted tick.
  const std::vector<FrameMarker>& markers = capture->markers();
  ASSERT_EQ(markers.size(), 10U);
  EXPECT_EQ(markers.front().frame, recording.firstTag);
  EXPECT_EQ(markers.back().frame, recording.lastTag);
  for (std::size_t i = 0; i < markers.size(); ++i) {
    EXPECT_EQ(markers[i].label, recording.gesture);
    if (i > 0) {
      EXPECT_GT(markers[i].frame, markers[i - 1].frame);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RealData, Msrc12Recording,
                         ::testing::Values(Recording{"P2_2_1_p05", 652, 165, 579, "G1", 22.753527},
                                           Recording{"P3_1_12_p01", 606, 80, 528, "G12", 21.41093}),
                         [](const auto& test) { return std::string(test.param.name); });

// openCapture reads MSRC-12 itself: no plugin is loaded in this test.
TEST(Msrc12Reader, OpenCaptureDispatchesEightyOneColumnCsvFiles) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12/P3_1_12_p01.csv", csv);
  Result<Capture> capture = openCapture(csv);
  ASSERT_TRUE(capture.isOk()) << capture.status().describe();
  EXPECT_EQ(capture->tracks().at(0).frameCount(), 606);
  EXPECT_EQ(capture->markers().size(), 10U);
  EXPECT_EQ(capture->sourcePath(), csv);
}

TEST(Msrc12Tick, ConvertsWithTheDatasetsIntegerRounding) {
  EXPECT_EQ(msrc12TickToMicroseconds(0), 0);
  EXPECT_EQ(msrc12TickToMicroseconds(49875), 1000);
  // 1000 / 49875 = 0.02005: 24 ticks -> 0.48 us rounds down, 25 -> 0.501 us rounds up.
  EXPECT_EQ(msrc12TickToMicroseconds(24), 0);
  EXPECT_EQ(msrc12TickToMicroseconds(25), 1);
  EXPECT_EQ(msrc12TickToMicroseconds(782192016878), 15683047957);
}

// A small recording: `frames` lines of 81 numbers, 33 ms apart, every joint at (j, 1, 2) in
// Kinect space, w = 1.
std::string syntheticCsv(int frames) {
  std::ostringstream text;
  for (int f = 0; f < frames; ++f) {
    text << 1000000 + 33000 * f;
    for (int j = 0; j < 20; ++j)
      text << " " << 0.01 * j << " 1.000000 2.000000 1.000000";
    text << "\r\n";
  }
  return text.str();
}

void writeFile(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

std::string replaceLine(const std::string& text, int lineIndex, const std::string& line) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string current;
  for (int i = 0; std::getline(in, current); ++i)
    out << (i == lineIndex ? line : current) << "\n";
  return out.str();
}

TEST(Msrc12Reader, SmallValidFileWithTags) {
  test::ScratchDir scratch("msrc");
  writeFile(scratch / "g.csv", syntheticCsv(5));
  // Tick 53,366,250 is 1,070,000 us; the frames are at 1,000,000 + 33,000 f us.
  writeFile(scratch / "g.tagstream", "XQPCTick;Tag\n53366250;G3 Duck\n");
  Result<Capture> capture = readMsrc12(scratch / "g.csv");
  ASSERT_TRUE(capture.isOk()) << capture.status().describe();
  const SkeletonTrack& track = capture->tracks()[0];
  ASSERT_EQ(track.frameCount(), 5);
  EXPECT_NEAR(capture->fps(), 1e6 / 33000.0, 1e-9);
  EXPECT_NEAR(track.timestamp(3), 0.099, 1e-12);
  // Kinect (0.05, 1, 2) -> camera (-0.05, -1, 2).
  EXPECT_FLOAT_EQ(track.position(1, 5).x(), -0.05F);
  EXPECT_FLOAT_EQ(track.position(1, 5).y(), -1.0F);
  EXPECT_FLOAT_EQ(track.position(1, 5).z(), 2.0F);
  ASSERT_EQ(capture->markers().size(), 1U);
  EXPECT_EQ(capture->markers()[0], (FrameMarker{2, "G3"}));  // 1,070,000 us: nearest 1,066,000
}

// One csv line: time, then `fields` (80 numbers make a valid frame).
std::string frameLine(const std::string& time, const std::string& field, int count = 80) {
  std::string line = time;
  for (int i = 0; i < count; ++i)
    line += " " + field;
  return line;
}

TEST(Msrc12Reader, BadInputNamesTheFileAndLine) {
  test::ScratchDir scratch("msrc-bad");
  const std::string good = syntheticCsv(4);
  struct Case {
    std::string name;
    std::string text;
    std::string expected;  // part of the message
    int line;
  };
  const std::vector<Case> cases = {
      {"count.csv", replaceLine(good, 2, frameLine("1066000", "1", 79)), "found 80", 3},
      {"long.csv", replaceLine(good, 2, frameLine("1066000", "1", 81)), "found 82", 3},
      {"nan.csv", replaceLine(good, 1, frameLine("1033000", "nan")), "not a finite number", 2},
      {"inf.csv", replaceLine(good, 1, frameLine("1033000", "inf")), "not a finite number", 2},
      {"word.csv", replaceLine(good, 1, frameLine("1033000", "0.5x")), "'0.5x' is not", 2},
      {"backwards.csv", replaceLine(good, 3, frameLine("1066000", "1")),
       "is not after the previous frame", 4},
      {"time.csv", replaceLine(good, 0, frameLine("t0", "1")),
       "not an integer number of microseconds", 1},
  };
  for (const Case& c : cases) {
    writeFile(scratch / c.name, c.text);
    Result<Capture> capture = readMsrc12(scratch / c.name);
    ASSERT_FALSE(capture.isOk()) << c.name;
    EXPECT_EQ(capture.status().code(), StatusCode::Malformed) << c.name;
    EXPECT_NE(capture.status().message().find(c.expected), std::string::npos)
        << c.name << ": " << capture.status().describe();
    EXPECT_EQ(capture.status().where().line, c.line) << c.name;
    EXPECT_NE(capture.status().where().file.find(c.name), std::string::npos);
  }
  // The column and joint of a bad number are named: column 2 is the HipCenter x.
  const Result<Capture> word = readMsrc12(scratch / "word.csv");
  EXPECT_NE(word.status().describe().find("column 2 (HipCenter)"), std::string::npos)
      << word.status().describe();

  const Result<Capture> missing = readMsrc12(scratch / "absent.csv");
  EXPECT_EQ(missing.status().code(), StatusCode::NotFound);
  EXPECT_NE(missing.status().describe().find("absent.csv"), std::string::npos);
  EXPECT_FALSE(isMsrc12Csv(scratch / "absent.csv"));

  writeFile(scratch / "one.csv", syntheticCsv(1));
  EXPECT_EQ(readMsrc12(scratch / "one.csv").status().code(), StatusCode::Truncated);

  // A broken tag file fails the whole read.
  writeFile(scratch / "tags.csv", good);
  writeFile(scratch / "tags.tagstream", "XQPCTick;Tag\nsoon;G1\n");
  Result<Capture> badTags = readMsrc12(scratch / "tags.csv");
  ASSERT_FALSE(badTags.isOk());
  EXPECT_EQ(badTags.status().where().line, 2);
  EXPECT_NE(badTags.status().where().file.find("tags.tagstream"), std::string::npos);
  writeFile(scratch / "tags.tagstream", "Tick,Tag\n");
  EXPECT_EQ(readMsrc12(scratch / "tags.csv").status().code(), StatusCode::Malformed);
  writeFile(scratch / "tags.tagstream", "XQPCTick;Tag\n999999999999;G1\n");  // hours later
  EXPECT_NE(readMsrc12(scratch / "tags.csv").status().message().find("outside the recording"),
            std::string::npos);
}

TEST(Msrc12Reader, RecognisesOnlyCsvFilesOfEightyOneNumbers) {
  test::ScratchDir scratch("msrc-detect");
  writeFile(scratch / "g.csv", syntheticCsv(3));
  writeFile(scratch / "g.txt", syntheticCsv(3));
  writeFile(scratch / "other.csv", "frame,x,y,z\n1,2,3,4\n");
  EXPECT_TRUE(isMsrc12Csv(scratch / "g.csv"));
  EXPECT_FALSE(isMsrc12Csv(scratch / "g.txt"));
  EXPECT_FALSE(isMsrc12Csv(scratch / "other.csv"));
  EXPECT_FALSE(isMsrc12Csv(scratch.path()));
}

}  // namespace
}  // namespace segue
