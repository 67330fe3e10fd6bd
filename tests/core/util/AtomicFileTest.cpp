// Every writer goes through one atomic writer: a disk that fills mid-write (a file-size limit
// here, which fails writes as ENOSPC would) is an IoError naming the file, the file it would have
// replaced is untouched and no temporary is left; a write that fits replaces the file whole.

#include "segue/util/AtomicFile.h"

#include <gtest/gtest.h>

#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "FileSizeLimit.h"
#include "ReadText.h"
#include "TestPaths.h"
#include "segue/capture/NativeFormat.h"
#include "segue/cloud/PersonCloudSequence.h"
#include "segue/util/CacheFolder.h"
#include "segue/util/NpyWriter.h"

namespace segue {
namespace {

using test::FileSizeLimit;

std::vector<std::string> leftovers(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos) names.push_back(name);
  }
  return names;
}

// Runs `write` against an existing `file` under a 4 KB limit: it must fail naming the file and
// keep the old contents.
template <typename Write>
void expectFullDiskKeepsTheFile(const std::filesystem::path& file, Write write) {
  ASSERT_TRUE(writeFileAtomically(file, "the previous contents").isOk());
  Status status = Status::ok();
  {
    const FileSizeLimit limit(4096);
    status = write();
  }
  ASSERT_FALSE(status.isOk()) << file;
  EXPECT_EQ(status.code(), StatusCode::IoError) << status.describe();
  EXPECT_NE(status.describe().find(file.filename().string()), std::string::npos)
      << status.describe();
  EXPECT_EQ(test::readText(file), "the previous contents") << file;
  EXPECT_TRUE(leftovers(file.parent_path()).empty()) << leftovers(file.parent_path()).front();
}

TEST(AtomicFile, AFullDiskFailsEveryWriterAndKeepsTheOldFile) {
  test::ScratchDir scratch("atomic-full-disk");
  const std::string big(64 * 1024, 'x');
  expectFullDiskKeepsTheFile(scratch / "notes.txt",
                             [&] { return writeFileAtomically(scratch / "notes.txt", big); });

  expectFullDiskKeepsTheFile(scratch / "streamed.txt", [&] {
    AtomicFileWriter out(scratch / "streamed.txt");
    for (int k = 0; k < 16; ++k)
      SEGUE_RETURN_IF_ERROR(out.append(big.substr(0, 1024)));
    return out.commit();
  });

  const std::vector<float> matrix(200 * 200, 0.5F);
  expectFullDiskKeepsTheFile(scratch / "matrix.npy", [&] {
    return writeNpyFloat32(scratch / "matrix.npy", matrix, 200, 200);
  });

  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  for (int f = 0; f < 200; ++f) {
    track.appendFrame(f / 30.0, std::vector<Eigen::Vector3f>(20, Eigen::Vector3f(0.1F, 0.2F, 2.0F)),
                      std::vector<TrackingState>(20, TrackingState::Tracked),
                      std::vector<float>(20, 1.0F));
  }
  expectFullDiskKeepsTheFile(scratch / "walk.csv",
                             [&] { return exportTrackCsv(track, scratch / "walk.csv"); });

  PersonCloudSequence clouds;
  const std::vector<Eigen::Vector3f> points(2000, Eigen::Vector3f(0.0F, 0.0F, 2.0F));
  for (int f = 0; f < 3; ++f)
    clouds.append(points, FrameSegmentation::Ok);
  expectFullDiskKeepsTheFile(scratch / "clouds.bin", [&] {
    return writePersonCloudSequence(clouds, scratch / "clouds.bin");
  });
}

TEST(AtomicFile, AWriteThatFitsReplacesTheFileWholeAndLeavesNothingBehind) {
  test::ScratchDir scratch("atomic-fits");
  const auto file = scratch / "result.json";
  ASSERT_TRUE(writeFileAtomically(file, "old").isOk());
  AtomicFileWriter out(file);
  EXPECT_EQ(out.temporary().parent_path(), file.parent_path());
  EXPECT_EQ(out.temporary().extension(), ".json");  // libraries that write it may go by it
  ASSERT_TRUE(out.append("{\"a\": ").isOk());
  ASSERT_TRUE(out.append("1}").isOk());
  EXPECT_EQ(test::readText(file), "old");  // nothing replaced before the commit
  ASSERT_TRUE(out.commit().isOk());
  EXPECT_EQ(test::readText(file), "{\"a\": 1}");
  EXPECT_TRUE(leftovers(scratch.path()).empty());

  // A library that writes nothing into temporary() is a failure, not an empty file.
  AtomicFileWriter silent(scratch / "figure.png");
  const Status empty = silent.commit(false);
  EXPECT_FALSE(empty.isOk());
  EXPECT_NE(empty.describe().find("nothing was written"), std::string::npos) << empty.describe();
  EXPECT_FALSE(std::filesystem::exists(scratch / "figure.png"));
  // Into a folder that does not exist: named.
  const Status noFolder = writeFileAtomically(scratch / "no" / "such.txt", "x");
  EXPECT_EQ(noFolder.code(), StatusCode::IoError);
  EXPECT_NE(noFolder.describe().find("folder does not exist"), std::string::npos);
}

