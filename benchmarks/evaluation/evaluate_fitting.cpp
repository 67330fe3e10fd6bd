// Articulated fitting against ground truth: for every capture given (synthetic captures carry a
// truth track), the mean per-joint position error (MPJPE) of the sensor skeleton and of the
// fitted tracks (depth only; bones from the sensor), the share of frames tracked, and the fit's
// speed. Prints the tables of docs/fitting.md. Not run by ctest.
//
//   evaluate_fitting <capture folder | session file>...
//   SEGUE_FIT_REFINE=1 evaluate_fitting ...      the paper's re-estimation, then refined
//   SEGUE_FIT_TRUTH_PASS=1 evaluate_fitting ...  how often the true skeleton passes 0.1 m

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/fitting/ReestimationRefinement.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/session/Session.h"

namespace {

using namespace segue;

struct Error {
  double sum = 0.0;
  std::int64_t samples = 0;
  double mean() const { return samples > 0 ? sum / static_cast<double>(samples) : NAN; }
};

// Over frames where `track` has the joint (tracked or inferred).
Error mpjpe(const SkeletonTrack& track, const SkeletonTrack& truth) {
  Error error;
  const std::int64_t frames = std::min(track.frameCount(), truth.frameCount());
  for (std::int64_t f = 0; f < frames; ++f) {
    for (int j = 0; j < track.jointCount(); ++j) {
      if (track.states(f)[static_cast<std::size_t>(j)] == TrackingState::NotTracked) continue;
      error.sum += static_cast<double>((track.position(f, j) - truth.position(f, j)).norm());
      ++error.samples;
    }
  }
  return error;
}

int evaluate(const std::filesystem::path& folder, const std::string& name) {
  auto capture = openCapture(folder);
  if (!capture) {
    std::fprintf(stderr, "%s: %s\n", folder.c_str(), capture.status().message().c_str());
    return 1;
  }
  const SkeletonTrack* sensor = capture->track(TrackRole::Sensor);
  const SkeletonTrack* truth = capture->track(TrackRole::GroundTruth);
  if (sensor == nullptr || truth == nullptr || !capture->hasDepth()) {
    std::fprintf(stderr, "%s: needs depth, a sensor and a truth track\n", name.c_str());
    return 1;
  }
  PersonSegmenterOptions segmentation;
  const std::string key = segmentationKey(segmentation, sensor->name());
  auto clouds =
      loadOrSegmentCapture(*capture, *sensor, segmentation, personCloudCachePath(folder, key), {});
  if (!clouds) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), clouds.status().message().c_str());
    return 1;
  }
  const std::vector<PointSetView> views = pointSetViews(*clouds);
  if (std::getenv("SEGUE_FIT_REFINE") != nullptr) {
    const ReestimationInput input{name, sensor, views, truth};
    ReestimationResult result = ExemplarReestimator({}).run(std::span(&input, 1)).value();
    const CaptureReestimation exemplars = result.captures[0];
    const std::optional<Intrinsics> intrinsics = capture->depthSource()->intrinsics();
    const RefinementStatistics statistics =
        refineReestimation(std::span(&input, 1), std::span(&intrinsics, 1), {}, result).value();
    const CaptureReestimation& refined = result.captures[0];
    // Errors on the frames the exemplar method accepted, for both tracks, and on all frames.
    Error exemplarOnAccepted, refinedOnAccepted, refinedAll, sensorAll;
    for (std::int64_t f = 0; f < sensor->frameCount(); ++f) {
      const bool accepted =
          exemplars.frames[static_cast<std::size_t>(f)].status != FrameStatus::Rejected;
      for (int j = 0; j < sensor->jointCount(); ++j) {
        const double e = (refined.track.position(f, j) - truth->position(f, j)).norm();
        const double s0 = (sensor->position(f, j) - truth->position(f, j)).norm();
        if (refined.track.states(f)[static_cast<std::size_t>(j)] != TrackingState::NotTracked) {
          refinedAll.sum += e;
          ++refinedAll.samples;
        }
        sensorAll.sum += s0;
        ++sensorAll.samples;
        if (!accepted) continue;
        exemplarOnAccepted.sum += (exemplars.track.position(f, j) - truth->position(f, j)).norm();
        ++exemplarOnAccepted.samples;
        refinedOnAccepted.sum += e;
        ++refinedOnAccepted.samples;
      }
    }
    std::printf("| %s | %.1f %% | %.1f %% | %.1f %% | %.3f | %.3f | %.3f | %.3f | %.1f |\n",
                name.c_str(), 100.0 * exemplars.summary.fractionValidBefore(),
                100.0 * exemplars.summary.fractionValidAfter(),
                100.0 * refined.summary.fractionValidAfter(), sensorAll.mean(),
                exemplarOnAccepted.mean(), refinedOnAccepted.mean(), refinedAll.mean(),
                statistics.seconds);
    std::fflush(stdout);
    return 0;
  }
  if (std::getenv("SEGUE_FIT_TRUTH_PASS") != nullptr) {
    const auto fits = fitTrack(*truth, views, FitOptions{});
    std::int64_t pass = 0, defined = 0;
    double sum = 0;
    for (const FrameFit& fit : *fits) {
      if (fit.problem != FitProblem::None) continue;
      ++defined;
      sum += fit.distance;
      if (fit.passes(0.1)) ++pass;
    }
    std::printf(
        "%s: truth passes 0.1 m (nearest joint) on %.1f %% of %lld frames, mean fit %.3f m\n",
        name.c_str(), 100.0 * pass / std::max<std::int64_t>(defined, 1),
        static_cast<long long>(defined), sum / std::max<std::int64_t>(defined, 1));
    return 0;
  }
  std::printf("| %s | %lld | %.3f |", name.c_str(), static_cast<long long>(sensor->frameCount()),
              mpjpe(*sensor, *truth).mean());
  for (bool fromSensor : {false, true}) {
    SkeletonFittingOptions options;
    options.bonesFromSensor = fromSensor;
    SkeletonFitInput input{name, views, sensor->timestamps(), capture->depthSource()->intrinsics(),
                           fromSensor ? sensor : nullptr};
    auto fit = fitSkeletonTrack(input, options);
    if (!fit) {
      std::printf(" %s |", fit.status().message().c_str());
      continue;
    }
    const auto& s = fit->summary;
    if (std::getenv("SEGUE_FIT_JOINTS") != nullptr) {  // per-joint errors, for a closer look
      for (int j = 0; j < truth->jointCount(); ++j) {
        double sum = 0.0;
        for (std::int64_t f = 0; f < truth->frameCount(); ++f)
          sum += static_cast<double>((fit->track.position(f, j) - truth->position(f, j)).norm());
        std::printf(" %s %.3f", truth->jointSet().joint(j).name.c_str(),
                    sum / static_cast<double>(truth->frameCount()));
      }
      std::printf("\n");
    }
    std::printf(
        " %.3f | %.1f %% (%lld fresh) | %.2f m, girth %.2f | %.0f |",
        mpjpe(fit->track, *truth).mean(),
        100.0 * static_cast<double>(s.tracked + s.reinitialised) / static_cast<double>(s.frames),
        static_cast<long long>(s.reinitialised), s.heightMetres, s.girth, s.framesPerSecond());
  }
  std::printf("\n");
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: evaluate_fitting <capture folder | session file>...\n");
    return 2;
  }
  if (std::getenv("SEGUE_FIT_REFINE") != nullptr) {
    std::printf(
        "| capture | valid before | after exemplars | after refinement | sensor MPJPE m | "
        "exemplar MPJPE m (accepted) | refined MPJPE m (same frames) | refined MPJPE m "
        "(all) | refinement s |\n|---|---|---|---|---|---|---|---|---|\n");
  } else if (std::getenv("SEGUE_FIT_TRUTH_PASS") == nullptr) {
    std::printf(
        "| capture | frames | sensor MPJPE m | depth-only MPJPE m | tracked | build | "
        "frames/s | sensor-bones MPJPE m | tracked | build | frames/s |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n");
  }
  int failures = 0;
  for (int a = 1; a < argc; ++a) {
    const std::filesystem::path path = argv[a];
    if (auto sessionFile = findSessionFile(path)) {
      auto session = readSession(*sessionFile);
      if (!session) {
        std::fprintf(stderr, "%s\n", session.status().message().c_str());
        return 1;
      }
      for (const SessionCapture& entry : session->captures())
        failures += evaluate(session->resolve(entry.path), entry.name);
    } else {
      failures += evaluate(path, path.filename().string());
    }
  }
  return failures == 0 ? 0 : 1;
}
