#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <tuple>
#include <vector>

#include "MsrAction3dReader.h"
#include "TestPaths.h"

namespace segue::plugins {
namespace {

// The 20 takes of ../shared/data/msraction3d: subject 1, take 1 of every action.
std::vector<std::filesystem::path> realTakes() {
  std::vector<std::filesystem::path> files;
  for (int action = 1; action <= 20; ++action) {
    char name[40];
    std::snprintf(name, sizeof name, "a%02d_s01_e01_skeleton3D.txt", action);
    files.push_back(test::sharedDataDir() / "msraction3d" / name);
  }
  return files;
}

std::int64_t lineCount(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// Standard deviation over mean of each bone's length over the take, in joint-set bone order.
std::vector<double> relativeBoneSpread(const std::vector<std::vector<Eigen::Vector3f>>& frames,
                                       const std::vector<std::pair<int, int>>& bones) {
  std::vector<double> spread;
  for (const auto& [child, parent] : bones) {
    double sum = 0.0, squares = 0.0;
    for (const auto& joints : frames) {
      const double length =
          (joints[static_cast<std::size_t>(child)] - joints[static_cast<std::size_t>(parent)])
              .norm();
      sum += length;
      squares += length * length;
    }
    const double n = static_cast<double>(frames.size());
    const double mean = sum / n;
    spread.push_back(std::sqrt(std::max(0.0, squares / n - mean * mean)) / mean);
  }
  return spread;
}

std::vector<std::vector<Eigen::Vector3f>> framesOf(const SkeletonTrack& track) {
  std::vector<std::vector<Eigen::Vector3f>> frames;
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    frames.emplace_back(track.positions(f).begin(), track.positions(f).end());
  }
  return frames;
}

// The file's joints taken in the order they are stored, 20 a frame, as they stand.
std::vector<std::vector<Eigen::Vector3f>> rawFrames(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<Eigen::Vector3f>> frames;
  double x = 0, y = 0, z = 0, c = 0;
  while (in >> x >> y >> z >> c) {
    if (frames.empty() || frames.back().size() == 20) frames.emplace_back();
    frames.back().emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  }
  return frames;
}

TEST(MsrAction3d, EveryRealTakeOpensWithOneFramePerTwentyLines) {
  SEGUE_REQUIRE_SHARED_DATA("msraction3d/a01_s01_e01_skeleton3D.txt", first);
  for (const auto& file : realTakes()) {
    SCOPED_TRACE(file.string());
    auto capture = readMsrAction3d(file);
    ASSERT_TRUE(capture) << capture.status().describe();
    EXPECT_EQ(capture->name(), file.filename().string().substr(0, 11));  // "a01_s01_e01"
    ASSERT_EQ(capture->tracks().size(), 1U);
    const SkeletonTrack& track = capture->tracks()[0];
    EXPECT_EQ(track.jointSet().name(), "kinect_v1");
    EXPECT_EQ(track.role(), TrackRole::Sensor);
    EXPECT_EQ(track.frameCount() * 20, lineCount(file));
    EXPECT_DOUBLE_EQ(capture->fps(), 15.0);
    EXPECT_DOUBLE_EQ(track.timestamp(track.frameCount() - 1),
                     static_cast<double>(track.frameCount() - 1) / 15.0);
  }
  // a01: 1080 lines. Its first lines, in the file's order: ShoulderLeft (-0.371736, 0.371031,
  // 2.674849, c 1), ShoulderCenter (-0.190055, 0.408653, 2.581967, c 0), HipRight (-0.054810,
  // -0.017008, 2.629821, c 0.971154), Head (-0.182593, 0.659618, 2.547210, c 1).
  auto capture = readMsrAction3d(first);
  ASSERT_TRUE(capture);
  const SkeletonTrack& track = capture->tracks()[0];
  EXPECT_EQ(track.frameCount(), 54);
  const JointSet& set = track.jointSet();
  const auto sample = [&](const char* joint) {
    const int j = *set.indexOf(joint);
    return std::tuple{track.position(0, j), track.states(0)[static_cast<std::size_t>(j)],
                      track.confidences(0)[static_cast<std::size_t>(j)]};
  };
  const auto [shoulder, shoulderState, shoulderConfidence] = sample("ShoulderLeft");
  EXPECT_FLOAT_EQ(shoulder.x(), 0.371736F);
  EXPECT_FLOAT_EQ(shoulder.y(), -0.371031F);
  EXPECT_FLOAT_EQ(shoulder.z(), 2.674849F);
  EXPECT_EQ(shoulderState, TrackingState::Tracked);
  EXPECT_FLOAT_EQ(shoulderConfidence, 1.0F);
  const auto [centre, centreState, centreConfidence] = sample("ShoulderCenter");
  EXPECT_FLOAT_EQ(centre.y(), -0.408653F);
  EXPECT_EQ(centreState, TrackingState::Inferred);
  EXPECT_FLOAT_EQ(centreConfidence, 0.0F);
  const auto [hip, hipState, hipConfidence] = sample("HipRight");
  EXPECT_FLOAT_EQ(hip.x(), 0.054810F);
  EXPECT_EQ(hipState, TrackingState::Tracked);
  EXPECT_FLOAT_EQ(hipConfidence, 0.971154F);
  const auto [head, headState, headConfidence] = sample("Head");
  EXPECT_FLOAT_EQ(head.y(), -0.659618F);
  EXPECT_EQ(headState, TrackingState::Tracked);
}

// The joint order and the axes, checked on the data. Measured over the 20 takes: every bone's
// relative spread of length at most 14.9% (HipCenter-Spine of a19, a golf swing, and a20: the
// torso bends), every other bone at most 9.4%, per take the median bone 1.5% at most (most
// bones are exactly constant); read in the Kinect SDK's order instead, every take has a bone
// whose length varies by 27% or more. The head is above the hip centre by 0.106 m or more in
// every frame, the left shoulder on the image's right in 851 of 854 frames (three turned frames
// of a20), z between 1.48 and 3.20 m, the median standing height (head to lower foot) per take
// 1.51 to 1.71 m: metres, not millimetres or screen units.
TEST(MsrAction3d, RealTakesHaveSteadyBonesAndAnUprightPersonFacingTheCamera) {
  SEGUE_REQUIRE_SHARED_DATA("msraction3d/a01_s01_e01_skeleton3D.txt", first);
  const JointSet& set = JointSet::kinectV1();
  const auto bones = set.bones();
  const int head = *set.indexOf("Head");
  const int hipCentre = *set.indexOf("HipCenter");
  const int spine = *set.indexOf("Spine");
  const int leftShoulder = *set.indexOf("ShoulderLeft");
  const int rightShoulder = *set.indexOf("ShoulderRight");
  const int leftFoot = *set.indexOf("FootLeft");
  const int rightFoot = *set.indexOf("FootRight");
  double worst = 0.0;
  std::int64_t frames = 0, leftOnTheRight = 0;
  for (const auto& file : realTakes()) {
    SCOPED_TRACE(file.string());
    auto capture = readMsrAction3d(file);
    ASSERT_TRUE(capture) << capture.status().describe();
    const SkeletonTrack& track = capture->tracks()[0];

    const auto spread = relativeBoneSpread(framesOf(track), bones);
    for (std::size_t b = 0; b < bones.size(); ++b) {
      const bool torso = bones[b] == std::pair{spine, hipCentre};
      EXPECT_LT(spread[b], torso ? 0.16 : 0.10)
          << set.joint(bones[b].first).name << "-" << set.joint(bones[b].second).name;
      worst = std::max(worst, spread[b]);
    }
    EXPECT_LT(median(spread), 0.02);
    // The control: the Kinect SDK's order (kinectV1()'s own) on the file's joints as stored.
    const auto sdkSpread = relativeBoneSpread(rawFrames(file), bones);
    EXPECT_GT(*std::max_element(sdkSpread.begin(), sdkSpread.end()), 0.25);

    std::vector<double> heights;
    for (std::int64_t f = 0; f < track.frameCount(); ++f) {
      // Optical frame: +y down, so the head has the smaller y; facing the sensor, the left
      // shoulder is at the larger x.
      EXPECT_LT(track.position(f, head).y(), track.position(f, hipCentre).y() - 0.1F) << f;
      if (track.position(f, leftShoulder).x() > track.position(f, rightShoulder).x()) {
        ++leftOnTheRight;
      }
      for (const Eigen::Vector3f& p : track.positions(f)) {
        EXPECT_GT(p.z(), 1.0F) << f;
        EXPECT_LT(p.z(), 4.0F) << f;
      }
      const float lowerFoot =
          std::max(track.position(f, leftFoot).y(), track.position(f, rightFoot).y());
      heights.push_back(static_cast<double>(lowerFoot - track.position(f, head).y()));
      ++frames;
    }
    EXPECT_GT(median(heights), 1.4);
    EXPECT_LT(median(heights), 1.9);
  }
  EXPECT_EQ(frames, 854);
  EXPECT_GE(leftOnTheRight, frames - 5);
  std::cout << "MSR Action3D: largest relative bone-length spread " << worst * 100.0 << "%, left "
            << "shoulder on the image's right in " << leftOnTheRight << " of " << frames
            << " frames\n";
}

// A frame of known Kinect-space points lands where the optical frame puts them, by name.
TEST(MsrAction3d, SyntheticTakeRoundTripsThroughTheAxisConversion) {
  const std::vector<std::string> fileOrder = {
      "ShoulderLeft", "ShoulderRight", "ShoulderCenter", "Spine",      "HipLeft",
      "HipRight",     "HipCenter",     "ElbowLeft",      "ElbowRight", "WristLeft",
      "WristRight",   "HandLeft",      "HandRight",      "KneeLeft",   "KneeRight",
      "AnkleLeft",    "AnkleRight",    "FootLeft",       "FootRight",  "Head"};
  test::ScratchDir scratch("msr-action3d");
  const auto file = scratch / "a07_s02_e03_skeleton3D.txt";
  {
    std::ofstream out(file, std::ios::binary);
    for (int f = 0; f < 2; ++f) {
      for (int i = 0; i < 20; ++i) {
        // Frame 1's Spine is (0, 0, 0): not seen. Frame 0's Head has c = 0.25, its Spine c = 0.
        const bool unseen = f == 1 && i == 3;
        out << (unseen ? 0.0 : 0.01 * i + f) << " " << (unseen ? 0.0 : 0.5 - 0.02 * i) << " "
            << (unseen ? 0.0 : 2.0 + 0.001 * i) << " "
            << (i == 19 && f == 0 ? "0.25"
                : i == 3          ? "0"
                                  : "1")
            << "\r\n";
      }
    }
    out << "\n\n";  // trailing blank lines are not joints
  }
  EXPECT_EQ(msrAction3dSequenceName(file), "a07_s02_e03");
  auto capture = readMsrAction3d(file);
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_EQ(capture->name(), "a07_s02_e03");
  const SkeletonTrack& track = capture->tracks()[0];
  ASSERT_EQ(track.frameCount(), 2);
  EXPECT_DOUBLE_EQ(track.timestamp(1), 1.0 / 15.0);
  for (int f = 0; f < 2; ++f) {
    for (int i = 0; i < 20; ++i) {
      SCOPED_TRACE(fileOrder[static_cast<std::size_t>(i)] + " frame " + std::to_string(f));
      const int j = *track.jointSet().indexOf(fileOrder[static_cast<std::size_t>(i)]);
      if (f == 1 && i == 3) {
        EXPECT_EQ(track.states(f)[static_cast<std::size_t>(j)], TrackingState::NotTracked);
        EXPECT_FLOAT_EQ(track.confidences(f)[static_cast<std::size_t>(j)], 0.0F);
        continue;
      }
      // Kinect (x, y, z) -> optical (-x, -y, z).
      const Eigen::Vector3f expected(static_cast<float>(-(0.01 * i + f)),
                                     static_cast<float>(-(0.5 - 0.02 * i)),
                                     static_cast<float>(2.0 + 0.001 * i));
      EXPECT_TRUE(track.position(f, j).isApprox(expected, 1e-6F))
          << track.position(f, j).transpose() << " vs " << expected.transpose();
      const TrackingState state = track.states(f)[static_cast<std::size_t>(j)];
      EXPECT_EQ(state, i == 3 ? TrackingState::Inferred : TrackingState::Tracked);
    }
  }
  const int head = *track.jointSet().indexOf("Head");
  EXPECT_FLOAT_EQ(track.confidences(0)[static_cast<std::size_t>(head)], 0.25F);
  EXPECT_EQ(track.states(0)[static_cast<std::size_t>(head)], TrackingState::Tracked);

  // Without Inferred, c = 0 joints are Tracked and keep their confidence; absent ones stay out.
  auto allTracked = readMsrAction3d(file, MsrAction3dOptions{.zeroConfidenceInferred = false});
  ASSERT_TRUE(allTracked) << allTracked.status().describe();
  const int spine = *track.jointSet().indexOf("Spine");
  const SkeletonTrack& tracked = allTracked->tracks()[0];
  EXPECT_EQ(tracked.states(0)[static_cast<std::size_t>(spine)], TrackingState::Tracked);
  EXPECT_FLOAT_EQ(tracked.confidences(0)[static_cast<std::size_t>(spine)], 0.0F);
  EXPECT_EQ(tracked.states(1)[static_cast<std::size_t>(spine)], TrackingState::NotTracked);

  auto faster = readMsrAction3d(file, MsrAction3dOptions{.fps = 30.0});
  ASSERT_TRUE(faster);
  EXPECT_DOUBLE_EQ(faster->fps(), 30.0);
  EXPECT_DOUBLE_EQ(faster->tracks()[0].timestamp(1), 1.0 / 30.0);
  auto noRate = readMsrAction3d(file, MsrAction3dOptions{.fps = 0.0});
  ASSERT_FALSE(noRate);
  EXPECT_EQ(noRate.status().code(), StatusCode::InvalidArgument);
  EXPECT_EQ(noRate.status().message(), "fps must be a positive number, found 0.000000");
}

TEST(MsrAction3d, FileNamesOfTheDataSetOnly) {
  EXPECT_EQ(msrAction3dSequenceName("/data/a01_s01_e01_skeleton3D.txt"), "a01_s01_e01");
  EXPECT_TRUE(hasMsrAction3dName("A01_S01_E01_SKELETON3D.TXT"));
  EXPECT_FALSE(hasMsrAction3dName("a01_s01_e01_skeleton.txt"));  // screen coordinates
  EXPECT_FALSE(hasMsrAction3dName("joints_s01_e01.txt"));
  EXPECT_FALSE(hasMsrAction3dName("_skeleton3D.txt"));
  EXPECT_FALSE(hasMsrAction3dName("a01_skeleton3D.txt.bak"));
}

// Each way a file goes wrong: the file, the line (and frame and joint) and the problem.
TEST(MsrAction3d, BadFilesAreDiagnosedWithTheirLine) {
  test::ScratchDir scratch("msr-action3d-bad");
  const auto file = scratch / "a01_s01_e01_skeleton3D.txt";
  const auto withLine = [&](int line, const std::string& text) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    for (int i = 1; i <= 40; ++i)
      out << (i == line ? text : "0.1 0.2 2.5 1") << "\n";
  };
  const auto read = [&] { return readMsrAction3d(file).status(); };

