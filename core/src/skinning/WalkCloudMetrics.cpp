#include "segue/skinning/WalkCloudMetrics.h"

#include <pcl/filters/voxel_grid.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <span>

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

// One shown frame against its truth.
struct TruthMeasure {
  Status status = Status::ok();  // the truth's, when it could not be had
  bool measured = false;         // false for a frame without points
  double chamferMean = 0.0, chamferP95 = 0.0, surface = 0.0;
};

TruthMeasure measureAgainstTruth(const WalkCloudAnimation& animation, const TruthSource& truth,
                                 std::int64_t t, WalkCloudFrame& shown) {
  TruthMeasure out;
  auto at = truth(t);
  if (!at) {
    out.status = at.status();
    return out;
  }
  animation.render(t, shown);
  auto d = chamferDistance(shown.points, at->cloud);
  if (!d) return out;
  out.measured = true;
  out.chamferMean = d->mean;
  out.chamferP95 = d->p95;
  out.surface = meanSurfaceDistance(shown.points, at->body);
  return out;
}

// Frames' truth measures pooled in frame order (so the sums do not depend on the threads).
Result<AgainstTruth> pooled(std::span<const TruthMeasure> frames) {
  double chamfer = 0.0, worst = 0.0, surface = 0.0;
  AgainstTruth out;
  for (const TruthMeasure& m : frames) {
    if (!m.status) return m.status;
    if (!m.measured) continue;
    chamfer += m.chamferMean;
    worst = std::max(worst, m.chamferP95);
    surface += m.surface;
    ++out.frames;
  }
  if (out.frames > 0) {
    out.chamferMean = chamfer / out.frames;
    out.worstP95 = worst;
    out.surfaceMean = surface / out.frames;
  }
  return out;
}

// The mean nearest-neighbour distance between walk frames t and t + 1, NaN where one is empty.
double jumpAfter(const WalkCloudAnimation& animation, std::int64_t t, WalkCloudFrame& a,
                 WalkCloudFrame& b) {
  animation.render(t, a);
  animation.render(t + 1, b);
  auto d = chamferDistance(a.points, b.points);
  return d ? d->mean : kNaN;
}

// The shown frames one seam's measures read.
struct SeamRun {
  std::int64_t first = 0, last = 0;  // measured against the truth
  std::int64_t firstPair = 0;        // jumps from frame firstPair + k to the next, k < pairs
  std::int64_t pairs = 0;
};

}  // namespace

