#include <gtest/gtest.h>

#include <fstream>

#include "ColumnCsvReader.h"
#include "NtuSkeletonReader.h"
#include "TestPaths.h"
#include "UtKinectReader.h"

namespace segue::plugins {
namespace {

int jointIndex(const SkeletonTrack& track, const char* name) {
  return *track.jointSet().indexOf(name);
}

TEST(UtKinect, RealTakeKeepsTrueTimingAndLabels) {
  SEGUE_REQUIRE_SHARED_DATA("utkinect/joints_s01_e01.txt", joints);
  auto capture = readUtKinect(joints);
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_EQ(capture->name(), "s01_e01");
  const SkeletonTrack& track = capture->tracks().at(0);
  // 560 rows, 15 of them repeat the previous frame index: 545 distinct frames, 190..2290.
  ASSERT_EQ(track.frameCount(), 545);
  EXPECT_EQ(track.jointSet().name(), "kinect_v1");
  EXPECT_DOUBLE_EQ(track.timestamp(0), 190.0 / 30.0);
  EXPECT_DOUBLE_EQ(track.timestamp(1), 194.0 / 30.0);  // the repeated 190 was dropped
  EXPECT_DOUBLE_EQ(track.timestamp(544), 2290.0 / 30.0);
  EXPECT_NEAR(capture->fps(), 544.0 / (2100.0 / 30.0), 1e-9);
  EXPECT_NEAR(capture->durationSeconds(), 545.0 / capture->fps(), 1e-9);

  // First row: HipCenter (0.807139, -0.063421, 1.998671) in Kinect space.
  const Eigen::Vector3f hip = track.position(0, 0);
  EXPECT_FLOAT_EQ(hip.x(), -0.807139F);
  EXPECT_FLOAT_EQ(hip.y(), 0.063421F);
  EXPECT_FLOAT_EQ(hip.z(), 1.998671F);

  const int head = jointIndex(track, "Head");
  const int leftShoulder = jointIndex(track, "ShoulderLeft");
  const int rightShoulder = jointIndex(track, "ShoulderRight");
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    // Optical frame: +y is down, so the head has the smaller y; the subject faces the sensor,
    // so their left shoulder is on the image's right (+x).
    EXPECT_LT(track.position(f, head).y(), track.position(f, 0).y()) << "frame " << f;
    EXPECT_GT(track.position(f, leftShoulder).x(), track.position(f, rightShoulder).x())
        << "frame " << f;
  }

