#pragma once
// The segmented person of every frame of a capture, stored compactly (three float arrays and
// per-frame offsets) so that fit accuracy and re-estimation can run on a 10-minute capture
// held in memory, and cached on disk (docs/reestimation.md, "Person-cloud cache") with the
// parameters that made it, so that re-estimating with another threshold does not segment again.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "segue/util/Status.h"

namespace segue {

inline constexpr std::uint32_t kPersonCloudFileVersion = 1;

enum class FrameSegmentation : std::uint8_t {
  Ok = 0,
  NoSeed = 1,    // the skeleton had no tracked joint in this frame or any earlier one
  NoPerson = 2,  // no cluster near the skeleton (or nothing in range)
  NoDepth = 3,   // the depth frame could not be read
  // The person's points differ from the neighbouring frames' beyond what a body does in a
  // moment (far more or fewer points, a cluster far wider or taller): a segmentation glitch,
  // such as floor left in the cluster. The points are dropped; this is not a skeleton failure.
  Implausible = 4,
};
const char* toString(FrameSegmentation outcome);

class PersonCloudSequence {
 public:
  PersonCloudSequence() : offsets_{0} {}

  std::int64_t frameCount() const { return static_cast<std::int64_t>(outcomes_.size()); }
  std::size_t pointCount() const { return x_.size(); }
  std::size_t pointCount(std::int64_t frame) const {
    return static_cast<std::size_t>(offsets_[static_cast<std::size_t>(frame) + 1] -
                                    offsets_[static_cast<std::size_t>(frame)]);
  }
  // The frame's coordinates, contiguous.
  std::span<const float> xs(std::int64_t frame) const { return slice(x_, frame); }
  std::span<const float> ys(std::int64_t frame) const { return slice(y_, frame); }
  std::span<const float> zs(std::int64_t frame) const { return slice(z_, frame); }
  FrameSegmentation outcome(std::int64_t frame) const {
    return outcomes_[static_cast<std::size_t>(frame)];
  }
  std::vector<Eigen::Vector3f> points(std::int64_t frame) const;

  // Appends the next frame.
  void append(std::span<const Eigen::Vector3f> points, FrameSegmentation outcome);
  void reserve(std::int64_t frames, std::size_t points);

  // The parameters that produced the clouds, as text ("leaf=0.02;max-depth=4.5;...").
  const std::string& key() const { return key_; }
  void setKey(std::string key) { key_ = std::move(key); }

 private:
  std::span<const float> slice(const std::vector<float>& v, std::int64_t frame) const {
    const auto begin = offsets_[static_cast<std::size_t>(frame)];
    return {v.data() + begin,
            static_cast<std::size_t>(offsets_[static_cast<std::size_t>(frame) + 1] - begin)};
  }
  friend Result<PersonCloudSequence> readPersonCloudSequence(const std::filesystem::path&);

  std::vector<std::uint64_t> offsets_;
  std::vector<float> x_, y_, z_;
  std::vector<FrameSegmentation> outcomes_;
  std::string key_;
};

// Written to a temporary file beside `file`, then renamed: a crash never leaves half a cache.
Status writePersonCloudSequence(const PersonCloudSequence& sequence,
                                const std::filesystem::path& file);
// Checks every size against the file's length before allocating.
Result<PersonCloudSequence> readPersonCloudSequence(const std::filesystem::path& file);

}  // namespace segue
