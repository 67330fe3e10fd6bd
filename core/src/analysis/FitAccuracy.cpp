#include "segue/analysis/FitAccuracy.h"
#include "segue/util/NumberText.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "KernelClones.h"

namespace segue {
namespace {

// Points are processed in blocks: the nearest squared distance of each point of a block is
// kept in a small array that stays in registers/L1, joints (bones) are the outer loop so the
// inner loop runs over contiguous points and vectorises.
constexpr std::size_t kBlock = 64;

// Sums the distances of one block in a fixed order (eight lanes, then a fixed tree), so the
// result depends only on the inputs, never on who calls.
SEGUE_ALWAYS_INLINE float sumOfRoots(float* nearest, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i)
    nearest[i] = std::sqrt(nearest[i]);
  float lanes[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  const std::size_t whole = count - count % 8;
  for (std::size_t i = 0; i < whole; i += 8) {
    for (std::size_t k = 0; k < 8; ++k)
      lanes[k] += nearest[i + k];
  }
  // The last partial group adds into the first lanes, as if the groups ran on.
  for (std::size_t k = 0; k < count % 8; ++k)
    lanes[k] += nearest[whole + k];
  return ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) +
         ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
}

SEGUE_ALWAYS_INLINE float blockJoints(const float* x, const float* y, const float* z,
                                      std::size_t count, const float* joints, int jointCount) {
  float nearest[kBlock];
  for (std::size_t i = 0; i < count; ++i)
    nearest[i] = std::numeric_limits<float>::infinity();
  for (int j = 0; j < jointCount; ++j) {
    const float jx = joints[3 * j];
    const float jy = joints[3 * j + 1];
    const float jz = joints[3 * j + 2];
    for (std::size_t i = 0; i < count; ++i) {
      const float dx = x[i] - jx;
      const float dy = y[i] - jy;
      const float dz = z[i] - jz;
      const float d2 = dx * dx + dy * dy + dz * dz;
      nearest[i] = std::min(nearest[i], d2);
    }
  }
  return sumOfRoots(nearest, count);
}

SEGUE_ALWAYS_INLINE float blockBones(const float* x, const float* y, const float* z,
                                     std::size_t count, const SkeletonGeometry& skeleton) {
  float nearest[kBlock];
  for (std::size_t i = 0; i < count; ++i)
    nearest[i] = std::numeric_limits<float>::infinity();
  const float* start = skeleton.boneStart().data();
  const float* direction = skeleton.boneDirection().data();
  const float* inverse = skeleton.boneInverseLengthSquared().data();
  for (int b = 0; b < skeleton.boneCount(); ++b) {
    const float ax = start[3 * b], ay = start[3 * b + 1], az = start[3 * b + 2];
    const float ux = direction[3 * b], uy = direction[3 * b + 1], uz = direction[3 * b + 2];
    const float w = inverse[b];
    for (std::size_t i = 0; i < count; ++i) {
      const float px = x[i] - ax;
      const float py = y[i] - ay;
      const float pz = z[i] - az;
      const float t = std::clamp((px * ux + py * uy + pz * uz) * w, 0.0F, 1.0F);
      const float dx = px - t * ux;
      const float dy = py - t * uy;
      const float dz = pz - t * uz;
      nearest[i] = std::min(nearest[i], dx * dx + dy * dy + dz * dz);
    }
  }
  return sumOfRoots(nearest, count);
}

void appendBone(std::vector<float>& start, std::vector<float>& direction,
                std::vector<float>& inverse, const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector3f d = b - a;
  start.insert(start.end(), {a.x(), a.y(), a.z()});
  direction.insert(direction.end(), {d.x(), d.y(), d.z()});
  const float lengthSquared = d.squaredNorm();
  inverse.push_back(lengthSquared > 0.0F ? 1.0F / lengthSquared : 0.0F);
}

}  // namespace

PointSet PointSet::fromPoints(std::span<const Eigen::Vector3f> points) {
  PointSet set;
  set.x.reserve(points.size());
  set.y.reserve(points.size());
  set.z.reserve(points.size());
  for (const auto& p : points) {
    set.x.push_back(p.x());
    set.y.push_back(p.y());
    set.z.push_back(p.z());
  }
  return set;
}

