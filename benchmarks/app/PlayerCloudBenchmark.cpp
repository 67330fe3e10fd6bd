// Frames per second of the graph player's 3D view showing the person's cloud
// (docs/cloud-animation.md): one frame posed onto another skeleton (as at a seam) or shown as
// captured, then rendered, for the synthetic body at 640 x 480 at full resolution (~20,000-30,000
// points) and on the 2 cm voxel grid. Needs an X display (xvfb-run): under Xvfb the rendering is
// Mesa's software OpenGL.

#include <benchmark/benchmark.h>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QSurfaceFormat>

#include <cstdio>
#include <map>
#include <memory>

#include "graph/GraphPlayerView.h"
#include "segue/skinning/WalkCloudMetrics.h"
#include "segue/synth/SyntheticCapture.h"

namespace {

using namespace segue;

struct Frames {
  std::shared_ptr<const SkeletonTrack> track;
  app::PlayerCloudClip clip;
  std::int64_t frames = 0;
  double pointsPerFrame = 0.0;
};

// Two seconds of arm swinging, the clouds rendered without noise.
const Frames& frames(double leaf) {
  static std::map<double, std::unique_ptr<Frames>> made;
  auto& entry = made[leaf];
  if (entry) return *entry;
  SynthSpec spec;
  spec.motion = "swinging_arms";
  spec.durationSeconds = 2.0;
  auto capture = makeSyntheticCapture(spec).value();
  const SkeletonTrack& truth = *capture.capture.track(TrackRole::GroundTruth);
  const SyntheticBodyClouds body(capture.scene->body(), spec.camera.intrinsics, leaf);
  auto clouds = std::make_shared<PersonCloudSequence>();
  for (std::int64_t f = 0; f < truth.frameCount(); ++f)
    clouds->append(body.truthAt(truth.positions(f)).value().cloud, FrameSegmentation::Ok);
  auto track = std::make_shared<const SkeletonTrack>(truth);
  auto binding =
      std::make_shared<const CloudBinding>(bindCloudSequence(*clouds, *track, {}).value());
  entry = std::make_unique<Frames>();
  entry->track = track;
  entry->clip = {nullptr, clouds, track, binding, nullptr};
  entry->frames = truth.frameCount();
  entry->pointsPerFrame =
      static_cast<double>(clouds->pointCount()) / static_cast<double>(truth.frameCount());
  return *entry;
}

void playCloud(benchmark::State& state, bool posed) {
  const Frames& f = frames(state.range(0) == 0 ? 0.0 : 0.02);
  app::GraphPlayerView view;
  view.resize(480, 400);
  view.show();
  view.setTracks({f.track});
  view.setClouds({f.clip});
  view.setShows(app::PlayerShows::CloudDepth);
  QApplication::processEvents();
  std::int64_t frame = 0;
  for (auto _ : state) {
    frame = (frame + 1) % (f.frames - 3);
    std::vector<Eigen::Vector3f> target;
    if (posed) {
      const auto next = f.track->positions(frame + 3);
      target.assign(next.begin(), next.end());
    }
    view.showPose(0, frame, std::move(target));
    QApplication::processEvents();
  }
  state.counters["points"] = f.pointsPerFrame;
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PlayerCloudCaptured(benchmark::State& state) {
  playCloud(state, false);
}
void BM_PlayerCloudPosed(benchmark::State& state) {
  playCloud(state, true);
}
BENCHMARK(BM_PlayerCloudCaptured)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlayerCloudPosed)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
