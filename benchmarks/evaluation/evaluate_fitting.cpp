// Articulated fitting against ground truth: for every capture given (synthetic captures carry a
// truth track), the mean per-joint position error (MPJPE) of the sensor skeleton and of the
// fitted tracks (depth only; bones from the sensor), the share of frames tracked, and the fit's
// speed. Prints the tables of docs/fitting.md. Not run by ctest.
//
//   evaluate_fitting <capture folder | session file>...
//   SEGUE_FIT_REFINE=1 evaluate_fitting ...      the paper's re-estimation, then refined
//   SEGUE_FIT_TRUTH_PASS=1 evaluate_fitting ...  how often the true skeleton passes 0.1 m
//   SEGUE_FIT_OCCLUDERS=1 evaluate_fitting ...    free space from the depth behind occluders
//   SEGUE_FIT_NO_FLOOR=1 evaluate_fitting ...     the build from the lowest point, not the floor
//   evaluate_fitting --recipe R.json              captures of a synth recipe, built in memory
//                                                 (occluders, harder motions): the depth-only
//                                                 fit on joints the camera sees and on joints
//                                                 hidden behind an occluder or the body, and
//                                                 how soon a joint is found again once seen

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/fitting/CaptureFitting.h"
#include "segue/fitting/ReestimationRefinement.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/session/Session.h"
#include "segue/synth/SynthRecipe.h"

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
  // SEGUE_FIT_NO_FLOOR: the fit without the floor (the build from the lowest point), to compare;
  // SEGUE_FIT_OCCLUDERS: with occludersFromDepth (free space behind occluders from the depth).
  const std::optional<Eigen::Vector4f> floor = std::getenv("SEGUE_FIT_NO_FLOOR") != nullptr
                                                   ? std::nullopt
                                                   : personFloor(*capture, views, segmentation);
  const DepthSource* depth = capture->depthSource();
  for (bool fromSensor : {false, true}) {
    SkeletonFittingOptions options;
    options.bonesFromSensor = fromSensor;
    options.occludersFromDepth = std::getenv("SEGUE_FIT_OCCLUDERS") != nullptr;
    SkeletonFitInput input{name,
                           views,
                           sensor->timestamps(),
                           capture->depthSource()->intrinsics(),
                           fromSensor ? sensor : nullptr,
                           floor,
                           depth};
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

// A joint the camera does not see: the surface at its pixel lies this much nearer than the
// joint (deeper than any flesh around a joint), or its pixel is outside the image.
constexpr double kHiddenMarginMetres = 0.15;
// After a joint comes into view, the frames the fit has to find it again, and how close.
constexpr int kRecoveryFrames = 10;
constexpr double kRecoveredMetres = 0.05;

// Per frame and joint (frame-major): hidden from the camera in the exact render of the scene,
// and of those, hidden by an occluder.
struct Visibility {
  std::vector<std::uint8_t> hidden;
  std::vector<std::uint8_t> byOccluder;
};

Visibility visibilityOf(const SynthSpec& spec, const SkeletonTrack& truth) {
  SynthSpec exact = spec;
  exact.depthNoise.enabled = false;
  const auto scene = SynthScene::create(exact).value();
  const Intrinsics& k = spec.camera.intrinsics;
  const int joints = truth.jointCount();
  Visibility visibility;
  visibility.hidden.assign(static_cast<std::size_t>(truth.frameCount() * joints), 0);
  visibility.byOccluder = visibility.hidden;
  RenderWorkspace workspace;
  for (std::int64_t f = 0; f < truth.frameCount(); ++f) {
    (void)scene->renderFrame(f, workspace).value();
    const auto depth = workspace.exactDepth();
    for (int j = 0; j < joints; ++j) {
      const Eigen::Vector3d p = truth.position(f, j).cast<double>();
      const auto index = static_cast<std::size_t>(f * joints + j);
      const int u = static_cast<int>(std::lround(k.fx * p.x() / p.z() + k.cx));
      const int v = static_cast<int>(std::lround(k.fy * p.y() / p.z() + k.cy));
      if (u < 0 || v < 0 || u >= k.width || v >= k.height) {
        visibility.hidden[index] = 1;
        continue;
      }
      const float surface = depth[static_cast<std::size_t>(v * k.width + u)];
      visibility.hidden[index] = surface > 0.0F && surface < p.z() - kHiddenMarginMetres;
      visibility.byOccluder[index] = visibility.hidden[index] && scene->hiddenByOccluder(p);
    }
  }
  return visibility;
}

int evaluateRecipe(const std::filesystem::path& file) {
  auto recipe = readSynthRecipe(file);
  if (!recipe) {
    std::fprintf(stderr, "%s\n", recipe.status().message().c_str());
    return 1;
  }
  std::printf(
      "| capture | frames | sensor MPJPE m | depth-only MPJPE m | tracked (fresh starts) | not "
      "tracked (reason) | seen joints m | hidden joints m (share hidden; by an occluder) | "
      "worst joints m | found again within %d frames (error at first sight -> %d frames on) | "
      "build | frames/s | sensor-bones MPJPE m | tracked |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      kRecoveryFrames, kRecoveryFrames);
  int failures = 0;
  for (const SynthSpec& spec : recipe->captures) {
    const std::string name = spec.captureName();
    auto made = makeSyntheticCapture(spec);
    if (!made) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), made.status().message().c_str());
      ++failures;
      continue;
    }
    const SkeletonTrack& sensor = *made->capture.track(TrackRole::Sensor);
    const SkeletonTrack& truth = *made->capture.track(TrackRole::GroundTruth);
    auto clouds = segmentCapture(made->capture, sensor, PersonSegmenterOptions{});
    if (!clouds) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), clouds.status().message().c_str());
      ++failures;
      continue;
    }
    const std::vector<PointSetView> views = pointSetViews(*clouds);
    // Points of an occluder that the segmentation kept with the person's.
    std::int64_t occluderPoints = 0, personPoints = 0;
    for (const PointSetView& view : views) {
      for (std::size_t i = 0; i < view.size; ++i) {
        ++personPoints;
        const Eigen::Vector3d p(view.x[i], view.y[i], view.z[i]);
        for (const Solid& solid : made->scene->occluderSolids()) {
          const Eigen::Vector3d local = solid.axes.transpose() * (p - solid.centre);
          const Eigen::Vector3d margin = solid.halfExtents.array() + 0.03;
          const bool inside = solid.shape == Solid::Shape::Box
                                  ? (local.array().abs() <= margin.array()).all()
                                  : std::abs(local.y()) <= margin.y() &&
                                        std::hypot(local.x(), local.z()) <= margin.x();
          if (inside) {
            ++occluderPoints;
            break;
          }
        }
      }
    }
    if (!spec.occluders.empty()) {
      std::fprintf(stderr, "%s: %.1f %% of the person points lie on an occluder\n", name.c_str(),
                   100.0 * static_cast<double>(occluderPoints) /
                       static_cast<double>(std::max<std::int64_t>(personPoints, 1)));
    }
    const std::optional<Eigen::Vector4f> floor = std::getenv("SEGUE_FIT_NO_FLOOR") != nullptr
                                                     ? std::nullopt
                                                     : personFloor(made->capture, views);
    const DepthSource* depth = made->capture.depthSource();
    SkeletonFittingOptions options;
    options.occludersFromDepth = std::getenv("SEGUE_FIT_OCCLUDERS") != nullptr;
    if (floor) {
      std::fprintf(stderr, "%s: floor (%.3f, %.3f, %.3f), %.3f m from the camera\n", name.c_str(),
                   (*floor)[0], (*floor)[1], (*floor)[2], std::abs((*floor)[3]));
    } else {
      std::fprintf(stderr, "%s: no floor found\n", name.c_str());
    }
    auto fit = fitSkeletonTrack(
        {name, views, sensor.timestamps(), spec.camera.intrinsics, nullptr, floor, depth}, options);
    if (!fit) {
      std::printf("| %s | %s |\n", name.c_str(), fit.status().message().c_str());
      ++failures;
      continue;
    }
    const Visibility visibility = visibilityOf(spec, truth);
    const int joints = truth.jointCount();
    const std::int64_t frames = truth.frameCount();
    auto errorAt = [&](std::int64_t f, int j) {
      return static_cast<double>((fit->track.position(f, j) - truth.position(f, j)).norm());
    };
    auto fitted = [&](std::int64_t f) {
      return fit->frames[static_cast<std::size_t>(f)].status != FittedFrameStatus::NotTracked;
    };
    Error seen, hidden;
    std::int64_t hiddenSamples = 0, occludedSamples = 0;
    std::vector<Error> perJoint(static_cast<std::size_t>(joints));
    for (std::int64_t f = 0; f < frames; ++f) {
      for (int j = 0; j < joints; ++j) {
        const auto index = static_cast<std::size_t>(f * joints + j);
        hiddenSamples += visibility.hidden[index];
        occludedSamples += visibility.byOccluder[index];
        if (!fitted(f)) continue;
        Error& part = visibility.hidden[index] ? hidden : seen;
        part.sum += errorAt(f, j);
        ++part.samples;
        perJoint[static_cast<std::size_t>(j)].sum += errorAt(f, j);
        ++perJoint[static_cast<std::size_t>(j)].samples;
      }
    }
    // A joint comes into view at f (hidden at f - 1) and stays in view for the next frames.
    std::int64_t events = 0, recovered = 0;
    Error atSight, later;
    for (std::int64_t f = 1; f + kRecoveryFrames < frames; ++f) {
      for (int j = 0; j < joints; ++j) {
        auto hiddenAt = [&](std::int64_t g) {
          return visibility.hidden[static_cast<std::size_t>(g * joints + j)] != 0;
        };
        if (!hiddenAt(f - 1) || hiddenAt(f)) continue;
        bool stays = true;
        for (std::int64_t g = f; g <= f + kRecoveryFrames && stays; ++g)
          stays = !hiddenAt(g) && fitted(g);
        if (!stays) continue;
        ++events;
        atSight.sum += errorAt(f, j);
        ++atSight.samples;
        later.sum += errorAt(f + kRecoveryFrames, j);
        ++later.samples;
        if (errorAt(f + kRecoveryFrames, j) <= kRecoveredMetres) ++recovered;
      }
    }
    std::array<int, 3> worst{};
    std::vector<int> order(static_cast<std::size_t>(joints));
    for (int j = 0; j < joints; ++j)
      order[static_cast<std::size_t>(j)] = j;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return perJoint[static_cast<std::size_t>(a)].mean() >
             perJoint[static_cast<std::size_t>(b)].mean();
    });
    std::copy_n(order.begin(), worst.size(), worst.begin());
    // Which loss test a poorly fitted frame failed (a frame may fail several).
    const SkeletonFittingOptions limits;
    std::map<std::string, int> reasons;
    int farFromSurface = 0, outsideSilhouette = 0, unexplained = 0;
    for (const FittedFrame& frame : fit->frames) {
      if (frame.status != FittedFrameStatus::NotTracked) continue;
      ++reasons[toString(frame.reason)];
      if (frame.reason != NotTrackedReason::PoorFit) continue;
      farFromSurface += frame.meanSurfaceMetres > limits.lostSurfaceMetres;
      outsideSilhouette += frame.outsideFraction > limits.lostOutsideFraction;
      unexplained += frame.unexplainedFraction > limits.lostUnexplainedFraction;
    }
    if (reasons.count(toString(NotTrackedReason::PoorFit)) != 0) {
      std::fprintf(stderr,
                   "%s: poorly fitted frames failing each loss test: mean surface distance %d, "
                   "outside the silhouette %d, unexplained points %d\n",
                   name.c_str(), farFromSurface, outsideSilhouette, unexplained);
    }
    std::string notTracked = reasons.empty() ? "none" : "";
    for (const auto& [reason, count] : reasons)
      notTracked += (notTracked.empty() ? "" : ", ") + std::to_string(count) + " " + reason;
    std::string worstText;
    for (int j : worst) {
      char part[96];
      std::snprintf(part, sizeof part, "%s%s %.3f", worstText.empty() ? "" : ", ",
                    truth.jointSet().joint(j).name.c_str(),
                    perJoint[static_cast<std::size_t>(j)].mean());
      worstText += part;
    }
    const auto& s = fit->summary;
    const double total = static_cast<double>(frames * joints);
    std::printf(
        "| %s | %lld | %.3f | %.3f | %.1f %% (%lld) | %s | %.3f | %.3f (%.1f %%; %.1f %%) | %s | "
        "%lld of %lld (%.3f -> %.3f) | %.2f m, girth %.2f | %.0f |",
        name.c_str(), static_cast<long long>(frames), mpjpe(sensor, truth).mean(),
        mpjpe(fit->track, truth).mean(),
        100.0 * static_cast<double>(s.tracked + s.reinitialised) / static_cast<double>(s.frames),
        static_cast<long long>(s.reinitialised), notTracked.c_str(), seen.mean(), hidden.mean(),
        100.0 * static_cast<double>(hiddenSamples) / total,
        100.0 * static_cast<double>(occludedSamples) / total, worstText.c_str(),
        static_cast<long long>(recovered), static_cast<long long>(events), atSight.mean(),
        later.mean(), s.heightMetres, s.girth, s.framesPerSecond());
    // The same frames with the sensor skeleton's bone lengths: the build does not depend on
    // seeing the feet.
    auto withBones = fitSkeletonTrack(
        {name, views, sensor.timestamps(), spec.camera.intrinsics, &sensor, floor, depth}, options);
    if (withBones) {
      const auto& b = withBones->summary;
      std::printf(
          " %.3f | %.1f %% (%lld) |\n", mpjpe(withBones->track, truth).mean(),
          100.0 * static_cast<double>(b.tracked + b.reinitialised) / static_cast<double>(b.frames),
          static_cast<long long>(b.reinitialised));
    } else {
      std::printf(" %s | |\n", withBones.status().message().c_str());
    }
    std::fflush(stdout);
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--recipe") return evaluateRecipe(argv[2]);
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: evaluate_fitting <capture folder | session file>...\n"
                 "       evaluate_fitting --recipe <synth recipe.json>\n");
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
