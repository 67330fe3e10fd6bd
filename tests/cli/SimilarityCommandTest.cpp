// `segue similarity` run as a user would: captures in, a float32 .npy out, bad input refused.

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "CliRun.h"
#include "RandomWalkTrack.h"
#include "TestPaths.h"
#include "segue/analysis/SimilarityMatrix.h"
#include "segue/capture/NativeFormat.h"

namespace segue {
namespace {

using test::readText;
using test::shellQuoted;

// A .npy written by Segue: the shape from the header and the float32 values after it.
struct Npy {
  std::int64_t rows = -1;
  std::int64_t cols = -1;
  std::vector<float> values;
};

Npy readNpy(const std::filesystem::path& file) {
  const std::string bytes = readText(file);
  Npy npy;
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) return npy;
  const std::size_t headerLength =
      static_cast<unsigned char>(bytes[8]) +
      256 * static_cast<std::size_t>(static_cast<unsigned char>(bytes[9]));
  const std::string header = bytes.substr(10, headerLength);
  const std::size_t shape = header.find("'shape': (");
  if (shape == std::string::npos || header.find("'<f4'") == std::string::npos) return npy;
  std::istringstream dims(header.substr(shape + 10));
  char comma = 0;
  dims >> npy.rows >> comma >> npy.cols;
  const std::size_t data = 10 + headerLength;
  npy.values.resize((bytes.size() - data) / 4);
  std::memcpy(npy.values.data(), bytes.data() + data, npy.values.size() * 4);
  return npy;
}

class SimilarityCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const auto& [name, frames, seed] :
         {std::tuple{"walk", 60, 1}, std::tuple{"other", 45, 2}}) {
      Capture capture(name, 30.0);
      capture.addTrack(test::randomWalkTrack(frames, static_cast<std::uint64_t>(seed)));
      capture.tracks().back().setName("sensor");
      ASSERT_TRUE(writeNativeCapture(capture, scratch_ / name).isOk());
    }
  }

  test::CliRunResult run(const std::string& arguments) const {
    return test::runSegue("similarity " + arguments, scratch_.path());
  }

  std::string path(const std::string& name) const { return "'" + (scratch_ / name).string() + "'"; }

  // The matrix the library computes for the same captures.
  SimilarityMatrix expected(const std::string& first, const std::string& second, int window) {
    Result<Capture> a = readNativeCapture(scratch_ / first);
    Result<Capture> b = readNativeCapture(scratch_ / second);
    EXPECT_TRUE(a.isOk() && b.isOk());
    Result<PoseFeatures> fa = PoseFeatures::extract(a->tracks()[0], FeatureSpec{});
    Result<PoseFeatures> fb = PoseFeatures::extract(b->tracks()[0], FeatureSpec{});
    return computeSimilarityMatrixReference(*fa, *fb, window);
  }

  test::ScratchDir scratch_{"cli-similarity"};
};

TEST_F(SimilarityCommand, WritesTheSelfSimilarityAsFloat32Npy) {
  const test::CliRunResult result = run(path("walk") + " --out " + path("m.npy") + " -q");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.out.find("DistMotion 60 x 60 frames (self-similarity)"), std::string::npos)
      << result.out;
  const Npy npy = readNpy(scratch_ / "m.npy");
  ASSERT_EQ(npy.rows, 60);
  ASSERT_EQ(npy.cols, 60);
  ASSERT_EQ(npy.values.size(), 3600U);
  const SimilarityMatrix reference = expected("walk", "walk", 5);
  for (std::int64_t p = 0; p < 60; ++p) {
    for (std::int64_t q = 0; q < 60; ++q) {
      const float value = npy.values[static_cast<std::size_t>(p * 60 + q)];
      if (std::isnan(reference.at(p, q))) {
        ASSERT_TRUE(std::isnan(value)) << p << ", " << q;
      } else {
        ASSERT_NEAR(value, reference.at(p, q), 1e-4 * reference.at(p, q) + 1e-7) << p << ", " << q;
      }
    }
  }
}

TEST_F(SimilarityCommand, TwoCapturesWindowAndOverview) {
  test::CliRunResult result =
      run(path("walk") + " " + path("other") + " --window 3 --out " + path("x.npy") + " -q");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const Npy cross = readNpy(scratch_ / "x.npy");
  ASSERT_EQ(cross.rows, 60);
  ASSERT_EQ(cross.cols, 45);
  const SimilarityMatrix reference = expected("walk", "other", 3);
  EXPECT_NEAR(cross.values[30 * 45 + 20], reference.at(30, 20), 1e-4 * reference.at(30, 20));
  EXPECT_TRUE(std::isnan(cross.values[1 * 45 + 20]));  // row 1 < N - 1

  // 60 frames in blocks of 6: 10 x 10 cells, each the minimum of its block.
  result = run(path("walk") + " --overview 10 --out " + path("o.npy") + " -q");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  const Npy overview = readNpy(scratch_ / "o.npy");
  ASSERT_EQ(overview.rows, 10);
  ASSERT_EQ(overview.cols, 10);
  EXPECT_EQ(overview.values[5 * 10 + 5], 0.0F);  // a diagonal block
  EXPECT_NE(result.out.find("cells of 6 x 6 frames"), std::string::npos) << result.out;
}

TEST_F(SimilarityCommand, BadInputIsAMessageAndAnExitCode) {
  test::CliRunResult result = run(path("nowhere") + " --out " + path("m.npy"));
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.err.find("nowhere"), std::string::npos) << result.err;
  // Bad flags are a bad command line (2), as in `segue graph`; data that does not fit them is 1.
  result = run(path("walk") + " --features Head,Tail --out " + path("m.npy"));
  EXPECT_EQ(result.exitCode, 2);
  EXPECT_NE(result.err.find("unknown feature landmark 'Tail'"), std::string::npos) << result.err;
  result = run(path("walk") + " --frame sideways --out " + path("m.npy"));
  EXPECT_EQ(result.exitCode, 2);
  result = run(path("walk") + " --window 0 --out " + path("m.npy"));
  EXPECT_EQ(result.exitCode, 2);
  EXPECT_NE(result.err.find("window N must be in 1 .. 10000, got 0"), std::string::npos)
      << result.err;
  result = run(path("walk") + " --window 40 --out " + path("m.npy"));
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.err.find("'walk' has 60 frames"), std::string::npos) << result.err;
  result = run(path("walk") + " " + path("walk") + " " + path("walk") + " --out " + path("m.npy"));
  EXPECT_EQ(result.exitCode, 2);
  result = run(path("walk"));  // no --out
  EXPECT_EQ(result.exitCode, 2);
  EXPECT_FALSE(std::filesystem::exists(scratch_ / "m.npy")) << "nothing written on failure";
}

TEST_F(SimilarityCommand, LoopsOnARealRepetitiveCapture) {
  SEGUE_REQUIRE_SHARED_DATA("msrc12/P2_2_1_p05.csv", csv);
  const test::CliRunResult result =
      run("'" + csv.string() + "' --loops --out " + path("lift.npy") + " -q");
  ASSERT_EQ(result.exitCode, 0) << result.err;
  EXPECT_NE(result.out.find("self-loop (repetition rule): frame 295 -> 248, 47 frames"),
            std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("self-loop (paper rule): frame 70 -> 54, 16 frames"), std::string::npos)
      << result.out;
  EXPECT_EQ(readNpy(scratch_ / "lift.npy").rows, 652);
}

}  // namespace
}  // namespace segue
