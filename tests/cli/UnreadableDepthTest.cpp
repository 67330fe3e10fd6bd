// A depth frame that cannot be read is an error naming its file, never a frame without a
// person: `segue segment --all` and `segue reestimate` stop with it, a person-cloud cache made
// before the frame changed is not used (it is keyed by the capture's content), and
// --skip-unreadable counts and reports such frames instead.

#include <gtest/gtest.h>

#include "CliRun.h"
#include "TestPaths.h"

namespace segue {
namespace {

using test::shellQuoted;

TEST(UnreadableDepth, AnUnreadableFrameStopsSegmentationNamingItsFileEvenWithACache) {
  test::ScratchDir scratch("cli-unreadable-depth");
  const auto capture = scratch / "C";
  const auto run = [&](const std::string& arguments) {
    return test::runSegue(arguments, scratch.path());
  };
  ASSERT_EQ(
      run("synth --motion ready --duration 1 --width 64 --height 48 --out " + shellQuoted(capture))
          .exitCode,
      0);
  const auto first = run("reestimate " + shellQuoted(capture));  // segments and caches
  ASSERT_EQ(first.exitCode, 0) << first.err;
  const auto cached = run("reestimate " + shellQuoted(capture));
  ASSERT_EQ(cached.exitCode, 0) << cached.err;
  EXPECT_NE(cached.err.find("person clouds from"), std::string::npos) << cached.err;

  // Frame 10 becomes an 8-bit PNG.
  std::filesystem::copy_file(test::testDataDir() / "bad" / "grey8_4x3.png",
                             capture / "depth" / "000010.png",
                             std::filesystem::copy_options::overwrite_existing);
  const auto segmented = run("segment --all " + shellQuoted(capture));
  EXPECT_EQ(segmented.exitCode, 1);
  EXPECT_NE(segmented.err.find("000010.png"), std::string::npos) << segmented.err;
  EXPECT_NE(segmented.err.find("8-bit"), std::string::npos) << segmented.err;
  EXPECT_NE(segmented.err.find("frame 10"), std::string::npos) << segmented.err;

  // The cache no longer matches the frames: re-estimation segments again and meets the frame.
  const auto stale = run("reestimate " + shellQuoted(capture));
  EXPECT_EQ(stale.exitCode, 1) << stale.out;
  EXPECT_EQ(stale.err.find("person clouds from"), std::string::npos) << stale.err;
  EXPECT_NE(stale.err.find("000010.png"), std::string::npos) << stale.err;

  const auto skipped = run("reestimate --skip-unreadable " + shellQuoted(capture));
  EXPECT_EQ(skipped.exitCode, 0) << skipped.err;
  EXPECT_NE(skipped.err.find("1 depth frames could not be read and were skipped"),
            std::string::npos)
      << skipped.err;
}

}  // namespace
}  // namespace segue
