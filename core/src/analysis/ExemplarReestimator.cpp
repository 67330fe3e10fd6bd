#include "segue/analysis/ExemplarReestimator.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "ExemplarSearch.h"
#include "ReestimationTruth.h"

namespace segue {
namespace {

// Frames with nothing to fit: no person points, or points dropped as a segmentation glitch.
bool withoutPoints(FitProblem problem) {
  return problem == FitProblem::NoPoints || problem == FitProblem::ImplausibleSegmentation;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct PoolMember {
  int capture = 0;
  std::int64_t frame = 0;
};

// A failing frame that has points to fit.
struct Query {
  int capture = 0;
  std::int64_t frame = 0;
  int pool = 0;
};

bool completeSkeleton(const SkeletonTrack& track, std::int64_t frame) {
  const auto positions = track.positions(frame);
  const auto states = track.states(frame);
  for (std::size_t j = 0; j < positions.size(); ++j) {
    if (states[j] == TrackingState::NotTracked || !positions[j].allFinite()) return false;
  }
  return true;
}

Eigen::Vector3f centroid(PointSetView points) {
  double sx = 0, sy = 0, sz = 0;
  for (std::size_t i = 0; i < points.size; ++i) {
    sx += points.x[i];
    sy += points.y[i];
    sz += points.z[i];
  }
  const auto n = static_cast<double>(std::max<std::size_t>(points.size, 1));
  return {static_cast<float>(sx / n), static_cast<float>(sy / n), static_cast<float>(sz / n)};
}

// The query's points as scored: shifted to their centroid when aligning (the pool's
// skeletons are shifted likewise), else the caller's arrays unchanged.
PointSetView queryPoints(PointSetView cloud, bool align, const Eigen::Vector3f& centre,
                         PointSet& buffer) {
  if (!align) return cloud;
  buffer.x.resize(cloud.size);
  buffer.y.resize(cloud.size);
  buffer.z.resize(cloud.size);
  for (std::size_t i = 0; i < cloud.size; ++i) {
    buffer.x[i] = cloud.x[i] - centre.x();
    buffer.y[i] = cloud.y[i] - centre.y();
    buffer.z[i] = cloud.z[i] - centre.z();
  }
  return buffer.view();
}

}  // namespace

const char* toString(ExemplarPool pool) {
  return pool == ExemplarPool::Session ? "session" : "capture";
}
const char* toString(ExemplarSearch search) {
  return search == ExemplarSearch::BruteForce ? "brute-force" : "pruned";
}
const char* toString(FrameStatus status) {
  switch (status) {
    case FrameStatus::Valid:
      return "valid";
    case FrameStatus::Exemplar:
      return "exemplar";
    case FrameStatus::Reestimated:
      return "reestimated";
    case FrameStatus::Rejected:
      return "rejected";
    case FrameStatus::Refined:
      return "refined";
  }
  return "rejected";
}
const char* toString(RejectReason reason) {
  switch (reason) {
    case RejectReason::None:
      return "none";
    case RejectReason::NoPoints:
      return "no person points";
    case RejectReason::ImplausibleSegmentation:
      return "segmentation implausible";
    case RejectReason::NoExemplars:
      return "no exemplar in the pool";
    case RejectReason::AboveThreshold:
      return "best exemplar above the threshold";
  }
  return "none";
}

double CaptureReestimationSummary::fractionValidBefore() const {
  return frames == 0 ? kNaN : static_cast<double>(valid + exemplar) / static_cast<double>(frames);
}
double CaptureReestimationSummary::fractionValidAfter() const {
  return frames == 0 ? kNaN
                     : static_cast<double>(valid + exemplar + reestimated + refined) /
                           static_cast<double>(frames);
}
double CaptureReestimationSummary::fractionRejected() const {
  return frames == 0 ? kNaN : static_cast<double>(rejected) / static_cast<double>(frames);
}

Status ExemplarReestimatorOptions::validate() const {
  SEGUE_RETURN_IF_ERROR((FitOptions{measure, thresholdMetres}.validate()));
  for (double cell : {coarseCellMetres, fineCellMetres}) {
    if (!(std::isfinite(cell) && cell >= 0.005 && cell <= 10.0)) {
      return Status(StatusCode::InvalidArgument,
                    "bound cell edges must lie in 0.005..10 m, found " + std::to_string(cell));
    }
  }
  return Status::ok();
}

Status ExemplarReestimator::validate(std::span<const ReestimationInput> inputs) const {
  SEGUE_RETURN_IF_ERROR(options_.validate());
  if (inputs.empty()) return Status(StatusCode::InvalidArgument, "no capture to re-estimate");
  const JointSet* poolJoints = nullptr;
  for (const ReestimationInput& input : inputs) {
    const Location where{.file = input.captureName};
    if (input.sensor == nullptr) {
      return Status(StatusCode::InvalidArgument, "no sensor skeleton track", where);
    }
    const std::int64_t frames = input.sensor->frameCount();
    if (static_cast<std::int64_t>(input.clouds.size()) != frames) {
      return Status(StatusCode::InvalidArgument,
                    "sensor track has " + std::to_string(frames) + " frames but " +
                        std::to_string(input.clouds.size()) + " person point sets were given",
                    where);
    }
    if (input.truth != nullptr && input.truth->frameCount() != frames) {
      return Status(StatusCode::InvalidArgument,
                    "ground-truth track has " + std::to_string(input.truth->frameCount()) +
                        " frames, the sensor track " + std::to_string(frames),
                    where);
    }
    if (options_.pool == ExemplarPool::Session) {
      if (poolJoints == nullptr) poolJoints = &input.sensor->jointSet();
      if (!(input.sensor->jointSet() == *poolJoints)) {
        return Status(StatusCode::InvalidArgument,
                      "a session-wide exemplar pool needs one joint set: this capture uses '" +
                          input.sensor->jointSet().name() + "', an earlier one '" +
                          poolJoints->name() + "'",
                      where);
      }
    }
    for (std::int64_t f = 0; f < frames; ++f) {
      const PointSetView cloud = input.clouds[static_cast<std::size_t>(f)];
      for (std::size_t i = 0; i < cloud.size; ++i) {
        if (!(std::isfinite(cloud.x[i]) && std::isfinite(cloud.y[i]) &&
              std::isfinite(cloud.z[i]))) {
          return Status(StatusCode::InvalidArgument,
                        "person point " + std::to_string(i) + " is NaN or infinite",
                        Location{.file = input.captureName, .frame = f});
        }
      }
    }
  }
  return Status::ok();
}

namespace {

using Inputs = std::span<const ReestimationInput>;

// Step 1: every frame scored with its own sensor skeleton (and, when aligning, its points'
// centroid).
struct SensorFits {
  std::vector<std::vector<FrameFit>> fits;            // by capture, by frame
  std::vector<std::vector<Eigen::Vector3f>> centres;  // by capture, by frame; empty unless aligning
  const FrameFit& at(int capture, std::int64_t frame) const {
    return fits[static_cast<std::size_t>(capture)][static_cast<std::size_t>(frame)];
  }
  Eigen::Vector3f centre(int capture, std::int64_t frame) const {
    return centres[static_cast<std::size_t>(capture)].empty()
               ? Eigen::Vector3f::Zero()
               : centres[static_cast<std::size_t>(capture)][static_cast<std::size_t>(frame)];
  }
};

Result<SensorFits> scoreSensorSkeletons(Inputs inputs, const ExemplarReestimatorOptions& options) {
  SensorFits result;
  result.fits.resize(inputs.size());
  result.centres.resize(inputs.size());
  for (std::size_t c = 0; c < inputs.size(); ++c) {
    const ReestimationInput& input = inputs[c];
    auto fitted = fitTrack(*input.sensor, input.clouds, {options.measure, options.thresholdMetres});
    if (!fitted) return fitted.status();
    result.fits[c] = std::move(fitted).value();
    if (options.alignTranslation) {
      for (const PointSetView& cloud : input.clouds)
        result.centres[c].push_back(centroid(cloud));
    }
  }
  return result;
}

// Step 2: exemplar pools, in capture then frame order (the order ties are broken in).
struct ExemplarPools {
  std::vector<std::vector<PoolMember>> members;  // by pool
  std::vector<detail::ExemplarPoolLayout> layouts;
  std::vector<std::int64_t> candidates;  // by capture: frames that may serve as exemplars
  int poolOf(int capture) const { return layouts.size() == 1 ? 0 : capture; }
};

ExemplarPools buildPools(Inputs inputs, const SensorFits& fits,
                         const ExemplarReestimatorOptions& options) {
  const int captureCount = static_cast<int>(inputs.size());
  const int poolCount = options.pool == ExemplarPool::Session ? 1 : captureCount;
  ExemplarPools pools;
  pools.members.resize(static_cast<std::size_t>(poolCount));
  pools.candidates.assign(inputs.size(), 0);
  std::vector<std::vector<SkeletonGeometry>> geometries(static_cast<std::size_t>(poolCount));
  for (int c = 0; c < captureCount; ++c) {
    const ReestimationInput& input = inputs[static_cast<std::size_t>(c)];
    const auto pool = static_cast<std::size_t>(poolCount == 1 ? 0 : c);
    for (std::int64_t f = 0; f < input.sensor->frameCount(); ++f) {
      if (!fits.at(c, f).passes(options.thresholdMetres) || !completeSkeleton(*input.sensor, f)) {
        continue;
      }
      ++pools.candidates[static_cast<std::size_t>(c)];
      pools.members[pool].push_back({c, f});
      geometries[pool].push_back(SkeletonGeometry::fromPositions(
          input.sensor->jointSet(), input.sensor->positions(f), -fits.centre(c, f)));
    }
  }
  pools.layouts.reserve(static_cast<std::size_t>(poolCount));
  for (auto& g : geometries)
    pools.layouts.emplace_back(std::move(g), options.measure);
  return pools;
}

// Step 3: the failing frames that have points, and the best exemplar of each, searched in
// parallel in chunks of consecutive frames (the previous answer is a hint).
std::vector<Query> failingFrames(Inputs inputs, const SensorFits& fits, const ExemplarPools& pools,
                                 double threshold) {
  std::vector<Query> queries;
  for (int c = 0; c < static_cast<int>(inputs.size()); ++c) {
    for (std::int64_t f = 0; f < inputs[static_cast<std::size_t>(c)].sensor->frameCount(); ++f) {
      const FrameFit& fit = fits.at(c, f);
      if (fit.passes(threshold) || withoutPoints(fit.problem)) continue;
      queries.push_back({c, f, pools.poolOf(c)});
    }
  }
  return queries;
}

struct SearchRun {
  std::vector<detail::SearchOutcome> outcomes;  // by query
  detail::SearchCounters counters;
  double seconds = 0.0;
};

Result<SearchRun> searchExemplars(Inputs inputs, const SensorFits& fits, const ExemplarPools& pools,
                                  const std::vector<Query>& queries,
                                  const ExemplarReestimatorOptions& options,
                                  const ProgressReporter& progress) {
  SearchRun run;
  run.outcomes.resize(queries.size());
  const detail::PrunedSearchOptions pruned{options.coarseCellMetres, options.fineCellMetres};
  const bool bruteForce = options.search == ExemplarSearch::BruteForce;
  constexpr std::int64_t kChunk = 32;
  const auto queryCount = static_cast<std::int64_t>(queries.size());
  const std::int64_t chunks = (queryCount + kChunk - 1) / kChunk;
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> cancelled{false};
  const auto started = std::chrono::steady_clock::now();
#pragma omp parallel
  {
    detail::SearchScratch scratch;
    detail::SearchCounters counters;
    PointSet buffer;
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t chunk = 0; chunk < chunks; ++chunk) {
      if (cancelled.load(std::memory_order_relaxed)) continue;
      std::int64_t hint = -1;
      const std::int64_t end = std::min(queryCount, (chunk + 1) * kChunk);
      for (std::int64_t q = chunk * kChunk; q < end; ++q) {
        const Query& query = queries[static_cast<std::size_t>(q)];
        const PointSetView cloud = inputs[static_cast<std::size_t>(query.capture)]
                                       .clouds[static_cast<std::size_t>(query.frame)];
        const PointSetView points = queryPoints(cloud, options.alignTranslation,
                                                fits.centre(query.capture, query.frame), buffer);
        const auto& pool = pools.layouts[static_cast<std::size_t>(query.pool)];
        if (q > chunk * kChunk && queries[static_cast<std::size_t>(q - 1)].pool != query.pool)
          hint = -1;
        auto& outcome = run.outcomes[static_cast<std::size_t>(q)];
        outcome = bruteForce ? detail::searchBruteForce(points, pool)
                             : detail::searchPruned(points, pool, pruned, hint, scratch, counters);
        hint = outcome.exemplar;
      }
      const std::int64_t finished = done.fetch_add(end - chunk * kChunk) + (end - chunk * kChunk);
      if (progress.cancelled()) cancelled.store(true, std::memory_order_relaxed);
      if (omp_get_thread_num() == 0) {
        progress.report(
            0.05 + 0.9 * static_cast<double>(finished) / static_cast<double>(queryCount),
            "searched " + std::to_string(finished) + " of " + std::to_string(queryCount) +
                " failing frames");
      }
    }
#pragma omp critical(segueReestimationCounters)
    {
      run.counters.coarseBounds += counters.coarseBounds;
      run.counters.fineBounds += counters.fineBounds;
      run.counters.exactScores += counters.exactScores;
      run.counters.abandonedScores += counters.abandonedScores;
    }
  }
  if (cancelled.load()) return Status(StatusCode::Cancelled, "re-estimation cancelled");
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return run;
}

ReestimationSearchStatistics searchStatistics(const SearchRun& run, const ExemplarPools& pools,
                                              const std::vector<Query>& queries, bool bruteForce) {
  ReestimationSearchStatistics statistics;
  statistics.queries = static_cast<std::int64_t>(queries.size());
  for (const Query& query : queries)
    statistics.poolPairs += pools.layouts[static_cast<std::size_t>(query.pool)].size();
  statistics.coarseBounds = run.counters.coarseBounds;
  statistics.fineBounds = run.counters.fineBounds;
  statistics.exactScores = bruteForce ? statistics.poolPairs : run.counters.exactScores;
  statistics.abandonedScores = run.counters.abandonedScores;
  statistics.searchSeconds = run.seconds;
  return statistics;
}

// Step 4a: each frame's status from its own fit (Valid, or Rejected with why).
CaptureReestimation ownStatuses(const ReestimationInput& input, int capture, const SensorFits& fits,
                                double threshold) {
  CaptureReestimation result{
      .captureName = input.captureName,
      .track = SkeletonTrack("reestimated", TrackRole::Reestimated, input.sensor->jointSetPtr())};
  result.frames.resize(static_cast<std::size_t>(input.sensor->frameCount()));
  for (std::int64_t f = 0; f < input.sensor->frameCount(); ++f) {
    const FrameFit& fit = fits.at(capture, f);
    FrameReestimation& frame = result.frames[static_cast<std::size_t>(f)];
    frame.sensorProblem = fit.problem;
    frame.fitBefore = fit.distance;
    frame.fitAfter = fit.distance;
    if (fit.passes(threshold)) {
      frame.status = FrameStatus::Valid;
      continue;
    }
    frame.status = FrameStatus::Rejected;
    frame.reason = fit.problem == FitProblem::ImplausibleSegmentation
                       ? RejectReason::ImplausibleSegmentation
                   : fit.problem == FitProblem::NoPoints ? RejectReason::NoPoints
                                                         : RejectReason::NoExemplars;
    if (withoutPoints(fit.problem)) frame.fitAfter = kNaN;
  }
  return result;
}

// Step 4b: each searched frame takes its best exemplar when that passes.
void applyExemplars(Inputs inputs, const ExemplarPools& pools, const std::vector<Query>& queries,
                    const SearchRun& run, double threshold,
                    std::vector<CaptureReestimation>& captures) {
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Query& query = queries[q];
    const detail::SearchOutcome& outcome = run.outcomes[q];
    if (outcome.exemplar < 0) continue;  // empty pool: stays NoExemplars
    const PoolMember& member = pools.members[static_cast<std::size_t>(query.pool)]
                                            [static_cast<std::size_t>(outcome.exemplar)];
    auto& frame = captures[static_cast<std::size_t>(query.capture)]
                      .frames[static_cast<std::size_t>(query.frame)];
    const auto points = inputs[static_cast<std::size_t>(query.capture)]
                            .clouds[static_cast<std::size_t>(query.frame)]
                            .size;
    frame.fitAfter = outcome.sum / static_cast<double>(points);
    frame.exemplarCapture = member.capture;
    frame.exemplarFrame = member.frame;
    if (frame.fitAfter <= threshold) {
      frame.status = FrameStatus::Reestimated;
      frame.reason = RejectReason::None;
      captures[static_cast<std::size_t>(member.capture)]
          .frames[static_cast<std::size_t>(member.frame)]
          .status = FrameStatus::Exemplar;
    } else {
      frame.reason = RejectReason::AboveThreshold;
    }
  }
}

// Step 4c: the counts of a capture's statuses and problems.
}  // namespace

