// Transition edges between every ordered pair of clips, streamed through the tiled DistMotion.

#include "segue/analysis/TransitionEdges.h"

#include <algorithm>
#include <string>
#include <tuple>

namespace segue {
namespace {

Status prefixed(const Status& status, const std::string& prefix) {
  return Status(status.code(), prefix + status.message(), status.where());
}

}  // namespace

Result<std::vector<TransitionCandidate>> findTransitionCandidates(
    const PoseFeatures& a, const PoseFeatures& b, const TransitionOptions& options,
    const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  SEGUE_RETURN_IF_ERROR(validateDistMotionInputs(a, b, options.window));

  const SimilarityOptions similarity{.window = options.window, .tileSize = options.tileSize};
  TransitionCandidateSearch search(a.frameCount(), b.frameCount(), options);
  SEGUE_RETURN_IF_ERROR(visitSimilarityTiles(
      a, b, similarity, /*selfSimilarity=*/false,
      [&search](const SimilarityTile& tile) { search.consume(tile); }, progress));
  if (progress.cancelled()) return Status(StatusCode::Cancelled, "transition search cancelled");
  return search.finish();
}

Result<std::vector<TransitionEdge>> findTransitionEdges(std::span<const PoseFeatures> clips,
                                                        const TransitionOptions& options,
                                                        const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  // Every clip checked up front, so that no pair is computed before a bad clip is found.
  for (const PoseFeatures& clip : clips) {
    SEGUE_RETURN_IF_ERROR(validateDistMotionInputs(clips.front(), clip, options.window));
  }

  // Progress weighted by the pairs' field sizes.
  double totalWork = 0.0;
  for (std::size_t a = 0; a < clips.size(); ++a) {
    for (std::size_t b = a + 1; b < clips.size(); ++b) {
      totalWork +=
          static_cast<double>(clips[a].frameCount()) * static_cast<double>(clips[b].frameCount());
    }
  }
  double doneWork = 0.0;

  std::vector<TransitionEdge> edges;
  for (std::size_t a = 0; a < clips.size(); ++a) {
    for (std::size_t b = a + 1; b < clips.size(); ++b) {
      if (progress.cancelled()) return Status(StatusCode::Cancelled, "transition search cancelled");
      const double pairWork =
          static_cast<double>(clips[a].frameCount()) * static_cast<double>(clips[b].frameCount());
      const std::string label =
          "transitions between '" + clips[a].name() + "' and '" + clips[b].name() + "'";
      const ProgressReporter pairProgress(
          [&progress, doneWork, pairWork, totalWork, label](double fraction, std::string_view) {
            progress.report((doneWork + fraction * pairWork) / totalWork, label);
          },
          progress.token());
      auto found = findTransitionCandidates(clips[a], clips[b], options, pairProgress);
      if (!found)
        return prefixed(found.status(),
                        "clips " + std::to_string(a) + " and " + std::to_string(b) + ": ");
      doneWork += pairWork;
      progress.report(doneWork / totalWork, label);
      for (const TransitionCandidate& candidate : *found) {
        const int clipA = static_cast<int>(a);
        const int clipB = static_cast<int>(b);
        edges.push_back({clipA, candidate.row, clipB, candidate.col, candidate.cost});
        edges.push_back({clipB, candidate.col, clipA, candidate.row, candidate.cost});
      }
    }
  }
  std::sort(edges.begin(), edges.end(), [](const TransitionEdge& x, const TransitionEdge& y) {
    return std::tie(x.sourceClip, x.targetClip, x.cost, x.sourceFrame, x.targetFrame) <
           std::tie(y.sourceClip, y.targetClip, y.cost, y.sourceFrame, y.targetFrame);
  });
  return edges;
}

}  // namespace segue