// A process id that runs nothing now.
long deadProcess() {
  for (long pid = 4000000; pid > 1000; pid -= 7919) {
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return pid;
  }
  return -1;
}

TEST(AtomicFile, WhatAKilledWriterLeftIsRemovedByTheNextWriteToThePlace) {
  test::ScratchDir scratch("atomic-stale");
  const long dead = deadProcess();
  ASSERT_GT(dead, 0);
  const auto leftover = [&](const std::string& name, bool old) {
    const auto path = scratch / name;
    std::ofstream(path) << "half a file";
    if (old) {
      std::filesystem::last_write_time(
          path, std::filesystem::file_time_type::clock::now() - std::chrono::minutes(5));
    }
    return path;
  };
  const auto killed = leftover(".notes.tmp-" + std::to_string(dead) + "-3.txt", true);
  const auto justKilled = leftover(".notes.tmp-" + std::to_string(dead) + "-4.txt", false);
  const auto mine = leftover(".notes.tmp-" + std::to_string(::getpid()) + "-9.txt", true);
  const auto other = leftover(".other.tmp-" + std::to_string(dead) + "-1.txt", true);
  ASSERT_TRUE(writeFileAtomically(scratch / "notes.txt", "new").isOk());
  EXPECT_FALSE(std::filesystem::exists(killed));
  EXPECT_TRUE(std::filesystem::exists(justKilled));  // a minute's grace: maybe another namespace
  EXPECT_TRUE(std::filesystem::exists(mine));        // this process may still be writing it
  EXPECT_TRUE(std::filesystem::exists(other));       // another target's: its own writer cleans

  // A capture folder a writer was killed in the middle of.
  const auto half = scratch / (".walk.writing-" + std::to_string(dead) + "-0");
  std::filesystem::create_directories(half / "depth");
  std::ofstream(half / "depth" / "000000.png") << "part";
  std::filesystem::last_write_time(
      half, std::filesystem::file_time_type::clock::now() - std::chrono::minutes(5));
  Capture capture("walk", 30.0);
  SkeletonTrack track("sensor", TrackRole::Sensor, sharedJointSet(JointSet::kinectV1()));
  track.appendFrame(0.0, std::vector<Eigen::Vector3f>(20, Eigen::Vector3f(0.0F, 0.0F, 2.0F)),
                    std::vector<TrackingState>(20, TrackingState::Tracked),
                    std::vector<float>(20, 1.0F));
  capture.addTrack(std::move(track));
  ASSERT_TRUE(writeNativeCapture(capture, scratch / "walk").isOk());
  EXPECT_FALSE(std::filesystem::exists(half));
}

TEST(CacheFolder, IsTheUsersAndKeepsToItsSizeByDroppingTheOldest) {
  // ctest points it into the build tree; a user's would be ~/.cache/segue.
  ASSERT_NE(std::getenv("SEGUE_CACHE_DIR"), nullptr);
  EXPECT_EQ(userCacheFolder(), std::filesystem::path(std::getenv("SEGUE_CACHE_DIR")));
  test::ScratchDir scratch("cache-prune");
  const auto now = std::filesystem::file_time_type::clock::now();
  for (int k = 0; k < 4; ++k) {
    const auto file = scratch / ("c" + std::to_string(k) + ".bin");
    ASSERT_TRUE(writeFileAtomically(file, std::string(1000, 'x')).isOk());
    std::filesystem::last_write_time(file, now - std::chrono::minutes(10 - k));  // c0 oldest
  }
  EXPECT_EQ(pruneCacheFolder(scratch.path(), 2500), 2);
  EXPECT_FALSE(std::filesystem::exists(scratch / "c0.bin"));
  EXPECT_FALSE(std::filesystem::exists(scratch / "c1.bin"));
  EXPECT_TRUE(std::filesystem::exists(scratch / "c3.bin"));
  EXPECT_EQ(pruneCacheFolder(scratch.path(), 2500), 0);
}

}  // namespace
}  // namespace segue