  withLine(7, "0.1 abc 2.5 1");
  Status word = read();
  EXPECT_EQ(word.code(), StatusCode::Malformed);
  EXPECT_EQ(word.message(), "expected a finite number, found 'abc'");
  EXPECT_EQ(word.where().file, file.string());
  EXPECT_EQ(word.where().line, 7);
  EXPECT_EQ(word.where().frame, 0);
  EXPECT_EQ(word.where().field, "joint HipCenter");  // the 7th joint of a frame
  EXPECT_EQ(word.describe(), file.string() +
                                 ", line 7, frame 0, joint HipCenter: malformed: expected a finite "
                                 "number, found 'abc'");

  withLine(23, "nan 0.2 2.5 1");
  Status notANumber = read();
  EXPECT_EQ(notANumber.message(), "expected a finite number, found 'nan'");
  EXPECT_EQ(notANumber.where().line, 23);
  EXPECT_EQ(notANumber.where().frame, 1);
  EXPECT_EQ(notANumber.where().field, "joint ShoulderCenter");  // line 3 of frame 1
  withLine(2, "0.1 0.2 1e999 1");
  EXPECT_EQ(read().message(), "expected a finite number, found '1e999'");
  withLine(3, "0.1 0.2 inf 1");
  EXPECT_EQ(read().message(), "expected a finite number, found 'inf'");