const char* toString(FitMeasure measure) {
  switch (measure) {
    case FitMeasure::NearestJoint:
      return "nearest-joint";
    case FitMeasure::NearestBone:
      return "nearest-bone";
  }
  return "nearest-joint";
}

const char* toString(FitProblem problem) {
  switch (problem) {
    case FitProblem::None:
      return "none";
    case FitProblem::NoPoints:
      return "no person points";
    case FitProblem::NoUsableJoints:
      return "no tracked joint with a finite position";
    case FitProblem::ImplausibleSegmentation:
      return "segmentation implausible against the neighbouring frames";
  }
  return "none";
}

Status FitOptions::validate() const {
  if (!(std::isfinite(thresholdMetres) && thresholdMetres > 0.0)) {
    return Status(StatusCode::InvalidArgument,
                  "fit threshold must be a positive number of metres, found " +
                      shortestText(thresholdMetres));
  }
  return Status::ok();
}

SkeletonGeometry SkeletonGeometry::fromFrame(const JointSet& joints,
                                             std::span<const Eigen::Vector3f> positions,
                                             std::span<const TrackingState> states) {
  SkeletonGeometry geometry;
  const int count = joints.size();
  std::vector<char> usable(static_cast<std::size_t>(count), 0);
  for (int j = 0; j < count; ++j) {
    const auto& p = positions[static_cast<std::size_t>(j)];
    if (states[static_cast<std::size_t>(j)] == TrackingState::NotTracked || !p.allFinite())
      continue;
    usable[static_cast<std::size_t>(j)] = 1;
    geometry.jointXyz_.insert(geometry.jointXyz_.end(), {p.x(), p.y(), p.z()});
  }
  for (int j = 1; j < count; ++j) {
    const int parent = joints.parent(j);
    if (usable[static_cast<std::size_t>(j)] == 0 || usable[static_cast<std::size_t>(parent)] == 0) {
      continue;
    }
    appendBone(geometry.boneStart_, geometry.boneDirection_, geometry.boneInverseLengthSquared_,
               positions[static_cast<std::size_t>(parent)], positions[static_cast<std::size_t>(j)]);
  }
  return geometry;
}

SkeletonGeometry SkeletonGeometry::fromPositions(const JointSet& joints,
                                                 std::span<const Eigen::Vector3f> positions,
                                                 const Eigen::Vector3f& offset) {
  SkeletonGeometry geometry;
  const int count = joints.size();
  geometry.jointXyz_.reserve(static_cast<std::size_t>(count) * 3);
  for (int j = 0; j < count; ++j) {
    const Eigen::Vector3f p = positions[static_cast<std::size_t>(j)] + offset;
    geometry.jointXyz_.insert(geometry.jointXyz_.end(), {p.x(), p.y(), p.z()});
  }
  for (int j = 1; j < count; ++j) {
    const int parent = joints.parent(j);
    appendBone(geometry.boneStart_, geometry.boneDirection_, geometry.boneInverseLengthSquared_,
               positions[static_cast<std::size_t>(parent)] + offset,
               positions[static_cast<std::size_t>(j)] + offset);
  }
  return geometry;
}

bool SkeletonGeometry::usable(FitMeasure measure) const {
  return measure == FitMeasure::NearestJoint ? jointCount() > 0 : boneCount() > 0;
}

SEGUE_KERNEL_CLONES double fitDistanceSum(PointSetView points, const SkeletonGeometry& skeleton,
                                          FitMeasure measure, double abandonAbove) {
  double total = 0.0;
  const bool joints = measure == FitMeasure::NearestJoint;
  for (std::size_t begin = 0; begin < points.size; begin += kBlock) {
    const std::size_t count = std::min(kBlock, points.size - begin);
    const float* x = points.x + begin;
    const float* y = points.y + begin;
    const float* z = points.z + begin;
    float block = 0.0F;
    if (count == kBlock) {  // the constant trip count lets the compiler unroll and vectorise
      block = joints
                  ? blockJoints(x, y, z, kBlock, skeleton.jointXyz().data(), skeleton.jointCount())
                  : blockBones(x, y, z, kBlock, skeleton);
    } else {
      block = joints
                  ? blockJoints(x, y, z, count, skeleton.jointXyz().data(), skeleton.jointCount())
                  : blockBones(x, y, z, count, skeleton);
    }
    total += static_cast<double>(block);
    if (total > abandonAbove) return total;
  }
  return total;
}