// Every jump renders its own two frames, and every truth frame its own, where it is measured:
// memory holds two frames a thread, however long the walk (pairs at the within-clip stride share
// no frames; a seam's frames are posed once for each jump they take part in, which costs little
// beside the jump's nearest-neighbour search).
Result<WalkCloudMeasures> measureWalkClouds(const WalkCloudAnimation& animation,
                                            const TruthSource& truth,
                                            const WalkCloudMeasureOptions& options,
                                            const ProgressReporter& progress) {
  if (options.withinClipStride < 1 || options.capturedTruthFrames < 0) {
    return Status(StatusCode::InvalidArgument, "bad walk measure options");
  }
  const std::int64_t frames = animation.frameCount();
  // Which frames each measure needs.
  std::vector<SeamRun> runs;
  std::vector<char> inSeam(static_cast<std::size_t>(frames), 0);
  for (const StitchedSeam& seam : animation.seams()) {
    const int n = std::max(seam.replacedEachSide, 1);
    SeamRun run{.first = std::max<std::int64_t>(seam.frame - n + 1, 0),
                .last = std::min<std::int64_t>(seam.frame + n, frames - 1)};
    run.firstPair = std::max<std::int64_t>(run.first - 1, 0);
    run.pairs = std::max<std::int64_t>(std::min(run.last, frames - 2) - run.firstPair + 1, 0);
    runs.push_back(run);
    for (std::int64_t t = run.firstPair; t <= std::min(run.last + 1, frames - 1); ++t)
      inSeam[static_cast<std::size_t>(t)] = 1;
  }
  std::vector<char> needed(inSeam);
  // Jumps: the within-clip pairs first, then each seam's run.
  std::vector<std::int64_t> pairs;
  for (std::int64_t t = 0; t + 1 < frames; t += options.withinClipStride) {
    const WalkFramePlan& a = animation.plan(t);
    const WalkFramePlan& b = animation.plan(t + 1);
    if (inSeam[static_cast<std::size_t>(t)] || inSeam[static_cast<std::size_t>(t) + 1]) continue;
    if (a.clip != b.clip || b.frame != a.frame + 1) continue;
    pairs.push_back(t);
    needed[static_cast<std::size_t>(t)] = needed[static_cast<std::size_t>(t) + 1] = 1;
  }
  const std::size_t withinPairs = pairs.size();
  for (const SeamRun& run : runs) {
    for (std::int64_t k = 0; k < run.pairs; ++k)
      pairs.push_back(run.firstPair + k);
  }
  // Truth frames: each seam's run, then captured frames spread over the walk.
  std::vector<std::int64_t> truthFrames;
  std::size_t seamTruthFrames = 0;
  if (truth) {
    for (const SeamRun& run : runs) {
      for (std::int64_t t = run.first; t <= run.last; ++t)
        truthFrames.push_back(t);
    }
    seamTruthFrames = truthFrames.size();
    std::vector<std::int64_t> outside;
    for (std::int64_t t = 0; t < frames; ++t) {
      if (!inSeam[static_cast<std::size_t>(t)]) outside.push_back(t);
    }
    const std::size_t want =
        std::min(outside.size(), static_cast<std::size_t>(options.capturedTruthFrames));
    for (std::size_t i = 0; i < want; ++i) {
      const std::int64_t t = outside[i * outside.size() / want];
      truthFrames.push_back(t);
      needed[static_cast<std::size_t>(t)] = 1;
    }
  }

  WalkCloudMeasures measures;
  // A frame that cannot be shown is held (or empty) in its render.
  for (std::int64_t t = 0; t < frames; ++t) {
    if (needed[static_cast<std::size_t>(t)] && !animation.canShow(t)) ++measures.heldFrames;
  }

  // A truth frame costs about two jumps (the truth's render, then one nearest-neighbour search
  // each way and the surface distance).
  const double work = static_cast<double>(pairs.size() + 2 * truthFrames.size());
  std::int64_t done = 0;
  std::atomic<bool> cancelled = false;
  const auto finished = [&](std::int64_t units, const char* message) {
    if (progress.cancelled()) cancelled = true;
#pragma omp critical(segue_walk_measure_progress)
    {
      const std::int64_t before = done;
      done += units;
      if (done / 32 != before / 32) progress.report(static_cast<double>(done) / work, message);
    }
  };

  std::vector<double> jumps(pairs.size(), kNaN);
#pragma omp parallel
  {
    WalkCloudFrame a, b;
#pragma omp for schedule(dynamic, 4)
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (cancelled) continue;
      jumps[i] = jumpAfter(animation, pairs[i], a, b);
      finished(1, "measuring the walk's jumps between frames");
    }
  }
  std::vector<TruthMeasure> truths(truthFrames.size());
#pragma omp parallel
  {
    WalkCloudFrame shown;
#pragma omp for schedule(dynamic, 1)
    for (std::size_t i = 0; i < truthFrames.size(); ++i) {
      if (cancelled) continue;
      truths[i] = measureAgainstTruth(animation, truth, truthFrames[i], shown);
      finished(2, "measuring the walk against the truth");
    }
  }
  if (cancelled || progress.cancelled()) {
    return Status(StatusCode::Cancelled, "measuring cancelled");
  }

  measures.withinClipJumps.assign(jumps.begin(),
                                  jumps.begin() + static_cast<std::ptrdiff_t>(withinPairs));
  std::erase_if(measures.withinClipJumps, [](double d) { return std::isnan(d); });
  measures.withinClipMedian = percentile(measures.withinClipJumps, 0.5);
  measures.withinClipP95 = percentile(measures.withinClipJumps, 0.95);

  measures.seams.resize(runs.size());
  std::size_t pair = withinPairs, truthFrame = 0;
  for (std::size_t s = 0; s < runs.size(); ++s) {
    const StitchedSeam& seam = animation.seams()[s];
    const SeamRun& run = runs[s];
    SeamCloudMeasure& m = measures.seams[s];
    m.seam = static_cast<int>(s);
    m.frame = seam.frame;
    m.jumpAtSeam = kNaN;
    m.jump = 0.0;
    for (std::int64_t k = 0; k < run.pairs; ++k, ++pair) {
      const double d = jumps[pair];
      if (run.firstPair + k == seam.frame) m.jumpAtSeam = d;
      if (!std::isnan(d)) m.jump = std::max(m.jump, d);
    }
    m.truthMean = kNaN;
    m.truthP95 = kNaN;
    m.surfaceMean = kNaN;
    if (!truth) continue;
    const auto count = static_cast<std::size_t>(run.last - run.first + 1);
    auto against = pooled(std::span(truths).subspan(truthFrame, count));
    truthFrame += count;
    if (!against) return against.status();
    m.truthMean = against->chamferMean;
    m.truthP95 = against->worstP95;
    m.surfaceMean = against->surfaceMean;
    m.framesMeasured = against->frames;
  }
  measures.capturedTruthMean = kNaN;
  measures.capturedSurfaceMean = kNaN;
  if (truth && truthFrames.size() > seamTruthFrames) {
    auto against = pooled(std::span(truths).subspan(seamTruthFrames));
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
