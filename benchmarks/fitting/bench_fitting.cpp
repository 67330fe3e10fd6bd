// The articulated fit on the gymnastics sample session's person clouds (2 cm voxel grid):
// one frame tracked from the previous frame's fit (what a live device needs per frame), one
// frame fitted from the standing starts (a re-initialisation), and a whole capture.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>

#include "segue/analysis/PersonCloudViews.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/fitting/SkeletonFitting.h"
#include "segue/session/Session.h"

namespace {

using namespace segue;

struct Data {
  std::optional<Capture> capture;
  PersonCloudSequence clouds;
  std::vector<PointSetView> views;
  std::optional<SkeletonFit> fit;  // depth-only fit of the whole capture
  Intrinsics intrinsics;
};

const Data& data() {
  static const Data loaded = [] {
    Data d;
    const std::filesystem::path folder =
        std::filesystem::path(SEGUE_SAMPLE_SESSIONS_DIR) / "gymnastics/captures/swinging_arms";
    d.capture = openCapture(folder).value();
    const SkeletonTrack& sensor = *d.capture->track(TrackRole::Sensor);
    PersonSegmenterOptions options;
    d.clouds = loadOrSegmentCapture(
                   *d.capture, sensor, options,
                   personCloudCachePath(folder, segmentationKey(options, sensor.name())), {})
                   .value();
    d.views = pointSetViews(d.clouds);
    d.intrinsics = d.capture->depthSource()->intrinsics();
    d.fit =
        fitSkeletonTrack({"swinging_arms", d.views, sensor.timestamps(), d.intrinsics, nullptr}, {})
            .value();
    return d;
  }();
  return loaded;
}

double meanPoints(const Data& d) {
  double points = 0.0;
  for (const PointSetView& view : d.views)
    points += static_cast<double>(view.size);
  return points / static_cast<double>(d.views.size());
}

void BM_TrackFrame(benchmark::State& state) {
  const Data& d = data();
  const ArticulatedFitter fitter(*d.fit->body, {});
  const SkeletonFittingOptions options;
  std::int64_t frame = 1;
  int iterations = 0;
  for (auto _ : state) {
    const auto f = static_cast<std::size_t>(frame);
    const LocalPose start = d.fit->body->rig().toLocalPose(d.fit->track.positions(frame - 1));
    const PersonSilhouette silhouette = silhouetteOf(d.views[f], d.intrinsics, options);
    const PoseFit fit =
        fitter.fit(start, {d.views[f], &silhouette, d.fit->track.positions(frame - 1)});
    iterations += fit.iterations;
    benchmark::DoNotOptimize(fit.cost);
    frame = frame + 1 < static_cast<std::int64_t>(d.views.size()) ? frame + 1 : 1;
  }
  state.counters["points"] = meanPoints(d);
  state.counters["lm_iterations"] =
      static_cast<double>(iterations) / static_cast<double>(state.iterations());
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrackFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FreshStart(benchmark::State& state) {
  const Data& d = data();
  const ArticulatedFitter fitter(*d.fit->body, {});
  const SkeletonFittingOptions options;
  std::size_t frame = 0;
  for (auto _ : state) {
    const PersonSilhouette silhouette = silhouetteOf(d.views[frame], d.intrinsics, options);
    for (const LocalPose& start : freshStartPoses(*d.fit->body, d.views[frame]))
      benchmark::DoNotOptimize(fitter.fit(start, {d.views[frame], &silhouette, {}}).cost);
    frame = (frame + 37) % d.views.size();
  }
}
BENCHMARK(BM_FreshStart)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FitCapture(benchmark::State& state) {
  const Data& d = data();
  const SkeletonTrack& sensor = *d.capture->track(TrackRole::Sensor);
  for (auto _ : state) {
    auto fit = fitSkeletonTrack(
        {"swinging_arms", d.views, sensor.timestamps(), d.intrinsics, nullptr}, {});
    benchmark::DoNotOptimize(fit);
  }
  state.counters["frames"] = static_cast<double>(d.views.size());
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(d.views.size() * state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FitCapture)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