  ASSERT_EQ(capture->segments().size(), 10U);
  // walk: 252..390 holds stored frames 21..64; clapHands: 2110..2228 holds 503..530.
  EXPECT_EQ(capture->segments().front(), (FrameSegment{21, 64, "walk"}));
  EXPECT_EQ(capture->segments().back(), (FrameSegment{503, 530, "clapHands"}));
}

TEST(UtKinect, WrongCountsAndOrderAreDiagnosedWithTheLine) {
  test::ScratchDir scratch("utkinect");
  std::string row = "10";
  for (int i = 0; i < 60; ++i)
    row += " 0.5";
  { std::ofstream(scratch / "joints_s01_e01.txt") << row << "\n" << row << " 0.1\n"; }
  auto extra = readUtKinect(scratch / "joints_s01_e01.txt");
  ASSERT_FALSE(extra);
  EXPECT_EQ(extra.status().where().line, 2);
  EXPECT_NE(extra.status().message().find("expected 61 numbers"), std::string::npos);

  std::string earlier = "4" + row.substr(2);
  { std::ofstream(scratch / "joints_s01_e01.txt") << row << "\n" << earlier << "\n"; }
  auto backwards = readUtKinect(scratch / "joints_s01_e01.txt");
  ASSERT_FALSE(backwards);
  EXPECT_NE(backwards.status().message().find("frame order"), std::string::npos);

  { std::ofstream(scratch / "joints_s01_e01.txt") << row << "\n"; }
  { std::ofstream(scratch / "actionLabel.txt") << "s01_e01\nwalk: 20 10\n"; }
  auto badLabel = readUtKinect(scratch / "joints_s01_e01.txt");
  ASSERT_FALSE(badLabel);
  EXPECT_EQ(badLabel.status().where().line, 2);
}

TEST(NtuSkeleton, FixtureWithTwoBodiesBecomesTwoTracks) {
  auto capture = readNtuSkeleton(test::testDataDir() / "ntu" / "two_bodies.skeleton");
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_EQ(capture->frameCount(), 3);
  EXPECT_DOUBLE_EQ(capture->fps(), 30.0);
  ASSERT_EQ(capture->tracks().size(), 2U);
  const SkeletonTrack& first = capture->tracks()[0];
  const SkeletonTrack& second = capture->tracks()[1];
  EXPECT_EQ(first.jointSet().name(), "kinect_v2");
  EXPECT_EQ(first.name(), "body 0");

  // SDK order puts SpineShoulder at 20; kinectV2() has it at 2 (depth-first). The fixture's
  // SpineShoulder is (0, 0.65, 2.5) in Kinect space, its Neck (0, 0.7, 2.5).
  const int spineShoulder = jointIndex(first, "SpineShoulder");
  EXPECT_EQ(spineShoulder, 2);
  EXPECT_FLOAT_EQ(first.position(0, spineShoulder).y(), -0.65F);
  EXPECT_FLOAT_EQ(first.position(0, jointIndex(first, "Neck")).y(), -0.7F);
  // HandLeft at Kinect x = -0.36: the person's left is the image's right.
  const int handLeft = jointIndex(first, "HandLeft");
  EXPECT_FLOAT_EQ(first.position(0, handLeft).x(), 0.36F);
  EXPECT_GT(first.position(0, handLeft).x(), first.position(0, jointIndex(first, "HandRight")).x());
  EXPECT_LT(first.position(0, jointIndex(first, "Head")).y(), first.position(0, 0).y());
  // Frame 1 marks HandLeft inferred.
  EXPECT_EQ(first.states(1)[static_cast<std::size_t>(handLeft)], TrackingState::Inferred);
  EXPECT_EQ(first.states(0)[static_cast<std::size_t>(handLeft)], TrackingState::Tracked);
  EXPECT_FLOAT_EQ(first.position(1, 0).z(), 2.45F);

  // The second body appears in frame 1 only; frame 2 has no bodies at all.
  EXPECT_EQ(second.states(0)[0], TrackingState::NotTracked);
  EXPECT_EQ(second.states(1)[0], TrackingState::Tracked);
  EXPECT_FLOAT_EQ(second.position(1, 0).x(), -0.8F);
  EXPECT_EQ(first.states(2)[0], TrackingState::NotTracked);
  EXPECT_EQ(second.states(2)[0], TrackingState::NotTracked);
}

TEST(ColumnCsv, KinectStyleHeaderWithStatesAndMilliseconds) {
  test::ScratchDir scratch("kinect-csv");
  const auto file = scratch / "take.tsv";
  std::ofstream(file) << "time_ms\tHead_X\tHead_Y\tHead_Z\tHead_State\tSpineBase_X\tSpineBase_Y\t"
                         "SpineBase_Z\tSpineBase_State\n"
                      << "0\t0.1\t0.7\t2\tTracked\t0.1\t0\t2\t2\n"
                      << "40\t0.12\t0.71\t2\tInferred\t\t\t\t\n";
  auto header = readCsvHeader(file);
  ASSERT_TRUE(header);
  auto mapping = kinectHeaderMapping(*header);
  ASSERT_TRUE(mapping) << mapping.status().describe();
  EXPECT_EQ(mapping->jointSet, "kinect_v2");
  auto capture = readColumnCsv(file, *mapping);
  ASSERT_TRUE(capture) << capture.status().describe();
  const SkeletonTrack& track = capture->tracks()[0];
  ASSERT_EQ(track.frameCount(), 2);
  EXPECT_DOUBLE_EQ(track.timestamp(1), 0.04);
  EXPECT_NEAR(capture->fps(), 25.0, 1e-9);
  const int head = jointIndex(track, "Head");
  EXPECT_FLOAT_EQ(track.position(0, head).x(), -0.1F);
  EXPECT_FLOAT_EQ(track.position(0, head).y(), -0.7F);
  EXPECT_EQ(track.states(1)[static_cast<std::size_t>(head)], TrackingState::Inferred);
  EXPECT_EQ(track.states(1)[0], TrackingState::NotTracked);  // empty cells
  EXPECT_EQ(track.states(0)[static_cast<std::size_t>(jointIndex(track, "Neck"))],
            TrackingState::NotTracked);  // not in the table
}

// Spreadsheets start a CSV with a UTF-8 byte order mark: the time column is still the time column
// (it used to be read as "\xEF\xBB\xBFtime", and the take silently got 1/fps timing).
TEST(ColumnCsv, AByteOrderMarkDoesNotHideTheTimeColumn) {
  test::ScratchDir scratch("bom-csv");
  const auto file = scratch / "take.csv";
  std::ofstream(file)
      << "\xEF\xBB\xBFtime,Head_X,Head_Y,Head_Z,SpineBase_X,SpineBase_Y,SpineBase_Z\n"
      << "0,0.1,0.7,2,0.1,0,2\n"
      << "0.05,0.1,0.7,2,0.1,0,2\n";
  auto header = readCsvHeader(file);
  ASSERT_TRUE(header) << header.status().describe();
  EXPECT_EQ(header->front(), "time");
  auto mapping = kinectHeaderMapping(*header);
  ASSERT_TRUE(mapping) << mapping.status().describe();
  auto capture = readColumnCsv(file, *mapping);
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_DOUBLE_EQ(capture->tracks()[0].timestamp(1), 0.05);
  EXPECT_NEAR(capture->fps(), 20.0, 1e-9);
}

// A quoted cell may hold the delimiter; a quote left open or a quote inside a quoted cell is
// refused naming the line and the cell.
TEST(ColumnCsv, QuotedCellsKeepTheirDelimitersAndBadQuotesAreNamed) {
  test::ScratchDir scratch("quoted-csv");
  const auto file = scratch / "take.csv";
  std::ofstream(file) << "\"time\",\"Head_X\",\"Head_Y\",\"Head_Z\",note\n"
                      << "0,0.1,0.7,2,\"arms up, then down\"\n"
                      << "0.04,0.1,0.7,2,plain\n";
  auto header = readCsvHeader(file);
  ASSERT_TRUE(header) << header.status().describe();
  ASSERT_EQ(header->size(), 5U);
  EXPECT_EQ((*header)[1], "Head_X");
  auto mapping = kinectHeaderMapping(*header);
  ASSERT_TRUE(mapping) << mapping.status().describe();
  auto capture = readColumnCsv(file, *mapping);
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_EQ(capture->tracks()[0].frameCount(), 2);
  EXPECT_DOUBLE_EQ(capture->tracks()[0].timestamp(1), 0.04);

  std::ofstream(file, std::ios::app) << "0.08,0.1,0.7,2,\"never closed\n";
  auto open = readColumnCsv(file, *mapping);
  ASSERT_FALSE(open);
  EXPECT_EQ(open.status().message(), "cell 5 opens a quote it never closes");
  EXPECT_EQ(open.status().where().line, 4);

  std::ofstream(file) << "time,Head_X,Head_Y,Head_Z,note\n"
                      << "0,0.1,0.7,2,\"say \"\"hi\"\"\"\n";
  auto escaped = readColumnCsv(file, *mapping);
  ASSERT_FALSE(escaped);
  EXPECT_EQ(escaped.status().message(),
            "cell 5 holds a quote (\"\"): not a number or a column name");
  EXPECT_EQ(escaped.status().where().line, 2);
}

TEST(ColumnCsv, MappingFileNamesArbitraryColumns) {
  test::ScratchDir scratch("column-csv");
  const auto table = scratch / "mocap.csv";
  std::ofstream(table) << "t,hx,hy,hz,px,py,pz\n1000,100,-700,2000,100,0,2000\n"
                          "1033,110,-700,2000,100,0,2000\n";
  std::ofstream(scratch / "mocap.joints")
      << "# columns of mocap.csv\njoint_set kinect_v1\ntime t 0.001\nunits 0.001\n"
         "space optical\njoint Head hx hy hz\njoint HipCenter px py pz\n";
  auto mapping = readColumnMapping(scratch / "mocap.joints");
  ASSERT_TRUE(mapping) << mapping.status().describe();
  auto capture = readColumnCsv(table, *mapping);
  ASSERT_TRUE(capture) << capture.status().describe();
  const SkeletonTrack& track = capture->tracks()[0];
  EXPECT_EQ(track.jointSet().name(), "kinect_v1");
  EXPECT_DOUBLE_EQ(track.timestamp(0), 1.0);
  EXPECT_FLOAT_EQ(track.position(1, jointIndex(track, "Head")).x(), 0.11F);
  EXPECT_FLOAT_EQ(track.position(1, jointIndex(track, "Head")).y(), -0.7F);

  std::ofstream(scratch / "bad.joints") << "joint_set kinect_v1\njoint Nose a b c\n";
  auto bad = readColumnMapping(scratch / "bad.joints");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().message().find("Nose"), std::string::npos);
  std::ofstream(scratch / "missing.joints") << "joint Head hx hy nope\n";
  auto missing = readColumnCsv(table, *readColumnMapping(scratch / "missing.joints"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.status().message().find("no column 'nope'"), std::string::npos);
}

}  // namespace
}  // namespace segue::plugins
