// The min-pooled overview built tile by tile equals the block minima of the full matrix.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "RandomWalkTrack.h"
#include "segue/analysis/SimilarityOverview.h"

namespace segue {
namespace {

PoseFeatures features(const SkeletonTrack& track) {
  Result<PoseFeatures> extracted = PoseFeatures::extract(track, FeatureSpec{});
  EXPECT_TRUE(extracted.isOk());
  return std::move(extracted).value();
}

// Brute force: the smallest non-NaN entry of each block (NaN when there is none).
float blockMinimum(const SimilarityMatrix& matrix, std::int64_t i0, std::int64_t i1,
                   std::int64_t j0, std::int64_t j1) {
  float lowest = std::numeric_limits<float>::quiet_NaN();
  for (std::int64_t i = i0; i < std::min(i1, matrix.rows()); ++i) {
    for (std::int64_t j = j0; j < std::min(j1, matrix.cols()); ++j) {
      const float v = matrix.at(i, j);
      if (!std::isnan(v) && (std::isnan(lowest) || v < lowest)) lowest = v;
    }
  }
  return lowest;
}

void expectOverviewIsBlockMinima(const SimilarityOverview& overview, const SimilarityMatrix& full) {
  for (std::int64_t i = 0; i < overview.cellRows(); ++i) {
    for (std::int64_t j = 0; j < overview.cellCols(); ++j) {
      const float expected =
          blockMinimum(full, i * overview.blockRows(), (i + 1) * overview.blockRows(),
                       j * overview.blockCols(), (j + 1) * overview.blockCols());
      if (std::isnan(expected)) {
        EXPECT_TRUE(std::isnan(overview.at(i, j))) << "cell " << i << ", " << j;
      } else {
        EXPECT_EQ(overview.at(i, j), expected) << "cell " << i << ", " << j;
      }
    }
  }
}

TEST(SimilarityOverview, CrossClipOverviewEqualsBruteForceBlockMinima) {
  const PoseFeatures a = features(test::randomWalkTrack(230, 1));
  const PoseFeatures b = features(test::randomWalkTrack(175, 2));
  SimilarityOptions options;
  options.tileSize = 32;  // tiles and blocks do not line up
  Result<SimilarityOverview> overview = computeSimilarityOverview(a, b, options, 20);
  ASSERT_TRUE(overview.isOk()) << overview.status().describe();
  EXPECT_EQ(overview->blockRows(), 12);  // ceil(230 / 20)
  EXPECT_EQ(overview->blockCols(), 9);   // ceil(175 / 20)
  EXPECT_EQ(overview->cellRows(), 20);
  EXPECT_EQ(overview->cellCols(), 20);
  EXPECT_FALSE(overview->mirrored());
  Result<SimilarityMatrix> full = computeSimilarityMatrix(a, b, options);
  ASSERT_TRUE(full.isOk());
  expectOverviewIsBlockMinima(*overview, *full);
  // The first block holds rows 0..11: rows 4..11 are defined, so the cell is finite.
  EXPECT_TRUE(std::isfinite(overview->at(0, 0)));
}

TEST(SimilarityOverview, SelfSimilarityOverviewIsMirroredFromTheUpperTiles) {
  const PoseFeatures a = features(test::randomWalkTrack(301, 3));
  SimilarityOptions options;
  options.tileSize = 50;
  Result<SimilarityOverview> overview = computeSimilarityOverview(a, a, options, 16);
  ASSERT_TRUE(overview.isOk());
  EXPECT_TRUE(overview->mirrored());
  EXPECT_EQ(overview->blockRows(), 19);
  EXPECT_EQ(overview->cellRows(), 16);
  Result<SimilarityMatrix> full = computeSimilarityMatrix(a, a, options);
  ASSERT_TRUE(full.isOk());
  expectOverviewIsBlockMinima(*overview, *full);
  for (std::int64_t i = 0; i < 16; ++i)
    EXPECT_EQ(overview->at(i, i), 0.0F);  // the diagonal
}

TEST(SimilarityOverview, BlocksWithNothingDefinedAreNaN) {
  // 12 frames and N = 5: only rows/cols 4..6 are defined; blocks of 2 frames.
  const PoseFeatures a = features(test::randomWalkTrack(12, 4));
  Result<SimilarityOverview> overview = computeSimilarityOverview(a, a, SimilarityOptions{}, 6);
  ASSERT_TRUE(overview.isOk());
  EXPECT_EQ(overview->blockRows(), 2);
  EXPECT_TRUE(std::isnan(overview->at(0, 0)));  // frames 0, 1
  EXPECT_TRUE(std::isnan(overview->at(5, 2)));  // frames 10, 11
  EXPECT_EQ(overview->at(2, 2), 0.0F);          // frames 4, 5: the diagonal
  EXPECT_TRUE(std::isfinite(overview->at(2, 3)));
}

TEST(SimilarityOverview, RejectsBadSizes) {
  EXPECT_FALSE(SimilarityOverview::create(10, 10, 0, false).isOk());
  EXPECT_FALSE(SimilarityOverview::create(0, 10, 4, false).isOk());
  EXPECT_FALSE(SimilarityOverview::create(10, 12, 4, true).isOk());
  Result<SimilarityOverview> one = SimilarityOverview::create(5, 7, 100, false);
  ASSERT_TRUE(one.isOk());
  EXPECT_EQ(one->blockRows(), 1);  // never more cells than frames
  EXPECT_EQ(one->cellCols(), 7);
}

}  // namespace
}  // namespace segue
