#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "TestPaths.h"
#include "segue/capture/DepthFrame.h"
#include "segue/capture/NativeFormat.h"
#include "segue/plugin/PluginRegistry.h"

namespace segue {
namespace {

// Every plugin of the tree loads from the build tree's plugin folder, with no failures.
TEST(InstalledPlugins, EveryPluginLoads) {
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  for (const auto& failure : registry.failures()) {
    ADD_FAILURE() << failure.library << ": " << failure.reason;
  }
  std::vector<std::string> names;
  for (const auto& plugin : registry.plugins())
    names.push_back(plugin.name);
  for (const char* expected : {"kinect_skeletons", "depth_images", "point_clouds", "bvh", "c3d",
                               "gltf", "numpy", "openni2"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const char* importer :
       {"utkinect", "msr_action3d", "ntu_skeleton", "kinect_csv", "column_csv", "raw_depth",
        "png_depth", "point_cloud", "bvh", "c3d", "oni", "openni2_live"}) {
    EXPECT_NE(registry.importer(importer), nullptr) << importer;
  }
  for (const char* exporter : {"bvh_writer", "npz", "gltf"})
    EXPECT_NE(registry.exporter(exporter), nullptr) << exporter;
}

// Opening a skeleton CSV loads the plugins up to the one that reads it, never the point-cloud
// and OpenNI2 plugins with their PCL, VTK and OpenNI2 libraries (most of a command's start-up).
TEST(InstalledPlugins, ASkeletonFileLoadsOnlyThePluginsBeforeItsImporter) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12_dev/P1_1_10_p06.csv", msrc12);
  test::ScratchDir scratch("lazy_plugins");
  const std::filesystem::path csv = scratch / "take.csv";
  std::ofstream(csv) << "time,Head_X,Head_Y,Head_Z\n0,0,0,2\n";
  PluginRegistry registry;
  registry.discoverFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  const std::size_t found = registry.pendingLibraries();
  ASSERT_GE(found, 5U);
  const CaptureImporter* importer = registry.importerFor(csv);
  ASSERT_NE(importer, nullptr);
  EXPECT_EQ(importer->name(), "kinect_csv");
  // segue_numpy.so, segue_openni2.so and segue_point_clouds.so sort after
  // segue_kinect_skeletons.so.
  EXPECT_EQ(registry.pendingLibraries(), 3U);
  ASSERT_NE(registry.importerFor(msrc12), nullptr);
  EXPECT_EQ(registry.pendingLibraries(), 3U);
  EXPECT_EQ(registry.plugins().size(), found);  // listing loads the rest
}

TEST(InstalledPlugins, EachRealCaptureIsClaimedByItsImporter) {
  SEGUE_REQUIRE_SHARED_DATA("utkinect/joints_s01_e01.txt", utkinect);
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  const CaptureImporter* importer = registry.importerFor(utkinect);
  ASSERT_NE(importer, nullptr);
  EXPECT_EQ(importer->name(), "utkinect");
  auto capture = registry.open(utkinect);
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_EQ(capture->frameCount(), 545);
  EXPECT_EQ(registry.importerFor(test::testDataDir() / "ntu" / "two_bodies.skeleton")->name(),
            "ntu_skeleton");
  const std::vector<std::pair<const char*, const char*>> claims = {
      {"skeltrack_depth", "raw_depth"},
      {"pcl_cloud/five_people.pcd", "point_cloud"},
      {"cmu_bvh/01_01.bvh", "bvh"},
  };
  for (const auto& [relative, expected] : claims) {
    const CaptureImporter* claimer = registry.importerFor(test::sharedDataDir() / relative);
    ASSERT_NE(claimer, nullptr) << relative;
    EXPECT_EQ(claimer->name(), expected) << relative;
  }
  EXPECT_EQ(registry.importerFor("openni2://Dummy")->name(), "openni2_live");
  // Opening through the registry (as openCapture does) gives the importers' results.
  auto bvh = registry.open(test::sharedDataDir() / "cmu_bvh" / "01_01.bvh");
  ASSERT_TRUE(bvh) << bvh.status().describe();
  EXPECT_EQ(bvh->frameCount(), 2752);
  PluginOptions skeltrack;
  skeltrack.set("fx", "580");
  skeltrack.set("fy", "580");
  skeltrack.set("cx", "320");
  skeltrack.set("cy", "240");
  auto depth = registry.open(test::sharedDataDir() / "skeltrack_depth", skeltrack);
  ASSERT_TRUE(depth) << depth.status().describe();
  EXPECT_EQ(depth->frameCount(), 12);
  EXPECT_DOUBLE_EQ(depth->intrinsics()->fx, 580.0);
  auto cloud = registry.open(test::sharedDataDir() / "pcl_cloud" / "five_people.pcd");
  ASSERT_TRUE(cloud) << cloud.status().describe();
  auto frame = cloud->depthFrame(0);
  ASSERT_TRUE(frame);
  EXPECT_EQ((*frame)->validPixelCount(), 239075);
  // Its colours come along as a colour stream registered to the depth.
  ASSERT_TRUE(cloud->hasColour());
  EXPECT_TRUE(cloud->colourRegisteredToDepth());
}

// MSR Action3D and UTKinect both read .txt files: each claims only its own, by name and by the
// numbers on the first line.
TEST(InstalledPlugins, MsrAction3dAndUtKinectEachClaimOnlyTheirOwnTextFiles) {
  SEGUE_REQUIRE_SHARED_DATA("msraction3d/a01_s01_e01_skeleton3D.txt", msr);
  SEGUE_REQUIRE_SHARED_DATA("utkinect/joints_s01_e01.txt", utkinect);
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  const CaptureImporter* msrImporter = registry.importer("msr_action3d");
  const CaptureImporter* utImporter = registry.importer("utkinect");
  ASSERT_NE(msrImporter, nullptr);
  ASSERT_NE(utImporter, nullptr);
  ASSERT_NE(registry.importerFor(msr), nullptr);
  EXPECT_EQ(registry.importerFor(msr)->name(), "msr_action3d");
  EXPECT_EQ(registry.importerFor(utkinect)->name(), "utkinect");
  EXPECT_FALSE(utImporter->canOpen(msr));
  EXPECT_FALSE(msrImporter->canOpen(utkinect));

  auto capture = registry.open(msr);
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_EQ(capture->name(), "a01_s01_e01");
  EXPECT_EQ(capture->frameCount(), 54);
  EXPECT_DOUBLE_EQ(capture->fps(), 15.0);
  PluginOptions faster;
  faster.set("fps", "30");
  auto at30 = registry.open(msr, faster);
  ASSERT_TRUE(at30) << at30.status().describe();
  EXPECT_DOUBLE_EQ(at30->fps(), 30.0);
  EXPECT_DOUBLE_EQ(at30->tracks()[0].timestamp(1), 1.0 / 30.0);
  PluginOptions wrong;
  wrong.set("fps", "fast");
  auto refused = registry.open(msr, wrong);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.status().message(), "option fps must be a number, got 'fast'");
  EXPECT_EQ(refused.status().where().file, msr.string());
  PluginOptions notAFlag;
  notAFlag.set("inferred", "2");
  auto notOpened = registry.open(msr, notAFlag);
  ASSERT_FALSE(notOpened);
  EXPECT_EQ(notOpened.status().message(), "option inferred must be 0 or 1");

