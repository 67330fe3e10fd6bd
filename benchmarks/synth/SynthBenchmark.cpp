// Speed of synthetic capture generation: depth rendering (with and without the sensor model),
// the truth and sensor skeletons, and rendering + PNG writing, alone and through the native
// capture writer. Reported as frames per second (items_per_second). Results go into
// docs/benchmarks.md under "Synthetic captures".

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "segue/capture/NativeFormat.h"
#include "segue/synth/SynthRecipe.h"
#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const SynthScene> scene(bool noise) {
  SynthSpec spec;
  spec.motion = "stretching_arms";
  spec.durationSeconds = 20.0;
  spec.seed = 1;
  spec.depthNoise.enabled = noise;
  return SynthScene::create(spec).value();
}

fs::path scratchFolder(const char* tag) {
  std::random_device device;
  fs::path folder = fs::temp_directory_path() /
                    ("segue-bench-" + std::string(tag) + "-" + std::to_string(device()));
  fs::create_directories(folder);
  return folder;
}

void renderDepthFrames(benchmark::State& state, bool noise) {
  const auto s = scene(noise);
  RenderWorkspace workspace;
  std::int64_t frame = 0;
  for (auto _ : state) {
    auto depth = s->renderFrame(frame, workspace);
    benchmark::DoNotOptimize(depth);
    frame = (frame + 7) % s->frameCount();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RenderDepth640x480Noise(benchmark::State& state) {
  renderDepthFrames(state, true);
}
void BM_RenderDepth640x480Exact(benchmark::State& state) {
  renderDepthFrames(state, false);
}
BENCHMARK(BM_RenderDepth640x480Noise)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderDepth640x480Exact)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_TruthSkeleton(benchmark::State& state) {
  const auto s = scene(true);
  for (auto _ : state)
    benchmark::DoNotOptimize(makeTruthTrack(*s));
  state.SetItemsProcessed(state.iterations() * s->frameCount());
}
BENCHMARK(BM_TruthSkeleton)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_SensorSkeleton(benchmark::State& state) {
  const auto s = scene(true);
  const SkeletonTrack truth = makeTruthTrack(*s);
  for (auto _ : state) {
    benchmark::DoNotOptimize(makeSensorSkeleton(truth, s->body(), SensorErrorParameters{}, 1));
  }
  state.SetItemsProcessed(state.iterations() * truth.frameCount());
}
BENCHMARK(BM_SensorSkeleton)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_RenderAndWritePng(benchmark::State& state) {
  const auto s = scene(true);
  const fs::path folder = scratchFolder("png");
  RenderWorkspace workspace;
  std::int64_t frame = 0;
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    auto depth = s->renderFrame(frame, workspace);
    const fs::path file = folder / "frame.png";
    if (!writeDepthPng(*depth, file, 3).isOk()) state.SkipWithError("PNG write failed");
    bytes += fs::file_size(file);
    frame = (frame + 7) % s->frameCount();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["png_kB"] = benchmark::Counter(static_cast<double>(bytes) / 1000.0 /
                                                static_cast<double>(state.iterations()));
  fs::remove_all(folder);
}
BENCHMARK(BM_RenderAndWritePng)->UseRealTime()->Unit(benchmark::kMillisecond);

// The whole path `segue synth` takes: tracks, then every frame rendered, encoded and synced.
void BM_WriteSyntheticCapture(benchmark::State& state) {
  SynthSpec spec;
  spec.motion = "swinging_arms";
  spec.durationSeconds = 5.0;
  const fs::path folder = scratchFolder("capture");
  for (auto _ : state) {
    auto made = makeSyntheticCapture(spec);
    NativeWriteOptions options;
    options.overwrite = true;
    if (!writeNativeCapture(made->capture, folder / "capture", options).isOk()) {
      state.SkipWithError("capture write failed");
    }
  }
  state.SetItemsProcessed(state.iterations() * spec.frameCount());
  fs::remove_all(folder);
}
BENCHMARK(BM_WriteSyntheticCapture)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(2);

// Both sample sessions from their committed recipes, as the build's sample_sessions target does
// (`segue synth --recipe` is a thin wrapper over generateRecipe). Slow: one iteration.
void BM_GenerateSampleSessions(benchmark::State& state) {
  const fs::path folder = scratchFolder("samples");
  std::int64_t frames = 0;
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    for (const char* session : {"gymnastics", "greetings"}) {
      auto recipe = readSynthRecipe(fs::path(SEGUE_SAMPLE_SESSIONS_DIR) / session / "recipe.json");
      if (!recipe) {
        state.SkipWithError("cannot read a sample recipe");
        break;
      }
      RecipeOptions options;
      options.force = true;
      if (!generateRecipe(*recipe, folder / session, options).isOk()) {
        state.SkipWithError("generation failed");
      }
      for (const SynthSpec& spec : recipe->captures)
        frames += spec.frameCount();
    }
  }
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) bytes += entry.file_size();
  }
  state.SetItemsProcessed(frames);
  state.counters["disk_MB"] = benchmark::Counter(static_cast<double>(bytes) / 1e6 /
                                                 static_cast<double>(state.iterations()));
  fs::remove_all(folder);
}
BENCHMARK(BM_GenerateSampleSessions)->UseRealTime()->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace segue

BENCHMARK_MAIN();
