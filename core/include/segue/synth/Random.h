#pragma once
// The random numbers of synthetic captures. Written out here (splitmix64 for seeding,
// xoshiro256** for streams, Marsaglia's polar method for normals) because std::*_distribution
// differs between standard libraries and a capture must be the same everywhere from its seed.

#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace segue {

// One step of splitmix64: a good 64-bit mixer, used to derive independent stream seeds.
constexpr std::uint64_t splitMix64(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

// Each consumer of randomness draws from its own stream.
enum class SynthStream : std::uint64_t {
  Timeline = 1,    // repetition tempo, amplitude, pauses
  IdleMotion = 2,  // sway phases
  DepthNoise = 3,  // per-pixel noise and dropouts, keyed by frame and row
  DepthField = 4,  // spatially correlated noise, keyed by frame
  SensorJitter = 5,
  SensorDrift = 6,
  SensorRuns = 7,
};

// A seed for one piece of work, e.g. streamSeed(seed, SynthStream::DepthNoise, frame, row), so
// a frame or row gets the same numbers whether computed alone, in sequence or in parallel.
constexpr std::uint64_t streamSeed(std::uint64_t seed, SynthStream stream, std::uint64_t a = 0,
                                   std::uint64_t b = 0) {
  std::uint64_t state = seed;
  std::uint64_t mixed = splitMix64(state);
  for (std::uint64_t key : {static_cast<std::uint64_t>(stream), a, b}) {
    state = mixed ^ (key + 0x632BE59BD9B4E019ULL);
    mixed = splitMix64(state);
  }
  return mixed;
}

// xoshiro256** 1.0 (Blackman & Vigna): fast, 256-bit state, passes BigCrush.
class Xoshiro256 {
 public:
  explicit Xoshiro256(std::uint64_t seed) {
    std::uint64_t state = seed;
    for (auto& word : s_)
      word = splitMix64(state);
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5U, 7) * 9U;
    const std::uint64_t t = s_[1] << 17U;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

  // Standard normal by the polar method; the second value of each pair is kept for the next
  // call, so the sequence depends only on the seed and the number of calls.
  double normal() {
    if (hasSpare_) {
      hasSpare_ = false;
      return spare_;
    }
    double u = 0.0;
    double v = 0.0;
    double s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * factor;
    hasSpare_ = true;
    return u * factor;
  }

  // Normal with the given spread, clamped to +-limit standard deviations (keeps variations of
  // anatomy and tempo plausible).
  double clampedNormal(double sigma, double limit) {
    const double n = normal();
    return sigma * (n < -limit ? -limit : (n > limit ? limit : n));
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }

  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

}  // namespace segue