  // The centre line has confidence 0 (inferred) in nearly every frame: the BVH export's rig
  // takes those bones from the inferred samples, as it is or with inferred=0.
  test::ScratchDir exportedAsIs("msr-bvh-inferred");
  const Status writtenAsIs = registry.write(*capture, nullptr, exportedAsIs / "a01.bvh");
  EXPECT_TRUE(writtenAsIs.isOk()) << writtenAsIs.describe();
  PluginOptions allTracked;
  allTracked.set("inferred", "0");
  auto tracked = registry.open(msr, allTracked);
  ASSERT_TRUE(tracked) << tracked.status().describe();
  EXPECT_EQ(tracked->tracks()[0].statistics().inferred, 0);
  EXPECT_GT(capture->tracks()[0].statistics().inferred, 0);
  test::ScratchDir exported("msr-bvh");
  const Status written = registry.write(*tracked, nullptr, exported / "a01.bvh");
  EXPECT_TRUE(written.isOk()) << written.describe();

  // Each format under the other's name: neither claims it by mistake.
  test::ScratchDir scratch("txt-claims");
  std::string utkinectRow = "190";
  for (int i = 0; i < 60; ++i)
    utkinectRow += " 0.5";
  std::ofstream(scratch / "a01_s01_e01_skeleton3D.txt") << utkinectRow << "\n";
  EXPECT_FALSE(msrImporter->canOpen(scratch / "a01_s01_e01_skeleton3D.txt"));
  EXPECT_EQ(registry.importerFor(scratch / "a01_s01_e01_skeleton3D.txt")->name(), "utkinect");
  {
    std::ofstream lines(scratch / "joints_s01_e01.txt");
    for (int i = 0; i < 20; ++i)
      lines << "-0.19 0.41 2.58 1\n";
  }
  EXPECT_FALSE(utImporter->canOpen(scratch / "joints_s01_e01.txt"));
  EXPECT_FALSE(msrImporter->canOpen(scratch / "joints_s01_e01.txt"));
  EXPECT_EQ(registry.importerFor(scratch / "joints_s01_e01.txt"), nullptr);
  // Named explicitly, the importer reads it whatever its name.
  auto named = registry.open(scratch / "joints_s01_e01.txt", {}, "msr_action3d");
  ASSERT_TRUE(named) << named.status().describe();
  EXPECT_EQ(named->frameCount(), 1);
  // The data set's screen-coordinate files (_skeleton.txt) are not these.
  std::filesystem::copy_file(scratch / "joints_s01_e01.txt", scratch / "a01_s01_e01_skeleton.txt");
  EXPECT_EQ(registry.importerFor(scratch / "a01_s01_e01_skeleton.txt"), nullptr);
}

// A TUM RGB-D sequence: depth.txt and rgb.txt list frames on two clocks; each depth frame gets
// the colour image nearest in time, registered (TUM's are) and of the depth's size.
TEST(InstalledPlugins, TumSequenceTakesTheColourImageNearestEachDepthFrame) {
  test::ScratchDir scratch("tum");
  const auto sequence = scratch / "rgbd_dataset_test";
  std::filesystem::create_directories(sequence / "depth");
  std::filesystem::create_directories(sequence / "rgb");
  const Intrinsics k{.width = 8, .height = 6, .fx = 7.0, .fy = 7.0, .cx = 4.0, .cy = 3.0};
  std::ofstream depthList(sequence / "depth.txt");
  depthList << "# depth maps\n# timestamp filename\n";
  const double depthTimes[3] = {100.000, 100.033, 100.066};
  for (int f = 0; f < 3; ++f) {
    DepthFrame depth(k, std::vector<std::uint16_t>(48, static_cast<std::uint16_t>(5000 + f)));
    const std::string name = "depth/" + std::to_string(f) + ".png";
    ASSERT_TRUE(writeDepthPng(depth, sequence / name).isOk());
    depthList << std::fixed << depthTimes[f] << " " << name << "\n";
  }
  depthList.close();
  std::ofstream colourList(sequence / "rgb.txt");
  const double colourTimes[4] = {99.990, 100.020, 100.050, 100.070};
  for (int c = 0; c < 4; ++c) {
    ColourFrame image(8, 6);
    for (std::size_t i = 0; i < image.byteSize(); ++i)
      image.rgb()[i] = static_cast<std::uint8_t>(10 * (c + 1));
    const std::string name = "rgb/" + std::to_string(c) + ".png";
    ASSERT_TRUE(writeColourPng(image, sequence / name).isOk());
    colourList << std::fixed << colourTimes[c] << " " << name << "\n";
  }
  colourList.close();
  std::ofstream(sequence / "intrinsics.txt") << "width 8\nheight 6\nfx 7\nfy 7\ncx 4\ncy 3\n";

  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  auto capture = registry.open(sequence);
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_EQ(capture->frameCount(), 3);
  EXPECT_NEAR(capture->fps(), 2.0 / 0.066, 1e-6);                // the depth list's rate
  EXPECT_EQ((*capture->depthFrame(2))->millimetres()[0], 1000);  // 5002 / 5 units per mm
  ASSERT_TRUE(capture->hasColour());
  EXPECT_TRUE(capture->colourRegisteredToDepth());
  EXPECT_TRUE(capture->validate().isOk());
  // 100.000 -> 99.990, 100.033 -> 100.020, 100.066 -> 100.070: images 0, 1 and 3.
  const int expected[3] = {10, 20, 40};
  for (int f = 0; f < 3; ++f) {
    auto colour = capture->colourFrame(f);
    ASSERT_TRUE(colour) << colour.status().describe();
    EXPECT_EQ(colour->rgb()[0], expected[f]) << "frame " << f;
  }

  // A missing colour image is found at open, naming it; colour=0 opens the depth alone.
  std::filesystem::rename(sequence / "rgb" / "3.png", sequence / "rgb" / "3.moved");
  auto missing = registry.open(sequence);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.status().describe().find("3.png"), std::string::npos)
      << missing.status().describe();
  PluginOptions depthAlone;
  depthAlone.set("colour", "0");
  auto alone = registry.open(sequence, depthAlone);
  ASSERT_TRUE(alone) << alone.status().describe();
  EXPECT_FALSE(alone->hasColour());
  std::filesystem::rename(sequence / "rgb" / "3.moved", sequence / "rgb" / "3.png");

