// Articulated fitting against ground truth: for every capture given (synthetic captures carry a
// truth track), the mean per-joint position error (MPJPE) of the sensor skeleton and of the
// fitted tracks (depth only; bones from the sensor), the share of frames tracked, and the fit's
// speed. Prints the table of docs/fitting.md. Not run by ctest.
//
//   evaluate_fitting <capture folder | session file>...

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"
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
  const std::string key = personCloudCacheKey(segmentation, *sensor, *capture);
  auto clouds = loadOrSegmentCapture(*capture, *sensor, segmentation,
                                     personCloudCachePath(folder, key), {});
  if (!clouds) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), clouds.status().message().c_str());
    return 1;
  }
  const std::vector<PointSetView> views = pointSetViews(*clouds);
  if (std::getenv("SEGUE_FIT_DIAGNOSE") != nullptr) {
    const CapsuleBody body = CapsuleBody::fromHeight(1.75, 1.0).value();
    ArticulatedFitter fitter(body, {});
    SkeletonFittingOptions o;
    const Intrinsics intrinsics = capture->depthSource()->intrinsics();
    std::vector<double> perJoint(20, 0.0);
    double before = 0, after = 0, surfaceTruth = 0, surfaceFit = 0, outside = 0;
    int n = 0;
    for (std::int64_t f = 0; f < truth->frameCount(); f += 20) {
      if (views[static_cast<std::size_t>(f)].size < 150) continue;
      const LocalPose pose = body.rig().toLocalPose(truth->positions(f));
      const PersonSilhouette sil = silhouetteOf(views[static_cast<std::size_t>(f)], intrinsics, o);
      FitFrameData data{views[static_cast<std::size_t>(f)], &sil, {}};
      const FitCost c0 = fitter.evaluate(pose, data);
      const PoseFit fit = fitter.fit(pose, data);
      const auto p0 = body.rig().toPositions(pose);
      for (int j = 0; j < 20; ++j) {
        before += (p0[j] - truth->position(f, j)).norm();
        const double e = (fit.joints[j] - truth->position(f, j)).norm();
        after += e;
        perJoint[j] += e;
      }
      surfaceTruth += c0.meanSurfaceMetres;
      if (n % 5 == 0) std::printf("truth unexplained %.3f\n", c0.unexplainedFraction);
      surfaceFit += fit.cost.meanSurfaceMetres;
      outside += c0.outsideFraction;
      ++n;
    }
    for (double girth : {0.6, 0.7, 0.8, 0.9, 1.0}) {
      const CapsuleBody b = body.withGirth(girth);
      ArticulatedFitter ft(b, {});
      double cost = 0, err = 0;
      int m = 0;
      for (std::int64_t f = 0; f < truth->frameCount(); f += 40) {
        if (views[static_cast<std::size_t>(f)].size < 150) continue;
        const LocalPose pose = b.rig().toLocalPose(truth->positions(f));
        const PersonSilhouette sil = silhouetteOf(views[static_cast<std::size_t>(f)], intrinsics, o);
        FitFrameData data{views[static_cast<std::size_t>(f)], &sil, {}};
        const PoseFit fit = ft.fit(pose, data);
        cost += fit.cost.total();
        for (int j = 0; j < 20; ++j) err += (fit.joints[j] - truth->position(f, j)).norm() / 20;
        ++m;
      }
      std::printf("girth %.1f: cost %.6f error %.4f\n", girth, cost / m, err / m);
    }
    std::printf("truth-start: rig error %.4f, after fit %.4f; surface truth %.4f fit %.4f outside %.3f\n",
                before / (20 * n), after / (20 * n), surfaceTruth / n, surfaceFit / n, outside / n);
    for (int j = 0; j < 20; ++j) std::printf("  %s %.3f\n", truth->jointSet().joint(j).name.c_str(), perJoint[j] / n);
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
    std::printf("%s: truth passes 0.1 m (nearest joint) on %.1f %% of %lld frames, mean fit %.3f m\n", name.c_str(),
                100.0 * pass / std::max<std::int64_t>(defined, 1), static_cast<long long>(defined), sum / std::max<std::int64_t>(defined, 1));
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
    if (std::getenv("SEGUE_FIT_DIAGNOSE") != nullptr) {
      for (std::int64_t f0 = 0; f0 < fit->track.frameCount(); f0 += 50) {
        double e = 0;
        int m = 0;
        for (std::int64_t f = f0; f < std::min<std::int64_t>(f0 + 50, fit->track.frameCount()); ++f)
          for (int j = 0; j < 20; ++j, ++m) e += (fit->track.position(f, j) - truth->position(f, j)).norm();
        std::printf("  frames %lld: %.3f surface %.4f outside %.3f |", static_cast<long long>(f0), e / m,
                    fit->frames[static_cast<std::size_t>(f0)].meanSurfaceMetres, fit->frames[static_cast<std::size_t>(f0)].outsideFraction);
        std::printf(" unexpl %.3f %s|", fit->frames[static_cast<std::size_t>(f0)].unexplainedFraction, toString(fit->frames[static_cast<std::size_t>(f0)].status));
        for (int j = 0; j < 20; ++j) std::printf(" %.2f", (fit->track.position(f0, j) - truth->position(f0, j)).norm());
        std::printf("\n");
      }
    }
    std::printf(" %.3f | %.1f %% (%lld fresh) | %.2f m, girth %.2f | %.0f |",
                mpjpe(fit->track, *truth).mean(),
                100.0 * static_cast<double>(s.tracked + s.reinitialised) / static_cast<double>(s.frames),
                static_cast<long long>(s.reinitialised), s.heightMetres, s.girth,
                s.framesPerSecond());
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
  std::printf("| capture | frames | sensor MPJPE m | depth-only MPJPE m | tracked | build | frames/s "
              "| sensor-bones MPJPE m | tracked | build | frames/s |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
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
