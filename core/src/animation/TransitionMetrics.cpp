#include "segue/animation/TransitionMetrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

namespace segue {
namespace {

// Rig positions of every frame of a clip.
std::vector<Eigen::Vector3f> clipPositions(const Clip& clip) {
  const auto n = static_cast<std::size_t>(clip.jointCount());
  std::vector<Eigen::Vector3f> all(static_cast<std::size_t>(clip.frameCount()) * n);
  std::vector<Eigen::Quaternionf> globals(n);
  LocalPose pose = LocalPose::identity(clip.jointCount());
  for (std::int64_t f = 0; f < clip.frameCount(); ++f) {
    pose.rootTranslation = clip.rootTranslation(f);
    const auto rotations = clip.rotations(f);
    std::copy(rotations.begin(), rotations.end(), pose.localRotations.begin());
    clip.rig().toPositions(
        pose, std::span<Eigen::Vector3f>(all.data() + static_cast<std::size_t>(f) * n, n), globals);
  }
  return all;
}

}  // namespace

Status ArtifactParameters::validate() const {
  auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!nonNegative(preWindow) || !nonNegative(postMargin) ||
      !nonNegative(inertializationHalfLives) || !nonNegative(footHeightTolerance) ||
      !nonNegative(footSpeedTolerance)) {
    return Status(StatusCode::InvalidArgument,
                  "artifact windows and tolerances must be finite and >= 0");
  }
  if (!(floorPercentile > 0.5 && floorPercentile <= 1.0)) {
    return Status(StatusCode::InvalidArgument, "floor percentile must be in (0.5, 1]");
  }
  return Status::ok();
}

PoseDatabase::PoseDatabase(const ClipLibrary& library) : joints_(library.rig().jointCount()) {
  const auto n = static_cast<std::size_t>(joints_);
  for (int c = 0; c < library.size(); ++c) {
    const Clip& clip = library.clip(c);
    const std::vector<Eigen::Vector3f> fk =
        clip.hasSourcePositions() ? std::vector<Eigen::Vector3f>{} : clipPositions(clip);
    for (std::int64_t f = 0; f < clip.frameCount(); ++f) {
      const Eigen::Vector3f* frame = clip.hasSourcePositions()
                                         ? clip.sourcePositions(f).data()
                                         : fk.data() + static_cast<std::size_t>(f) * n;
      for (std::size_t j = 0; j < n; ++j)
        relative_.push_back(frame[j] - frame[0]);
      ++frames_;
    }
  }
}

double PoseDatabase::nearestDistance(std::span<const Eigen::Vector3f> positions) const {
  const auto n = static_cast<std::size_t>(joints_);
  assert(positions.size() == n);
  double best = std::numeric_limits<double>::infinity();
  for (std::int64_t f = 0; f < frames_; ++f) {
    const Eigen::Vector3f* frame = relative_.data() + static_cast<std::size_t>(f) * n;
    double sum = 0.0;
    const double limit = best * static_cast<double>(n);
    for (std::size_t j = 0; j < n && sum < limit; ++j) {
      sum += static_cast<double>(((positions[j] - positions[0]) - frame[j]).norm());
    }
    best = std::min(best, sum / static_cast<double>(n));
  }
  return frames_ == 0 ? 0.0 : best;
}

FootContact::FootContact(const ClipLibrary& library, const ArtifactParameters& parameters)
    : library_(&library), parameters_(parameters) {
  const JointSet& set = library.rig().jointSet();
  for (auto [foot, ankle] : {std::pair{Anatomy::FootLeft, Anatomy::AnkleLeft},
                             std::pair{Anatomy::FootRight, Anatomy::AnkleRight}}) {
    if (auto index = set.indexOf(foot)) {
      feet_.push_back(*index);
    } else if (auto fallback = set.indexOf(ankle)) {
      feet_.push_back(*fallback);
    }
  }
  const auto n = static_cast<std::size_t>(set.size());
  std::vector<std::vector<Eigen::Vector3f>> positions;
  for (int c = 0; c < library.size(); ++c)
    positions.push_back(clipPositions(library.clip(c)));

  // Up: the mean direction from the pelvis to the top of the spine over every frame (the
  // camera may be tilted, so +y is not trusted).
  const auto pelvis = set.indexOf(Anatomy::Pelvis);
  auto top = set.indexOf(Anatomy::SpineShoulder);
  if (!top) top = set.indexOf(Anatomy::Head);
  if (pelvis && top) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& clip : positions) {
      for (std::size_t f = 0; f * n < clip.size(); ++f) {
        const Eigen::Vector3f d = clip[f * n + static_cast<std::size_t>(*top)] -
                                  clip[f * n + static_cast<std::size_t>(*pelvis)];
        if (d.norm() > 1e-6F) sum += d.normalized().cast<double>();
      }
    }
    if (sum.norm() > 1e-9) up_ = sum.normalized().cast<float>();
  }

  // Floor per clip: the low percentile of the feet's heights along up.
  floorLevel_.assign(static_cast<std::size_t>(library.size()), 0.0F);
  planted_.resize(static_cast<std::size_t>(library.size()));
  for (int c = 0; c < library.size(); ++c) {
    const auto& clip = positions[static_cast<std::size_t>(c)];
    const std::size_t frames = clip.size() / n;
    std::vector<float> heights;
    for (std::size_t f = 0; f < frames; ++f) {
      for (int foot : feet_)
        heights.push_back(up_.dot(clip[f * n + static_cast<std::size_t>(foot)]));
    }
    if (!heights.empty()) {
      const auto rank = static_cast<std::size_t>(std::floor(
          (1.0 - parameters_.floorPercentile) * static_cast<double>(heights.size() - 1)));
      std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(rank),
                       heights.end());
      floorLevel_[static_cast<std::size_t>(c)] = heights[rank];
    }
    // Planted per frame and foot: near the floor and slow (central differences).
    const double fps = library.clip(c).fps();
    auto& table = planted_[static_cast<std::size_t>(c)];
    table.assign(frames * feet_.size(), 0);
    for (std::size_t f = 0; f < frames; ++f) {
      const std::size_t before = f == 0 ? 0 : f - 1;
      const std::size_t after = std::min(frames - 1, f + 1);
      for (std::size_t k = 0; k < feet_.size(); ++k) {
        const auto joint = static_cast<std::size_t>(feet_[k]);
        const Eigen::Vector3f& p = clip[f * n + joint];
        const double speed = (clip[after * n + joint] - clip[before * n + joint]).norm() * fps /
                             static_cast<double>(std::max<std::size_t>(1, after - before));
        const bool low = heightAboveFloor(c, p) <= parameters_.footHeightTolerance;
        table[f * feet_.size() + k] = low && speed <= parameters_.footSpeedTolerance ? 1 : 0;
      }
    }
  }
}