  // A colour image of another size is refused at open, naming it.
  ASSERT_TRUE(writeColourPng(ColourFrame(4, 3), sequence / "rgb" / "0.png").isOk());
  auto refused = registry.open(sequence);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.status().describe().find("0.png"), std::string::npos)
      << refused.status().describe();
  // A colour list that goes back in time names its line.
  std::ofstream(sequence / "rgb.txt") << "100.0 rgb/1.png\n99.0 rgb/2.png\n";
  auto backwards = registry.open(sequence);
  ASSERT_FALSE(backwards);
  EXPECT_EQ(backwards.status().where().line, 2);
  EXPECT_NE(backwards.status().where().file.find("rgb.txt"), std::string::npos);
}

}  // namespace
}  // namespace segue

namespace segue {
namespace {

// MSRC-12 goes through the kinect_skeletons plugin, which wraps core's readMsrc12.
TEST(InstalledPlugins, Msrc12CountsMarkersAndConvertedPositions) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12/P2_2_1_p05.csv", lift);
  SEGUE_REQUIRE_SHARED_DATA("msrc12/P3_1_12_p01.csv", kick);
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  ASSERT_NE(registry.importerFor(lift), nullptr);
  EXPECT_EQ(registry.importerFor(lift)->name(), "msrc12");
  for (const auto& [file, frames] : {std::pair{lift, 652}, {kick, 606}}) {
    auto capture = registry.open(file);
    ASSERT_TRUE(capture) << capture.status().describe();
    const SkeletonTrack& track = capture->tracks().at(0);
    EXPECT_EQ(track.frameCount(), frames) << file;
    EXPECT_EQ(track.jointSet().name(), "kinect_v1");
    EXPECT_GE(capture->markers().size(), 9U) << file;  // about ten repetitions each
    EXPECT_LE(capture->markers().size(), 12U) << file;
    const int head = *track.jointSet().indexOf("Head");
    const int hip = *track.jointSet().indexOf("HipCenter");
    const int leftShoulder = *track.jointSet().indexOf("ShoulderLeft");
    const int rightShoulder = *track.jointSet().indexOf("ShoulderRight");
    std::int64_t tracked = 0;
    for (std::int64_t f = 0; f < track.frameCount(); ++f) {
      if (track.states(f)[static_cast<std::size_t>(head)] == TrackingState::NotTracked) continue;
      ++tracked;
      // Optical frame: the head has the smaller y; facing the sensor, the left shoulder is on
      // the image's right.
      EXPECT_LT(track.position(f, head).y(), track.position(f, hip).y() - 0.3F) << f;
      EXPECT_GT(track.position(f, leftShoulder).x(), track.position(f, rightShoulder).x()) << f;
      EXPECT_GT(track.position(f, hip).z(), 1.0F) << f;
    }
    EXPECT_GT(tracked, frames - 40) << file;  // only the first ~20 frames have no skeleton
  }
}

}  // namespace
}  // namespace segue

