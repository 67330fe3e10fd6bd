// `segue export`: a depth frame as a PCD or PLY cloud that reads back as the same depth frame
// and colour image, a skeleton track as BVH, and every mistake refused with a message while an
// existing file stays as it was.

#include <sys/wait.h>

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "CliRun.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"
#include "segue/plugin/PluginRegistry.h"

namespace segue {
namespace {

using test::shellQuoted;

constexpr int kWidth = 16;
constexpr int kHeight = 12;

// Two frames of a sloped surface with a hole, and a colour image registered to each,
// `colourScale` times the depth's size, whose colours name their pixel.
std::filesystem::path writeColouredCapture(const std::filesystem::path& folder,
                                           int colourScale = 1) {
  const Intrinsics k{
      .width = kWidth, .height = kHeight, .fx = 14.0, .fy = 14.0, .cx = 7.5, .cy = 5.5};
  std::vector<DepthFrame> depth;
  std::vector<ColourFrame> colour;
  for (int f = 0; f < 2; ++f) {
    DepthFrame frame(k);
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const bool hole = u >= 5 && u < 8 && v >= 4 && v < 6;
        frame.at(u, v) = hole ? 0 : static_cast<std::uint16_t>(1500 + 20 * u + 7 * v + 100 * f);
      }
    }
    const int width = kWidth * colourScale, height = kHeight * colourScale;
    ColourFrame image(width, height);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        std::uint8_t* rgb = image.rgb().data() + (static_cast<std::size_t>(v) * width + u) * 3;
        rgb[0] = static_cast<std::uint8_t>(7 * u);
        rgb[1] = static_cast<std::uint8_t>(10 * v);
        rgb[2] = static_cast<std::uint8_t>(90 + 60 * f);
      }
    }
    depth.push_back(std::move(frame));
    colour.push_back(std::move(image));
  }
  Capture capture("coloured", 30.0);
  capture.setDepthSource(std::make_shared<InMemoryDepthSource>(k, std::move(depth)));
  capture.setColourSource(std::make_shared<InMemoryColourSource>(std::move(colour)), true);
  EXPECT_TRUE(writeNativeCapture(capture, folder).isOk());
  return folder;
}

TEST(ExportCommand, AFrameCloudReadsBackAsTheSameDepthAndColour) {
  test::ScratchDir scratch("cli-export-cloud");
  const auto source = writeColouredCapture(scratch / "coloured");
  auto original = readNativeCapture(source);
  ASSERT_TRUE(original) << original.status().describe();
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  for (const char* name : {"frame1.pcd", "frame1.ply", "frame1_ascii.pcd", "frame1_ascii.ply"}) {
    const auto out = scratch / name;
    const bool ascii = std::string(name).find("ascii") != std::string::npos;
    const auto result =
        test::runSegue("export " + shellQuoted(source) + " --out " + shellQuoted(out) +
                           " --option frame=1" + (ascii ? " --option binary=0" : ""),
                       scratch.path());
    ASSERT_EQ(result.exitCode, 0) << result.err;
    EXPECT_NE(result.out.find("point_cloud_writer"), std::string::npos) << result.out;
    auto back = registry.open(out);
    ASSERT_TRUE(back) << name << ": " << back.status().describe();
    auto depth = back->depthFrame(0);
    ASSERT_TRUE(depth) << depth.status().describe();
    const auto expected = (*original->depthFrame(1))->millimetres();
    const auto read = (*depth)->millimetres();
    EXPECT_TRUE(std::equal(read.begin(), read.end(), expected.begin(), expected.end())) << name;
    ASSERT_TRUE(back->colourRegisteredToDepth()) << name;
    // PLY keeps the grid's points only (its range grid leaves holes empty): black there.
    const bool ply = out.extension() == ".ply";
    const ColourFrame colour = *back->colourFrame(0);
    const ColourFrame expectedColour = *original->colourFrame(1);
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const bool hole = (*depth)->at(u, v) == 0;
        const std::uint8_t black[3] = {0, 0, 0};
        const std::uint8_t* want = ply && hole ? black : expectedColour.pixel(u, v);
        ASSERT_TRUE(std::equal(want, want + 3, colour.pixel(u, v)))
            << name << " pixel " << u << ", " << v << ": " << int(colour.pixel(u, v)[0]) << " "
            << int(colour.pixel(u, v)[1]) << " " << int(colour.pixel(u, v)[2]);
      }
    }
  }

  // Only the points: as many as the frame has readings, projected back onto their pixels
  // through the same camera.
  const auto points = scratch / "points.pcd";
  ASSERT_EQ(test::runSegue("export " + shellQuoted(source) + " --out " + shellQuoted(points) +
                               " --option organised=0",
                           scratch.path())
                .exitCode,
            0);
  PluginOptions camera;
  for (const auto& [key, value] : std::map<std::string, std::string>{{"width", "16"},
                                                                     {"height", "12"},
                                                                     {"fx", "14"},
                                                                     {"fy", "14"},
                                                                     {"cx", "7.5"},
                                                                     {"cy", "5.5"}})
    camera.set(key, value);
  auto projected = registry.open(points, camera);
  ASSERT_TRUE(projected) << projected.status().describe();
  const auto expected = (*original->depthFrame(0))->millimetres();
  const auto read = (*projected->depthFrame(0))->millimetres();
  EXPECT_TRUE(std::equal(read.begin(), read.end(), expected.begin(), expected.end()));
  EXPECT_EQ((*projected->depthFrame(0))->validPixelCount(), kWidth * kHeight - 6);
}

