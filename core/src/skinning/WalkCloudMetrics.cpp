#include "segue/skinning/WalkCloudMetrics.h"

#include <pcl/filters/voxel_grid.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "NearestPoints.h"
#include "segue/synth/DepthRenderer.h"

namespace segue {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  const auto k = static_cast<std::size_t>(std::clamp(q * static_cast<double>(values.size() - 1),
                                                     0.0, static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

void nearestDistances(std::span<const Eigen::Vector3f> from, std::span<const Eigen::Vector3f> to,
                      std::vector<double>& out) {
  const skinning_detail::NearestPoints near(to);
  float squared = 0.0F;
  for (const Eigen::Vector3f& p : from) {
    near.nearest(p, squared);
    out.push_back(std::sqrt(static_cast<double>(squared)));
  }
}

// Shown frames against their truth: means over the frames with points, NaN without any.
struct AgainstTruth {
  double chamferMean = kNaN;
  double worstP95 = kNaN;
  double surfaceMean = kNaN;
  int frames = 0;
};

}  // namespace

Result<CloudDistance> chamferDistance(std::span<const Eigen::Vector3f> a,
                                      std::span<const Eigen::Vector3f> b) {
  if (a.empty() || b.empty()) {
    return Status(StatusCode::InvalidArgument, "a Chamfer distance needs points in both clouds");
  }
  std::vector<double> distances;
  distances.reserve(a.size() + b.size());
  nearestDistances(a, b, distances);
  nearestDistances(b, a, distances);
  double sum = 0.0;
  for (const double d : distances)
    sum += d;
  const double mean = sum / static_cast<double>(distances.size());
  return CloudDistance{.mean = mean, .p95 = percentile(std::move(distances), 0.95)};
}

double meanSurfaceDistance(std::span<const Eigen::Vector3f> points,
                           std::span<const BodyPrimitive> body) {
  if (points.empty() || body.empty()) return kNaN;
  double sum = 0.0;
  for (const Eigen::Vector3f& p : points) {
    double nearest = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d q = p.cast<double>();
    for (const BodyPrimitive& primitive : body)
      nearest = std::min(nearest, std::abs(primitive.signedDistance(q)));
    sum += nearest;
  }
  return sum / static_cast<double>(points.size());
}

namespace {

Result<AgainstTruth> againstTruth(std::span<const std::int64_t> frames,
                                  const std::vector<WalkCloudFrame>& shown,
                                  const TruthSource& truth) {
  double chamfer = 0.0, worst = 0.0, surface = 0.0;
  AgainstTruth out;
  for (const std::int64_t t : frames) {
    auto at = truth(t);
    if (!at) return at.status();
    const auto& points = shown[static_cast<std::size_t>(t)].points;
    auto d = chamferDistance(points, at->cloud);
    if (!d) continue;
    chamfer += d->mean;
    worst = std::max(worst, d->p95);
    surface += meanSurfaceDistance(points, at->body);
    ++out.frames;
  }
  if (out.frames > 0) {
    out.chamferMean = chamfer / out.frames;
    out.worstP95 = worst;
    out.surfaceMean = surface / out.frames;
  }
  return out;
}

}  // namespace

Result<WalkCloudMeasures> measureWalkClouds(const WalkCloudAnimation& animation,
                                            const TruthSource& truth,
                                            const WalkCloudMeasureOptions& options,
                                            const ProgressReporter& progress) {
  if (options.withinClipStride < 1 || options.capturedTruthFrames < 0) {
    return Status(StatusCode::InvalidArgument, "bad walk measure options");
  }
  const std::int64_t frames = animation.frameCount();
  // Which frames each measure needs.
  struct SeamRun {
    std::int64_t first = 0, last = 0;  // shown frames measured against the truth
  };
  std::vector<SeamRun> runs;
  std::vector<char> inSeam(static_cast<std::size_t>(frames), 0);
  for (const StitchedSeam& seam : animation.seams()) {
    const int n = std::max(seam.replacedEachSide, 1);
    SeamRun run{std::max<std::int64_t>(seam.frame - n + 1, 0),
                std::min<std::int64_t>(seam.frame + n, frames - 1)};
    runs.push_back(run);
    for (std::int64_t t = std::max<std::int64_t>(run.first - 1, 0);
         t <= std::min(run.last + 1, frames - 1); ++t)
      inSeam[static_cast<std::size_t>(t)] = 1;
  }
  std::vector<std::int64_t> withinPairs;
  for (std::int64_t t = 0; t + 1 < frames; t += options.withinClipStride) {
    const WalkFramePlan& a = animation.plan(t);
    const WalkFramePlan& b = animation.plan(t + 1);
    if (inSeam[static_cast<std::size_t>(t)] || inSeam[static_cast<std::size_t>(t) + 1]) continue;
    if (a.clip != b.clip || b.frame != a.frame + 1) continue;
    withinPairs.push_back(t);
  }
  std::vector<std::int64_t> truthFrames;
  if (truth) {
    std::vector<std::int64_t> outside;
    for (std::int64_t t = 0; t < frames; ++t) {
      if (!inSeam[static_cast<std::size_t>(t)]) outside.push_back(t);
    }
    const std::size_t want =
        std::min(outside.size(), static_cast<std::size_t>(options.capturedTruthFrames));
    for (std::size_t i = 0; i < want; ++i)
      truthFrames.push_back(outside[i * outside.size() / want]);
  }
  std::set<std::int64_t> needed;
  for (const std::int64_t t : withinPairs) {
    needed.insert(t);
    needed.insert(t + 1);
  }
  for (const SeamRun& run : runs) {
    for (std::int64_t t = std::max<std::int64_t>(run.first - 1, 0);
         t <= std::min(run.last + 1, frames - 1); ++t)
      needed.insert(t);
  }
  needed.insert(truthFrames.begin(), truthFrames.end());
  const std::vector<std::int64_t> order(needed.begin(), needed.end());
  std::vector<WalkCloudFrame> shown(static_cast<std::size_t>(frames));
  std::int64_t done = 0;
#pragma omp parallel for schedule(dynamic, 4)
  for (std::size_t i = 0; i < order.size(); ++i) {
    animation.render(order[i], shown[static_cast<std::size_t>(order[i])]);
#pragma omp critical(segue_walk_measure_progress)
    {
      ++done;
      if (done % 32 == 0) {
        progress.report(0.6 * static_cast<double>(done) / static_cast<double>(order.size()),
                        "posing the walk's clouds");
      }
    }
  }
  if (progress.cancelled()) return Status(StatusCode::Cancelled, "measuring cancelled");

  WalkCloudMeasures measures;
  for (std::int64_t t = 0; t < frames; ++t) {
    const WalkFrameKind kind = shown[static_cast<std::size_t>(t)].kind;
    if (needed.count(t) != 0 && (kind == WalkFrameKind::Held || kind == WalkFrameKind::Empty))
      ++measures.heldFrames;
  }
  const auto jump = [&](std::int64_t t) {
    const auto& a = shown[static_cast<std::size_t>(t)].points;
    const auto& b = shown[static_cast<std::size_t>(t) + 1].points;
    auto d = chamferDistance(a, b);
    return d ? d->mean : kNaN;
  };
  measures.withinClipJumps.resize(withinPairs.size());
#pragma omp parallel for schedule(dynamic, 4)
  for (std::size_t i = 0; i < withinPairs.size(); ++i)
    measures.withinClipJumps[i] = jump(withinPairs[i]);
  std::erase_if(measures.withinClipJumps, [](double d) { return std::isnan(d); });
  measures.withinClipMedian = percentile(measures.withinClipJumps, 0.5);
  measures.withinClipP95 = percentile(measures.withinClipJumps, 0.95);
  progress.report(0.75, "measuring seam jumps");

  measures.seams.resize(runs.size());
  for (std::size_t s = 0; s < runs.size(); ++s) {
    const StitchedSeam& seam = animation.seams()[s];
    SeamCloudMeasure& m = measures.seams[s];
    m.seam = static_cast<int>(s);
    m.frame = seam.frame;
    m.jumpAtSeam = seam.frame + 1 < frames ? jump(seam.frame) : kNaN;
    m.jump = 0.0;
    for (std::int64_t t = std::max<std::int64_t>(runs[s].first - 1, 0);
         t <= std::min(runs[s].last, frames - 2); ++t) {
      const double d = jump(t);
      if (!std::isnan(d)) m.jump = std::max(m.jump, d);
    }
    m.truthMean = kNaN;
    m.truthP95 = kNaN;
    m.surfaceMean = kNaN;
    if (!truth) continue;
    std::vector<std::int64_t> run;
    for (std::int64_t t = runs[s].first; t <= runs[s].last; ++t)
      run.push_back(t);
    auto against = againstTruth(run, shown, truth);
    if (!against) return against.status();
    m.truthMean = against->chamferMean;
    m.truthP95 = against->worstP95;
    m.surfaceMean = against->surfaceMean;
    m.framesMeasured = against->frames;
    progress.report(0.75 + 0.2 * static_cast<double>(s + 1) / static_cast<double>(runs.size()),
                    "measuring seams against the truth");
  }
  measures.capturedTruthMean = kNaN;
  measures.capturedSurfaceMean = kNaN;
  if (truth && !truthFrames.empty()) {
    auto against = againstTruth(truthFrames, shown, truth);
    if (!against) return against.status();
    measures.capturedTruthMean = against->chamferMean;
    measures.capturedSurfaceMean = against->surfaceMean;
  }
  progress.report(1.0, "measured");
  return measures;
}

SyntheticBodyClouds::SyntheticBodyClouds(BodyModel body, Intrinsics intrinsics,
                                         double voxelLeafMetres)
    : body_(std::move(body)), intrinsics_(intrinsics), leaf_(voxelLeafMetres) {}

Result<TruthAt> SyntheticBodyClouds::truthAt(std::span<const Eigen::Vector3f> joints) const {
  if (joints.size() != static_cast<std::size_t>(SynthJoint::Count)) {
    return Status(StatusCode::InvalidArgument,
                  "the synthetic body is posed by the 20 Kinect v1 joints, got " +
                      std::to_string(joints.size()));
  }
  TruthAt truth;
  std::vector<BodyPrimitive>& primitives = truth.body;
  bodyPrimitives(body_, joints, primitives);
  const RenderScene scene{.body = primitives, .planes = {}};
  DepthNoiseParameters exact;
  exact.enabled = false;
  RenderWorkspace workspace;
  DepthFrame depth;
  renderDepth(intrinsics_, scene, exact, 0, 0, workspace, depth);
  std::vector<Eigen::Vector3f> points = depthToCloud(depth);
  if (leaf_ <= 0.0 || points.empty()) {
    truth.cloud = std::move(points);
    return truth;
  }
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points)
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud);
  const auto leaf = static_cast<float>(leaf_);
  grid.setLeafSize(leaf, leaf, leaf);
  pcl::PointCloud<pcl::PointXYZ> filtered;
  grid.filter(filtered);
  truth.cloud.reserve(filtered.size());
  for (const pcl::PointXYZ& p : filtered)
    truth.cloud.emplace_back(p.x, p.y, p.z);
  return truth;
}

}  // namespace segue