CaptureReestimationSummary summariseReestimation(std::span<const FrameReestimation> frames,
                                                 std::int64_t exemplarCandidates) {
  CaptureReestimationSummary summary;
  summary.frames = static_cast<std::int64_t>(frames.size());
  summary.exemplarCandidates = exemplarCandidates;
  for (const FrameReestimation& frame : frames) {
    switch (frame.status) {
      case FrameStatus::Valid:
        ++summary.valid;
        break;
      case FrameStatus::Exemplar:
        ++summary.exemplar;
        break;
      case FrameStatus::Reestimated:
        ++summary.reestimated;
        break;
      case FrameStatus::Rejected:
        ++summary.rejected;
        break;
      case FrameStatus::Refined:
        ++summary.refined;
        break;
    }
    if (withoutPoints(frame.sensorProblem)) ++summary.noPoints;
    if (frame.sensorProblem == FitProblem::ImplausibleSegmentation) {
      ++summary.implausibleSegmentation;
    }
    if (frame.sensorProblem == FitProblem::NoUsableJoints) ++summary.noSensorSkeleton;
  }
  return summary;
}

Result<ReestimationResult> ExemplarReestimator::run(std::span<const ReestimationInput> inputs,
                                                    const ProgressReporter& progress) const {
  SEGUE_RETURN_IF_ERROR(validate(inputs));
  auto fits = scoreSensorSkeletons(inputs, options_);
  if (!fits) return fits.status();
  progress.report(0.05, "scored the sensor skeletons");
  if (progress.cancelled()) return Status(StatusCode::Cancelled, "re-estimation cancelled");

  const ExemplarPools pools = buildPools(inputs, *fits, options_);
  const std::vector<Query> queries = failingFrames(inputs, *fits, pools, options_.thresholdMetres);
  auto search = searchExemplars(inputs, *fits, pools, queries, options_, progress);
  if (!search) return search.status();

  ReestimationResult result;
  result.options = options_;
  result.search =
      searchStatistics(*search, pools, queries, options_.search == ExemplarSearch::BruteForce);
  for (int c = 0; c < static_cast<int>(inputs.size()); ++c) {
    result.captures.push_back(
        ownStatuses(inputs[static_cast<std::size_t>(c)], c, *fits, options_.thresholdMetres));
  }
  applyExemplars(inputs, pools, queries, *search, options_.thresholdMetres, result.captures);
  for (int c = 0; c < static_cast<int>(inputs.size()); ++c) {
    const ReestimationInput& input = inputs[static_cast<std::size_t>(c)];
    auto& capture = result.captures[static_cast<std::size_t>(c)];
    capture.track = detail::buildReestimatedTrack(c, inputs, capture.frames,
                                                  options_.alignTranslation, fits->centres);
    capture.summary =
        summariseReestimation(capture.frames, pools.candidates[static_cast<std::size_t>(c)]);
    if (input.truth != nullptr) {
      capture.truth = compareWithTruth(*input.sensor, capture.track, *input.truth, capture.frames);
    }
  }
  progress.report(1.0, "re-estimation done");
  return result;
}

}  // namespace segue