namespace segue {
namespace {

// BVH out (the animation area's writer behind the bvh plugin's exporter) and back in.
TEST(InstalledPlugins, BvhExportReimportKeepsTheLandmarks) {
  SEGUE_REQUIRE_SHARED_DATA("cmu_bvh/01_01.bvh", file);
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  auto full = registry.open(file);
  ASSERT_TRUE(full) << full.status().describe();
  // Sixty frames of the jump are enough and keep the test quick.
  const SkeletonTrack& source = full->tracks().front();
  SkeletonTrack shortTrack("bvh", TrackRole::Sensor, source.jointSetPtr());
  for (std::int64_t f = 100; f < 160; ++f) {
    shortTrack.appendFrame(source.timestamp(f), source.positions(f), source.states(f),
                           source.confidences(f));
  }
  Capture capture("jump", full->fps());
  capture.addTrack(std::move(shortTrack));
  test::ScratchDir scratch("bvh-export");
  const auto out = scratch / "jump.bvh";
  ASSERT_EQ(registry.exporterFor(out)->name(), "bvh_writer");
  const Status written = registry.write(capture, nullptr, out);
  ASSERT_TRUE(written.isOk()) << written.describe();

  PluginOptions metres;
  metres.set("scale", "0.01");  // the exporter writes centimetres
  // The export keeps the capture's camera-frame position (3 m out, from the first import), so
  // the second import must not move it again.
  metres.set("camera_distance", "0");
  auto again = registry.open(out, metres);
  ASSERT_TRUE(again) << again.status().describe();
  const SkeletonTrack& back = again->tracks().front();
  ASSERT_EQ(back.frameCount(), 60);
  EXPECT_NEAR(again->fps(), 120.0, 0.01);
  double worst = 0.0;
  for (Anatomy landmark : {Anatomy::Head, Anatomy::WristLeft, Anatomy::WristRight,
                           Anatomy::AnkleLeft, Anatomy::AnkleRight, Anatomy::KneeLeft}) {
    const int before = *capture.tracks()[0].jointSet().indexOf(landmark);
    const int after = *back.jointSet().indexOf(landmark);
    for (std::int64_t f = 0; f < 60; ++f) {
      worst = std::max(
          worst, static_cast<double>(
                     (back.position(f, after) - capture.tracks()[0].position(f, before)).norm()));
    }
  }
  std::cout << "BVH round trip: largest landmark error " << worst * 1000.0 << " mm\n";
  EXPECT_LT(worst, 0.001);  // measured: well under a millimetre
}

// A folder of 16-bit PNGs with nothing about its camera (URFD and most depth data sets) opens
// with a Kinect v1 camera scaled to the images, and the capture says what was assumed; an
// option the user gives is used and no longer listed as assumed. 8-bit PNGs are not depth.
TEST(InstalledPlugins, ABareFolderOfDepthPngsOpensWithAKinectCameraAndSaysSo) {
  test::ScratchDir scratch("bare_depth_pngs");
  const Intrinsics quarter{.width = 320, .height = 240};
  DepthFrame frame(quarter);
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u)
      frame.at(u, v) = static_cast<std::uint16_t>(1500 + u);
  }
  const auto folder = scratch / "urfd-like";
  std::filesystem::create_directories(folder);
  for (int f = 0; f < 3; ++f)
    ASSERT_TRUE(writeDepthPng(frame, folder / ("depth-" + std::to_string(f) + ".png")).isOk());
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  const CaptureImporter* importer = registry.importerFor(folder);
  ASSERT_NE(importer, nullptr) << "no importer recognises a bare folder of depth PNGs";
  EXPECT_EQ(importer->name(), "png_depth");
  auto capture = registry.open(folder);
  ASSERT_TRUE(capture) << capture.status().describe();
  EXPECT_EQ(capture->frameCount(), 3);
  ASSERT_TRUE(capture->intrinsics().has_value());
  EXPECT_EQ(capture->intrinsics()->width, 320);
  EXPECT_DOUBLE_EQ(capture->intrinsics()->fx, 262.5);  // 525 px at 640 wide, halved
  EXPECT_DOUBLE_EQ(capture->intrinsics()->cx, 159.5);
  ASSERT_EQ(capture->notes().size(), 1U);
  EXPECT_NE(capture->notes()[0].find("assumed a Kinect v1"), std::string::npos)
      << capture->notes()[0];
  auto depth = capture->depthFrame(0);
  ASSERT_TRUE(depth) << depth.status().describe();
  EXPECT_EQ((*depth)->at(10, 10), 1510);  // millimetres as stored

  PluginOptions focal;
  focal.set("fx", "300");
  focal.set("fy", "300");
  auto given = registry.open(folder, focal);
  ASSERT_TRUE(given) << given.status().describe();
  EXPECT_DOUBLE_EQ(given->intrinsics()->fx, 300.0);
  ASSERT_EQ(given->notes().size(), 1U);
  EXPECT_EQ(given->notes()[0].find("fx,"), std::string::npos) << given->notes()[0];

  // 8-bit greyscale PNGs (photographs, masks) are not claimed as depth.
  const auto photos = scratch / "photos";
  std::filesystem::create_directories(photos);
  std::filesystem::copy_file(test::testDataDir() / "bad" / "grey8_4x3.png", photos / "a.png");
  EXPECT_EQ(registry.importerFor(photos), nullptr);
}

}  // namespace
}  // namespace segue