double fitDistance(PointSetView points, const SkeletonGeometry& skeleton, FitMeasure measure) {
  if (points.empty() || !skeleton.usable(measure)) return std::numeric_limits<double>::quiet_NaN();
  return fitDistanceSum(points, skeleton, measure) / static_cast<double>(points.size);
}

Result<std::vector<FrameFit>> fitTrack(const SkeletonTrack& track,
                                       std::span<const PointSetView> clouds,
                                       const FitOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  const std::int64_t frames = track.frameCount();
  if (static_cast<std::int64_t>(clouds.size()) != frames) {
    return Status(StatusCode::InvalidArgument,
                  "track '" + track.name() + "' has " + std::to_string(frames) + " frames but " +
                      std::to_string(clouds.size()) + " point sets were given");
  }
  std::vector<FrameFit> fits(static_cast<std::size_t>(frames));
#pragma omp parallel for schedule(dynamic, 16)
  for (std::int64_t f = 0; f < frames; ++f) {
    FrameFit& fit = fits[static_cast<std::size_t>(f)];
    const PointSetView cloud = clouds[static_cast<std::size_t>(f)];
    const SkeletonGeometry skeleton =
        SkeletonGeometry::fromFrame(track.jointSet(), track.positions(f), track.states(f));
    if (cloud.implausibleSegmentation) {
      fit.problem = FitProblem::ImplausibleSegmentation;
    } else if (cloud.empty()) {
      fit.problem = FitProblem::NoPoints;
    } else if (!skeleton.usable(options.measure)) {
      fit.problem = FitProblem::NoUsableJoints;
    } else {
      fit.distance = fitDistance(cloud, skeleton, options.measure);
    }
  }
  return fits;
}

double FitDistribution::shareAbove(double threshold) const {
  if (sortedFits.empty()) return 0.0;
  const auto above =
      sortedFits.end() - std::upper_bound(sortedFits.begin(), sortedFits.end(), threshold);
  return static_cast<double>(above) / static_cast<double>(sortedFits.size());
}

namespace {

// The median of sorted values.
double sortedMedian(const std::vector<double>& sorted) {
  const std::size_t n = sorted.size();
  return n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

}  // namespace

FitDistribution describeFits(std::span<const double> fits) {
  FitDistribution distribution;
  for (const double fit : fits) {
    if (std::isfinite(fit)) distribution.sortedFits.push_back(fit);
  }
  std::vector<double>& sorted = distribution.sortedFits;
  if (sorted.empty()) return distribution;
  std::sort(sorted.begin(), sorted.end());
  distribution.median = sortedMedian(sorted);
  std::vector<double> deviations;
  deviations.reserve(sorted.size());
  for (const double fit : sorted)
    deviations.push_back(std::abs(fit - distribution.median));
  std::sort(deviations.begin(), deviations.end());
  constexpr double kMadToSigma = 1.4826;  // for normally distributed fits
  constexpr double kRobustSigmas = 3.0;
  distribution.robustSpread = kMadToSigma * sortedMedian(deviations);
  distribution.suggestedThreshold = distribution.median + kRobustSigmas * distribution.robustSpread;
  return distribution;
}

std::vector<JointFitShare> fitByJoint(PointSetView points, const JointSet& joints,
                                      std::span<const Eigen::Vector3f> positions,
                                      std::span<const TrackingState> states) {
  std::vector<JointFitShare> shares;
  for (int j = 0; j < joints.size() && j < static_cast<int>(positions.size()); ++j) {
    const auto index = static_cast<std::size_t>(j);
    if (states[index] != TrackingState::NotTracked && positions[index].allFinite()) {
      shares.push_back({.joint = j});
    }
  }
  if (shares.empty()) return shares;
  for (std::size_t p = 0; p < points.size; ++p) {
    const Eigen::Vector3f point(points.x[p], points.y[p], points.z[p]);
    std::size_t nearest = 0;
    float best = std::numeric_limits<float>::infinity();
    for (std::size_t k = 0; k < shares.size(); ++k) {
      const float d = (positions[static_cast<std::size_t>(shares[k].joint)] - point).squaredNorm();
      if (d < best) {
        best = d;
        nearest = k;
      }
    }
    shares[nearest].points += 1;
    shares[nearest].distanceSum += std::sqrt(static_cast<double>(best));
  }
  return shares;
}

}  // namespace segue