float FootContact::heightAboveFloor(int clip, const Eigen::Vector3f& foot) const {
  return up_.dot(foot) - floorLevel_[static_cast<std::size_t>(clip)];
}

bool FootContact::planted(int clip, double clipTime, int foot) const {
  const Clip& source = library_->clip(clip);
  const auto frame = static_cast<std::size_t>(std::clamp<std::int64_t>(
      std::llround(std::clamp(clipTime, 0.0, source.length()) * source.fps()), 0,
      source.frameCount() - 1));
  const auto& table = planted_[static_cast<std::size_t>(clip)];
  return table[frame * feet_.size() + static_cast<std::size_t>(foot)] != 0;
}

ArtifactMetrics measureArtifacts(std::span<const Eigen::Vector3f> positions, double sampleRate,
                                 double windowStart, const Rig& rig,
                                 std::span<const std::uint8_t> planted, const FootContact& feet,
                                 const PoseDatabase& database) {
  const auto n = static_cast<std::size_t>(rig.jointCount());
  const std::size_t samples = positions.size() / n;
  assert(planted.empty() || planted.size() == samples * static_cast<std::size_t>(feet.footCount()));
  ArtifactMetrics metrics;
  metrics.windowStart = windowStart;
  metrics.samples = static_cast<std::int64_t>(samples);
  metrics.windowEnd =
      windowStart + (samples > 0 ? static_cast<double>(samples - 1) / sampleRate : 0.0);
  auto at = [&](std::size_t k, std::size_t j) -> const Eigen::Vector3f& {
    return positions[k * n + j];
  };
  const auto rate = static_cast<float>(sampleRate);

  // Bounce: the largest velocity change between consecutive samples.
  for (std::size_t k = 0; k + 2 < samples; ++k) {
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector3f v0 = (at(k + 1, j) - at(k, j)) * rate;
      const Eigen::Vector3f v1 = (at(k + 2, j) - at(k + 1, j)) * rate;
      metrics.bounce = std::max(metrics.bounce, static_cast<double>((v1 - v0).norm()));
    }
  }
  // Jerk energy: third differences, squared, integrated, averaged over joints.
  double jerk = 0.0;
  for (std::size_t k = 0; k + 3 < samples; ++k) {
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector3d d =
          (at(k + 3, j) - 3.0F * at(k + 2, j) + 3.0F * at(k + 1, j) - at(k, j)).cast<double>() *
          (sampleRate * sampleRate * sampleRate);
      jerk += d.squaredNorm() / sampleRate;
    }
  }
  metrics.jerkEnergy = jerk / static_cast<double>(n);
  // Bone lengths and naturalness per sample.
  double natural = 0.0;
  for (std::size_t k = 0; k < samples; ++k) {
    const std::span<const Eigen::Vector3f> frame = positions.subspan(k * n, n);
    metrics.boneLengthError =
        std::max(metrics.boneLengthError, static_cast<double>(rig.maxBoneLengthError(frame)));
    const double distance = database.nearestDistance(frame);
    natural += distance;
    metrics.naturalnessMax = std::max(metrics.naturalnessMax, distance);
  }
  metrics.naturalnessMean = samples > 0 ? natural / static_cast<double>(samples) : 0.0;
  // Foot sliding: horizontal travel between consecutive planted samples.
  if (!planted.empty()) {
    const auto footCount = static_cast<std::size_t>(feet.footCount());
    for (std::size_t f = 0; f < footCount; ++f) {
      const auto joint = static_cast<std::size_t>(feet.footJoint(static_cast<int>(f)));
      for (std::size_t k = 0; k < samples; ++k) {
        if (planted[k * footCount + f] == 0) continue;
        ++metrics.plantedSamples;
        if (k + 1 >= samples || planted[(k + 1) * footCount + f] == 0) continue;
        const Eigen::Vector3f step = at(k + 1, joint) - at(k, joint);
        metrics.footSliding += static_cast<double>((step - step.dot(feet.up()) * feet.up()).norm());
      }
    }
  }
  return metrics;
}

}  // namespace segue
