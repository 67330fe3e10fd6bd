#pragma once
// Seeded random captures for round-trip tests, and an exact (bit-for-bit) comparison.

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "segue/capture/Capture.h"

namespace segue::test {

// splitmix64: tiny, seedable, and identical on every platform.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  std::uint32_t below(std::uint32_t bound) { return static_cast<std::uint32_t>(uniform() * bound); }
  // Any finite float: random bit patterns reach denormals, -0 and huge magnitudes.
  float anyFiniteFloat() {
    while (true) {
      const float value = std::bit_cast<float>(static_cast<std::uint32_t>(next() >> 32U));
      if (std::isfinite(value)) return value;
    }
  }

 private:
  std::uint64_t state_;
};

struct RandomCaptureSpec {
  std::uint64_t seed = 1;
  std::int64_t frames = 12;
  int width = 32;
  int height = 24;
  bool depth = true;
  std::vector<TrackRole> roles{TrackRole::Sensor, TrackRole::GroundTruth};
  std::shared_ptr<const JointSet> joints = sharedJointSet(JointSet::kinectV1());
  std::string name = "random";
};

inline SkeletonTrack makeRandomTrack(SplitMix64& random, std::string name, TrackRole role,
                                     std::shared_ptr<const JointSet> joints, std::int64_t frames) {
  SkeletonTrack track(std::move(name), role, joints);
  const auto count = static_cast<std::size_t>(joints->size());
  std::vector<Eigen::Vector3f> positions(count);
  std::vector<TrackingState> states(count);
  std::vector<float> confidences(count);
  double time = random.uniform() * 100.0;
  for (std::int64_t f = 0; f < frames; ++f) {
    for (std::size_t j = 0; j < count; ++j) {
      const bool wild = random.below(8) == 0;  // now and then an extreme value
      for (int axis = 0; axis < 3; ++axis) {
        positions[j][axis] =
            wild ? random.anyFiniteFloat() : static_cast<float>(random.uniform() * 6.0 - 3.0);
      }
      states[j] = static_cast<TrackingState>(random.below(3));
      confidences[j] = random.below(5) == 0 ? static_cast<float>(random.below(2))
                                            : static_cast<float>(random.uniform());
    }
    time += 1.0 / 30.0 + random.uniform() * 1e-3;
    track.appendFrame(time, positions, states, confidences);
  }
  return track;
}

inline DepthFrame makeRandomDepth(SplitMix64& random, const Intrinsics& intrinsics) {
  DepthFrame depth(intrinsics);
  for (std::uint16_t& mm : depth.millimetres()) {
    const std::uint32_t kind = random.below(10);
    mm = kind < 3 ? 0 : kind == 3 ? 65535 : static_cast<std::uint16_t>(random.below(65536));
  }
  return depth;
}

inline Capture makeRandomCapture(const RandomCaptureSpec& spec) {
  SplitMix64 random(spec.seed);
  Capture capture(spec.name, 30.0);
  const char* names[] = {"sensor", "truth", "reestimated", "derived"};
  for (std::size_t i = 0; i < spec.roles.size(); ++i) {
    capture.addTrack(makeRandomTrack(random, names[i % 4] + std::string(i >= 4 ? "_2" : ""),
                                     spec.roles[i], spec.joints, spec.frames));
  }
  if (spec.depth) {
    Intrinsics k{.width = spec.width,
                 .height = spec.height,
                 .fx = 36.25,
                 .fy = 36.5,
                 .cx = spec.width / 2.0 - 0.5,
                 .cy = spec.height / 2.0 - 0.25};
    std::vector<DepthFrame> frames;
    for (std::int64_t f = 0; f < spec.frames; ++f)
      frames.push_back(makeRandomDepth(random, k));
    capture.setDepthSource(std::make_shared<InMemoryDepthSource>(k, std::move(frames)));
  }
  if (spec.frames > 0) {
    capture.markers().push_back({0, "start"});
    capture.markers().push_back({spec.frames - 1, "end, with a comma"});
    capture.segments().push_back({0, spec.frames / 2, "first half"});
  }
  return capture;
}

inline bool sameBits(float a, float b) {
  return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}
inline bool sameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Every stream equal bit for bit (so -0 differs from 0).
inline void expectSameTrack(const SkeletonTrack& a, const SkeletonTrack& b) {
  EXPECT_EQ(a.name(), b.name());
  EXPECT_EQ(a.role(), b.role());
  EXPECT_TRUE(a.jointSet() == b.jointSet()) << a.jointSet().name() << " vs " << b.jointSet().name();
  ASSERT_EQ(a.frameCount(), b.frameCount());
  std::int64_t differences = 0;
  for (std::int64_t f = 0; f < a.frameCount(); ++f) {
    differences += sameBits(a.timestamp(f), b.timestamp(f)) ? 0 : 1;
    for (int j = 0; j < a.jointCount(); ++j) {
      for (int axis = 0; axis < 3; ++axis) {
        differences += sameBits(a.position(f, j)[axis], b.position(f, j)[axis]) ? 0 : 1;
      }
      const auto uj = static_cast<std::size_t>(j);
      differences += a.states(f)[uj] == b.states(f)[uj] ? 0 : 1;
      differences += sameBits(a.confidences(f)[uj], b.confidences(f)[uj]) ? 0 : 1;
    }
  }
  EXPECT_EQ(differences, 0) << "track " << a.name();
}

inline void expectSameCapture(const Capture& a, const Capture& b) {
  EXPECT_EQ(a.name(), b.name());
  EXPECT_TRUE(sameBits(a.fps(), b.fps()));
  EXPECT_EQ(a.frameCount(), b.frameCount());
  ASSERT_EQ(a.tracks().size(), b.tracks().size());
  for (std::size_t i = 0; i < a.tracks().size(); ++i)
    expectSameTrack(a.tracks()[i], b.tracks()[i]);
  EXPECT_EQ(a.markers(), b.markers());
  EXPECT_EQ(a.segments(), b.segments());
  ASSERT_EQ(a.hasColour(), b.hasColour());
  if (a.hasColour()) {
    ASSERT_EQ(a.colourSource()->frameCount(), b.colourSource()->frameCount());
    for (std::int64_t f = 0; f < a.colourSource()->frameCount(); ++f) {
      auto left = a.colourFrame(f);
      auto right = b.colourFrame(f);
      ASSERT_TRUE(left.isOk()) << left.status().describe();
      ASSERT_TRUE(right.isOk()) << right.status().describe();
      EXPECT_TRUE(*left == *right) << "colour frame " << f;
    }
  }
  ASSERT_EQ(a.hasDepth(), b.hasDepth());
  if (!a.hasDepth()) return;
  EXPECT_EQ(*a.intrinsics(), *b.intrinsics());
  ASSERT_EQ(a.depthSource()->frameCount(), b.depthSource()->frameCount());
  for (std::int64_t f = 0; f < a.depthSource()->frameCount(); ++f) {
    auto left = a.depthSource()->read(f);
    auto right = b.depthSource()->read(f);
    ASSERT_TRUE(left.isOk()) << left.status().describe();
    ASSERT_TRUE(right.isOk()) << right.status().describe();
    EXPECT_TRUE(*left == *right) << "depth frame " << f;
  }
}

}  // namespace segue::test
