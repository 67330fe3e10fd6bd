#include "similarity/SimilarityJob.h"

#include <optional>

#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SimilarityMatrix.h"
#include "segue/analysis/SimilarityOverview.h"

namespace segue::app {

const SkeletonTrack* similarityTrack(const Capture& capture, TrackRole role) {
  if (const SkeletonTrack* track = capture.track(role)) return track;
  if (const SkeletonTrack* sensor = capture.track(TrackRole::Sensor)) return sensor;
  return capture.tracks().empty() ? nullptr : &capture.tracks().front();
}

namespace {

Status cancelledStatus() {
  return Status(StatusCode::Cancelled, "similarity cancelled");
}

}  // namespace

SimilarityResult computeSimilarity(const Capture& a, const Capture& b, bool same,
                                   const SimilarityRequest& request,
                                   const ProgressReporter& progress) {
  SimilarityResult result;
  const SkeletonTrack* trackA =
      request.trackA ? request.trackA.get() : similarityTrack(a, request.role);
  const SkeletonTrack* trackB =
      request.trackB ? request.trackB.get() : similarityTrack(b, request.role);
  if (trackA == nullptr || trackB == nullptr) {
    result.status = Status(StatusCode::InvalidArgument, "a clip has no skeleton track",
                           {.file = trackA == nullptr ? a.name() : b.name()});
    return result;
  }
  result.roleUsed = trackA->role();
  progress.report(0.0, "extracting pose features");
  Result<PoseFeatures> featuresA = PoseFeatures::extract(*trackA, request.features);
  if (!featuresA) {
    result.status = featuresA.status();
    return result;
  }
  std::optional<Result<PoseFeatures>> featuresB;
  if (!same) {
    featuresB.emplace(PoseFeatures::extract(*trackB, request.features));
    if (!*featuresB) {
      result.status = featuresB->status();
      return result;
    }
  }
  const PoseFeatures& fa = *featuresA;
  const PoseFeatures& fb = same ? fa : featuresB->value();  // one object: self-similarity
  result.frameRows = fa.frameCount();
  result.frameCols = fb.frameCount();
  result.window = request.window;
  result.fps = a.fps();

  SimilarityOptions options;
  options.window = request.window;
  const bool whole =
      result.frameRows <= request.maxDisplayCells && result.frameCols <= request.maxDisplayCells;
  if (whole) {
    Result<SimilarityMatrix> matrix =
        computeSimilarityMatrix(fa, fb, options, progress.stage(0.0, 0.7));
    if (!matrix) {
      result.status = matrix.status();
      return result;
    }
    result.rows = matrix->rows();
    result.cols = matrix->cols();
    result.values = std::move(matrix->values());
  } else {
    Result<SimilarityOverview> overview = computeSimilarityOverview(
        fa, fb, options, request.maxDisplayCells, progress.stage(0.0, 0.7));
    if (!overview) {
      result.status = overview.status();
      return result;
    }
    result.rows = overview->cellRows();
    result.cols = overview->cellCols();
    result.blockRows = overview->blockRows();
    result.blockCols = overview->blockCols();
    result.values = overview->values();
  }
  if (progress.cancelled()) {
    result.status = cancelledStatus();
    return result;
  }

  if (same) {
    SelfLoopOptions loopOptions;
    loopOptions.window = request.window;
    loopOptions.threshold = request.selfLoopThreshold;
    loopOptions.minLoopSeconds = request.minLoopSeconds;
    loopOptions.rule = request.selfLoopRule;
    loopOptions.maxPeriodSeconds = request.maxPeriodSeconds;
    Result<SelfLoop> loop = detectSelfLoop(fa, a.fps(), loopOptions, progress.stage(0.7, 1.0));
    if (loop) {
      result.selfLoop = *loop;
    } else {
      result.selfLoopStatus = loop.status();
    }
  } else {
    TransitionOptions transitionOptions;
    transitionOptions.window = request.window;
    transitionOptions.threshold = request.transitionThreshold;
    transitionOptions.mode = TransitionMode::AllLocalMinima;
    transitionOptions.neighbourhoodRadius = 5;
    transitionOptions.maxEdgesPerPair = request.maxTransitionMarks;
    Result<std::vector<TransitionCandidate>> candidates =
        findTransitionCandidates(fa, fb, transitionOptions, progress.stage(0.7, 1.0));
    if (!candidates) {
      result.status = candidates.status();
      return result;
    }
    result.transitions = std::move(*candidates);
  }
  if (progress.cancelled()) result.status = cancelledStatus();
  progress.report(1.0, "similarity done");
  return result;
}

}  // namespace segue::app