// --frames with a cloud exporter writes one file per frame, numbered as in the capture; each
// reads back as its frame.
TEST(ExportCommand, AFrameRangeBecomesACloudSequenceNumberedAsTheCapture) {
  test::ScratchDir scratch("cli-export-sequence");
  const auto source = writeColouredCapture(scratch / "coloured");
  auto original = readNativeCapture(source);
  ASSERT_TRUE(original) << original.status().describe();
  std::filesystem::create_directories(scratch / "clouds");
  const auto result = test::runSegue("export " + shellQuoted(source) + " --frames 0:1 --out " +
                                         shellQuoted(scratch / "clouds" / "take.ply"),
                                     scratch.path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.out.find("frames 0..1"), std::string::npos) << result.out;
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  for (int f = 0; f < 2; ++f) {
    const auto file = scratch / "clouds" / ("take_00000" + std::to_string(f) + ".ply");
    auto back = registry.open(file);
    ASSERT_TRUE(back) << file << ": " << back.status().describe();
    auto depth = back->depthFrame(0);
    auto expected = original->depthFrame(f);
    ASSERT_TRUE(depth && expected);
    EXPECT_EQ((*depth)->at(0, 0), (*expected)->at(0, 0)) << "frame " << f;
  }
  EXPECT_FALSE(std::filesystem::exists(scratch / "clouds" / "take.ply"));
  // One frame, and a range past the end refused with the capture's frames named.
  ASSERT_EQ(test::runSegue("export " + shellQuoted(source) + " --frames 1 --out " +
                               shellQuoted(scratch / "one.pcd"),
                           scratch.path())
                .exitCode,
            0);
  EXPECT_TRUE(std::filesystem::exists(scratch / "one_000001.pcd"));
  const auto past = test::runSegue(
      "export " + shellQuoted(source) + " --frames 1:5 --out " + shellQuoted(scratch / "x.ply"),
      scratch.path());
  EXPECT_EQ(past.exitCode, 1);
  EXPECT_NE(past.err.find("frames 0..1"), std::string::npos) << past.err;
}

TEST(ExportCommand, ALargerColourImageColoursEachPointByItsPixelsCentre) {
  test::ScratchDir scratch("cli-export-scaled");
  const auto source = writeColouredCapture(scratch / "coloured", 2);
  const auto out = scratch / "frame0.pcd";
  ASSERT_EQ(
      test::runSegue("export " + shellQuoted(source) + " --out " + shellQuoted(out), scratch.path())
          .exitCode,
      0);
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  auto back = registry.open(out);
  ASSERT_TRUE(back) << back.status().describe();
  const ColourFrame colour = *back->colourFrame(0);
  ASSERT_EQ(colour.width(), kWidth);  // the cloud's own grid
  // Depth pixel (u, v)'s centre lies in colour pixel (2u + 1, 2v + 1) of the double-size image.
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const std::uint8_t* rgb = colour.pixel(u, v);
      ASSERT_EQ(rgb[0], 7 * (2 * u + 1)) << u << ", " << v;
      ASSERT_EQ(rgb[1], 10 * (2 * v + 1)) << u << ", " << v;
      ASSERT_EQ(rgb[2], 90) << u << ", " << v;
    }
  }
}