  withLine(3, "0.1 0.2 2.5");
  Status three = read();
  EXPECT_EQ(three.message(), "expected 4 numbers (x y z confidence), found 3");
  EXPECT_EQ(three.where().line, 3);
  withLine(40, "0.1 0.2 2.5 1 7");
  Status five = read();
  EXPECT_EQ(five.message(), "expected 4 numbers (x y z confidence), found 5");
  EXPECT_EQ(five.where().line, 40);
  EXPECT_EQ(five.where().field, "joint Head");

  withLine(5, "0.1 0.2 2.5 2");
  Status confidence = read();
  EXPECT_EQ(confidence.message(), "confidence must lie in [0, 1], found 2");
  EXPECT_EQ(confidence.where().line, 5);

  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    for (int i = 0; i < 45; ++i)
      out << "0.1 0.2 2.5 1\n";
  }
  Status truncated = read();
  EXPECT_EQ(truncated.code(), StatusCode::Truncated);
  EXPECT_EQ(truncated.message(), "45 lines, not a whole number of 20-joint frames");
  EXPECT_EQ(truncated.where().line, 45);
  EXPECT_EQ(truncated.where().frame, 2);
  EXPECT_NE(truncated.describe().find("truncated: 45 lines, not a whole number of 20-joint frames"),
            std::string::npos)
      << truncated.describe();

  { std::ofstream(file, std::ios::trunc) << ""; }
  Status empty = read();
  EXPECT_EQ(empty.code(), StatusCode::Malformed);
  EXPECT_EQ(empty.message(), "empty file: no joint lines");
  EXPECT_EQ(empty.where().file, file.string());
  { std::ofstream(file, std::ios::trunc) << "\n \r\n\t\n"; }
  EXPECT_EQ(read().message(), "empty file: no joint lines");

  // A file too big for a skeleton text is refused from its size, before anything is read.
  std::filesystem::resize_file(file, std::uintmax_t{17} << 20U);
  Status huge = read();
  EXPECT_EQ(huge.code(), StatusCode::Unsupported);
  EXPECT_NE(huge.message().find("17825792 bytes"), std::string::npos) << huge.message();

  Status missing = readMsrAction3d(scratch / "a02_s01_e01_skeleton3D.txt").status();
  EXPECT_EQ(missing.code(), StatusCode::NotFound);
}

}  // namespace
}  // namespace segue::plugins
