// The gesture recogniser's cost per frame on one core: a vocabulary of MSRC-12 people 1-5
// (12 gestures, every tagged action, the background and near-miss windows) scoring person 6's
// recordings frame by frame, as the live loop does. Every metric: the discriminant one (the
// default), the landmark one it was chosen against, and the subsequence-DTW baseline (one DTW
// column of every example per frame).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "segue/analysis/GestureRecognition.h"
#include "segue/capture/Msrc12Reader.h"

namespace segue {
namespace {

struct Corpus {
  std::vector<Capture> training;
  std::vector<Capture> heldOut;
};

const Corpus& corpus() {
  static const Corpus loaded = [] {
    Corpus c;
    const std::filesystem::path folder =
        std::filesystem::path(SEGUE_SHARED_DATA_DIR) / "msrc12_dev";
    if (!std::filesystem::exists(folder)) return c;
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.path().extension() == ".csv") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      const auto name = parseMsrc12Name(file.stem().string());
      Result<Capture> capture = readMsrc12(file);
      if (!name || !capture) continue;
      (name->person == 6 ? c.heldOut : c.training).push_back(std::move(*capture));
    }
    return c;
  }();
  return loaded;
}

void scorePerFrame(benchmark::State& state, GestureMetric metric) {
  const Corpus& c = corpus();
  if (c.training.empty() || c.heldOut.empty()) {
    state.SkipWithError("shared data not present (msrc12_dev)");
    return;
  }
  std::vector<TaggedTrack> tagged;
  for (const Capture& capture : c.training) {
    TaggedTrack track{capture.name(), &capture.tracks()[0], {}};
    for (const FrameMarker& marker : capture.markers())
      track.actions.emplace_back(marker.frame, marker.label);
    tagged.push_back(std::move(track));
  }
  GestureFeatureSpec spec;
  spec.metric = metric;
  const GestureVocabulary vocabulary = GestureVocabulary::fromTagged(tagged, spec).value();
  const SkeletonTrack& stream = c.heldOut.front().tracks()[0];
  GestureScorer scorer = GestureScorer::create(vocabulary, stream.jointSet()).value();
  std::int64_t frame = 0;
  for (auto _ : state) {
    const std::int64_t f = frame++ % stream.frameCount();
    benchmark::DoNotOptimize(stream.hasSkeleton(f)
                                 ? scorer.push(stream.positions(f), stream.states(f))
                                 : scorer.pushMissing());
  }
  state.counters["examples"] = static_cast<double>(vocabulary.exampleCount());
  state.counters["background"] = static_cast<double>(vocabulary.background().size());
}

void BM_RecogniseFrameDiscriminant(benchmark::State& state) {
  scorePerFrame(state, GestureMetric::Discriminant);
}
void BM_RecogniseFrameLandmark(benchmark::State& state) {
  scorePerFrame(state, GestureMetric::Landmark);
}
void BM_RecogniseFrameDtw(benchmark::State& state) {
  scorePerFrame(state, GestureMetric::Dtw);
}
BENCHMARK(BM_RecogniseFrameDiscriminant)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RecogniseFrameLandmark)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RecogniseFrameDtw)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace segue

BENCHMARK_MAIN();