TEST(ExportCommand, ASkeletonTrackBecomesBvh) {
  test::ScratchDir scratch("cli-export-bvh");
  const auto source = test::testDataDir() / "ntu" / "two_bodies.skeleton";
  const auto out = scratch / "body.bvh";
  const auto result = test::runSegue(
      "export " + shellQuoted(source) + " --out " + shellQuoted(out) + " --track 'body 1'",
      scratch.path());
  ASSERT_EQ(result.exitCode, 0) << result.err;
  PluginRegistry registry;
  registry.loadFrom({SEGUE_BUILD_PLUGIN_FOLDER});
  auto ntu = registry.open(source);
  ASSERT_TRUE(ntu) << ntu.status().describe();
  auto bvh = registry.open(out);
  ASSERT_TRUE(bvh) << bvh.status().describe();
  EXPECT_EQ(bvh->frameCount(), ntu->track("body 1")->frameCount());
}

TEST(ExportCommand, MistakesAreRefusedAndTheExistingFileIsKept) {
  test::ScratchDir scratch("cli-export-bad");
  const auto source = writeColouredCapture(scratch / "coloured");
  const auto out = scratch / "kept.pcd";
  std::ofstream(out) << "the previous export";
  const auto expectRefused = [&](const std::string& arguments, const std::string& message) {
    const auto result = test::runSegue("export " + arguments, scratch.path());
    EXPECT_EQ(result.exitCode, 1) << arguments;
    EXPECT_NE(result.err.find(message), std::string::npos) << arguments << ": " << result.err;
    EXPECT_EQ(test::readText(out), "the previous export") << arguments;
  };
  const std::string to = " --out " + shellQuoted(out);
  expectRefused(shellQuoted(source) + to + " --option frame=2", "0..1");
  expectRefused(shellQuoted(source) + to + " --option organised=yes", "organised");
  expectRefused(shellQuoted(source) + to + " --option frame", "key=value");
  expectRefused(shellQuoted(source) + to + " --track truth", "has no skeleton track");
  expectRefused(shellQuoted(source) + " --out " + shellQuoted(scratch / "no" / "such.pcd"),
                "no such folder");
  expectRefused(shellQuoted(scratch / "missing") + to, "missing");
  expectRefused(shellQuoted(source) + " --out " + shellQuoted(scratch / "figure.txt"),
                "no exporter writes .txt");
  // A capture of skeletons alone has no cloud to write.
  expectRefused(shellQuoted(test::testDataDir() / "ntu" / "two_bodies.skeleton") + to,
                "has no depth frames");
  EXPECT_FALSE(std::filesystem::exists(scratch / "figure.txt"));
}

// A disk that fills: the shell's file-size limit (SIGXFSZ ignored, as the signal's disposition
// survives exec) makes every write past it fail, as ENOSPC would. Every cloud format must then
// fail with exit 1, leave the existing file as it was and no temporary file behind.
TEST(ExportCommand, AFullDiskFailsTheExportAndKeepsTheExistingFile) {
  test::ScratchDir scratch("cli-export-full");
  const auto source = writeColouredCapture(scratch / "coloured");
  for (const std::string format : {"pcd", "ply"}) {
    for (const char* binary : {"0", "1"}) {
      const auto out = scratch / ("kept." + format);
      std::ofstream(out) << "the previous export";
      const std::string command = "bash -c \"trap '' XFSZ; ulimit -f 2; exec " +
                                  shellQuoted(SEGUE_CLI_BINARY) + " export " + shellQuoted(source) +
                                  " --out " + shellQuoted(out) + " --option binary=" + binary +
                                  " --option organised=1\" 2>" + shellQuoted(scratch / "err.txt");
      const int status = std::system(command.c_str());
      const std::string what = format + " binary=" + binary;
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << what << ": " << status;
      const std::string err = test::readText(scratch / "err.txt");
      // Ours (a checked write, the read-back) or PCL's own (its compressed writer checks).
      EXPECT_TRUE(err.find("File too large") != std::string::npos ||
                  err.find("the disk may be full") != std::string::npos ||
                  err.find("PCL could not write") != std::string::npos)
          << what << ": " << err;
      EXPECT_EQ(test::readText(out), "the previous export") << what;
      for (const auto& entry : std::filesystem::directory_iterator(scratch.path())) {
        EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
            << what << ": left " << entry.path();
      }
    }
  }
}

}  // namespace
}  // namespace segue
