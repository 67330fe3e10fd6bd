#include "segue/animation/ClipSimilarity.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace segue {
namespace {

// Root-relative joint positions of `clip` at clip time `time`, interpolated between frames.
void rootRelativeAt(const Clip& clip, double time, std::vector<Eigen::Vector3f>& frameA,
                    std::vector<Eigen::Vector3f>& frameB, std::vector<Eigen::Vector3f>& out,
                    LocalPose& pose, std::vector<Eigen::Quaternionf>& globals) {
  const int n = clip.jointCount();
  const double position = std::clamp(time, 0.0, clip.length()) * clip.fps();
  const auto frame = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(position)), 0,
                                              clip.frameCount() - 2);
  const auto alpha =
      static_cast<float>(std::clamp(position - static_cast<double>(frame), 0.0, 1.0));
  for (int k = 0; k < 2; ++k) {
    std::vector<Eigen::Vector3f>& target = k == 0 ? frameA : frameB;
    if (clip.hasSourcePositions()) {
      const auto source = clip.sourcePositions(frame + k);
      target.assign(source.begin(), source.end());
    } else {
      pose.resize(n);
      pose.rootTranslation = clip.rootTranslation(frame + k);
      const auto rotations = clip.rotations(frame + k);
      pose.localRotations.assign(rotations.begin(), rotations.end());
      target.resize(static_cast<std::size_t>(n));
      clip.rig().toPositions(pose, target, globals);
    }
  }
  out.resize(static_cast<std::size_t>(n));
  for (std::size_t j = 0; j < out.size(); ++j) {
    out[j] = (1.0F - alpha) * (frameA[j] - frameA[0]) + alpha * (frameB[j] - frameB[0]);
  }
}

}  // namespace

Status ClipSimilarityOptions::validate() const {
  if (states < 0) {
    return Status(
        StatusCode::InvalidArgument,
        "similarity states must be 0 (automatic) or positive, got " + std::to_string(states));
  }
  return Status::ok();
}

std::vector<float> motionStateVector(const Clip& clip, int states) {
  const int n = clip.jointCount();
  std::vector<float> vector;
  vector.reserve(static_cast<std::size_t>(states) * static_cast<std::size_t>(n - 1) * 3);
  std::vector<Eigen::Vector3f> a, b, previous, current;
  LocalPose pose;
  std::vector<Eigen::Quaternionf> globals(static_cast<std::size_t>(n));
  rootRelativeAt(clip, 0.0, a, b, previous, pose, globals);
  for (int i = 1; i <= states; ++i) {
    const double time = clip.length() * static_cast<double>(i) / static_cast<double>(states);
    rootRelativeAt(clip, time, a, b, current, pose, globals);
    for (int j = 1; j < n; ++j) {
      const Eigen::Vector3f d =
          current[static_cast<std::size_t>(j)] - previous[static_cast<std::size_t>(j)];
      vector.insert(vector.end(), {d.x(), d.y(), d.z()});
    }
    std::swap(previous, current);
  }
  return vector;
}

double cosineSimilarity(std::span<const float> a, std::span<const float> b) {
  double dot = 0.0;
  double aa = 0.0;
  double bb = 0.0;
  const std::size_t count = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < count; ++i) {
    dot += static_cast<double>(a[i]) * static_cast<double>(b[i]);
    aa += static_cast<double>(a[i]) * static_cast<double>(a[i]);
    bb += static_cast<double>(b[i]) * static_cast<double>(b[i]);
  }
  if (aa <= 0.0 || bb <= 0.0) return 0.0;
  return std::clamp(dot / (std::sqrt(aa) * std::sqrt(bb)), -1.0, 1.0);
}

Result<ClipSimilarity> ClipSimilarity::compute(const ClipLibrary& library,
                                               const ClipSimilarityOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  ClipSimilarity similarity;
  similarity.size_ = library.size();
  similarity.options_ = options;
  const auto n = static_cast<std::size_t>(library.size());
  similarity.cosine_.assign(n * n, 0.0);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a; b < n; ++b) {
      const Clip& first = library.clip(static_cast<int>(a));
      const Clip& second = library.clip(static_cast<int>(b));
      const int states =
          options.states > 0
              ? options.states
              : static_cast<int>(std::min(first.frameCount(), second.frameCount()) - 1);
      const double value =
          cosineSimilarity(motionStateVector(first, states), motionStateVector(second, states));
      similarity.cosine_[a * n + b] = value;
      similarity.cosine_[b * n + a] = value;
    }
  }
  return similarity;
}

Result<ClipSimilarity> ClipSimilarity::fromMatrix(int size, std::vector<double> cosine) {
  if (size < 0 ||
      cosine.size() != static_cast<std::size_t>(size) * static_cast<std::size_t>(size)) {
    return Status(StatusCode::InvalidArgument, "similarity matrix must be size x size");
  }
  for (double value : cosine) {
    if (!(value >= -1.0 && value <= 1.0)) {
      return Status(StatusCode::InvalidArgument,
                    "cosine similarity must be in [-1, 1], got " + std::to_string(value));
    }
  }
  ClipSimilarity similarity;
  similarity.size_ = size;
  similarity.cosine_ = std::move(cosine);
  return similarity;
}

}  // namespace segue
