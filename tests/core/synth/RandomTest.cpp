// The generator must be the published splitmix64 / xoshiro256** so that captures are the same
// on every platform; the reference values below come from an independent implementation of
// the published algorithms.

#include <gtest/gtest.h>

#include <cmath>

#include "segue/synth/Random.h"

namespace segue {
namespace {

TEST(SynthRandom, SplitMix64MatchesPublishedFirstOutput) {
  std::uint64_t state = 0;
  EXPECT_EQ(splitMix64(state), 0xe220a8397b1dcdafULL);
}

TEST(SynthRandom, Xoshiro256MatchesReferenceSequence) {
  Xoshiro256 rng(42);
  EXPECT_EQ(rng.next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(rng.next(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(rng.next(), 0xae17533239e499a1ULL);
}

TEST(SynthRandom, StreamSeedsAreDistinctAndStable) {
  EXPECT_EQ(streamSeed(7, SynthStream::DepthNoise, 3, 4),
            streamSeed(7, SynthStream::DepthNoise, 3, 4));
  EXPECT_NE(streamSeed(7, SynthStream::DepthNoise, 3, 4),
            streamSeed(7, SynthStream::DepthNoise, 4, 3));
  EXPECT_NE(streamSeed(7, SynthStream::DepthNoise, 3, 4),
            streamSeed(8, SynthStream::DepthNoise, 3, 4));
  EXPECT_NE(streamSeed(7, SynthStream::DepthNoise, 3, 4),
            streamSeed(7, SynthStream::DepthField, 3, 4));
}

TEST(SynthRandom, UniformAndNormalHaveTheirMoments) {
  Xoshiro256 rng(123);
  constexpr int kCount = 400000;
  double sum = 0.0;
  double sum2 = 0.0;
  int withinOneSigma = 0;
  double uniformSum = 0.0;
  for (int i = 0; i < kCount; ++i) {
    const double n = rng.normal();
    sum += n;
    sum2 += n * n;
    withinOneSigma += std::abs(n) < 1.0 ? 1 : 0;
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    uniformSum += u;
  }
  const double mean = sum / kCount;
  const double sd = std::sqrt(sum2 / kCount - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sd, 1.0, 0.01);
  EXPECT_NEAR(static_cast<double>(withinOneSigma) / kCount, 0.6827, 0.005);
  EXPECT_NEAR(uniformSum / kCount, 0.5, 0.005);
}

TEST(SynthRandom, ClampedNormalStaysWithinItsLimit) {
  Xoshiro256 rng(5);
  for (int i = 0; i < 100000; ++i) {
    const double x = rng.clampedNormal(0.1, 2.5);
    ASSERT_LE(std::abs(x), 0.25 + 1e-12);
  }
}

}  // namespace
}  // namespace segue
