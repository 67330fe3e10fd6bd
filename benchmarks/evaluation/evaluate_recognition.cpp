// Online gesture recognition on MSRC-12, leave-one-person-out: for each held-out person, the
// vocabulary is built from the other people's tagged actions, the held-out sequences are
// streamed through the recogniser, and detections within +-10 frames of a tagged action point of
// the same gesture count. The detector's threshold is chosen on the training people only (an
// inner leave-one-person-out among them) for precision: the highest recall whose precision
// reaches --min-precision. Prints per person, per gesture, the latency distribution and the
// precision/recall curve over thresholds on the held-out people.
//
//   evaluate_recognition <folder of MSRC-12 .csv + .tagstream> [--curve] [--min-precision 0.9]
//       [--samples 12] [--stride 4] [--offset 0] [--peak 2] [--margin 0.9] [--refractory 20]
//       [--tolerance 10]
// --curve skips the inner selection and prints the held-out curve only (about 40 s, not 150).

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "segue/analysis/GestureRecognition.h"
#include "segue/capture/Msrc12Reader.h"

namespace segue {
namespace {

struct Sequence {
  std::string name;
  int person = 0;
  Capture capture;
  std::vector<std::pair<std::int64_t, std::string>> actions;
};

int gTolerance = 10;  // frames either side of an action point (MSRC-12's protocol: 333 ms)
std::vector<double> thresholds() {
  std::vector<double> all;
  for (double t = 0.10; t <= 0.80 + 1e-9; t += 0.02)
    all.push_back(t);
  return all;
}

// Traces of `tests` scored against a vocabulary of the `train` people.
std::vector<GestureTrace> traces(const std::vector<Sequence>& sequences, const std::set<int>& train,
                                 const std::vector<int>& tests, const GestureFeatureSpec& spec,
                                 GestureVocabulary& vocabulary) {
  std::vector<TaggedTrack> tagged;
  for (const Sequence& s : sequences) {
    if (train.count(s.person) != 0) tagged.push_back({s.name, &s.capture.tracks()[0], s.actions});
  }
  vocabulary = *GestureVocabulary::fromTagged(tagged, spec);
  std::vector<GestureTrace> out(tests.size());
#pragma omp parallel for schedule(dynamic)
  for (std::size_t i = 0; i < tests.size(); ++i)
    out[i] =
        *scoreTrack(vocabulary, sequences[static_cast<std::size_t>(tests[i])].capture.tracks()[0]);
  return out;
}

GestureScore evaluateAt(const std::vector<Sequence>& sequences, const GestureVocabulary& vocabulary,
                        const std::vector<int>& tests, const std::vector<GestureTrace>& traced,
                        const GestureDetectorOptions& options,
                        std::vector<GestureScore>* perGesture) {
  std::vector<GestureScore> scores;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const std::vector<GestureEvent> events = detectEvents(traced[i], options);
    scoreEvents(vocabulary, events, sequences[static_cast<std::size_t>(tests[i])].actions,
                gTolerance, scores);
  }
  if (perGesture != nullptr) *perGesture = scores;
  return totalScore(scores);
}

// Adds per-gesture scores (same vocabulary order) into `into`.
void accumulate(std::vector<GestureScore>& into, const std::vector<GestureScore>& add) {
  if (into.empty()) {
    into = add;
    return;
  }
  for (std::size_t g = 0; g < add.size() && g < into.size(); ++g) {
    into[g].actions += add[g].actions;
    into[g].detections += add[g].detections;
    into[g].truePositives += add[g].truePositives;
    into[g].latencies.insert(into[g].latencies.end(), add[g].latencies.begin(),
                             add[g].latencies.end());
  }
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: evaluate_recognition <msrc12 folder> [options]\n");
    return 2;
  }
  GestureFeatureSpec spec;
  GestureDetectorOptions detector;
  double minPrecision = 0.9;
  bool curveOnly = false;  // --curve: no inner selection, the held-out curve alone (fast)
  for (int i = 2; i < argc; ++i)
    curveOnly = curveOnly || std::string(argv[i]) == "--curve";
  for (int i = 2; i + 1 < argc; ++i) {
    const std::string flag = argv[i];
    const double value = std::atof(argv[i + 1]);
    if (flag == "--min-precision") minPrecision = value;
    if (flag == "--samples") spec.windowSamples = static_cast<int>(value);
    if (flag == "--stride") spec.sampleStride = static_cast<int>(value);
    if (flag == "--offset") spec.detectionOffset = static_cast<int>(value);
    if (flag == "--peak") detector.peakFrames = static_cast<int>(value);
    if (flag == "--margin") detector.margin = value;
    if (flag == "--tolerance") gTolerance = static_cast<int>(value);
    if (flag == "--refractory") detector.refractoryFrames = static_cast<int>(value);
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(argv[1])) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Sequence> sequences;
  std::set<int> people;
  for (const auto& file : files) {
    const auto id = parseMsrc12Name(file.stem().string());
    Result<Capture> capture = readMsrc12(file);
    if (!id || !capture) continue;
    Sequence s{file.stem().string(), id->person, std::move(*capture), {}};
    for (const FrameMarker& marker : s.capture.markers())
      s.actions.emplace_back(marker.frame, marker.label);
    people.insert(s.person);
    sequences.push_back(std::move(s));
  }
  std::printf("%zu sequences of %zu people\n", sequences.size(), people.size());
  const auto start = std::chrono::steady_clock::now();

  const std::vector<double> sweep = thresholds();
  std::map<double, GestureScore> curve;  // held-out totals per threshold
  std::vector<GestureScore> heldOutPerGesture;
  GestureScore heldOut;
  for (const int person : people) {
    // Inner leave-one-person-out on the training people picks the threshold.
    std::set<int> train(people);
    train.erase(person);
    std::map<double, GestureScore> inner;
    for (const int validation : train) {
      if (curveOnly) break;
      std::set<int> innerTrain(train);
      innerTrain.erase(validation);
      std::vector<int> tests;
      for (std::size_t i = 0; i < sequences.size(); ++i)
        if (sequences[i].person == validation) tests.push_back(static_cast<int>(i));
      GestureVocabulary vocabulary;
      const std::vector<GestureTrace> traced =
          traces(sequences, innerTrain, tests, spec, vocabulary);
      for (const double t : sweep) {
        GestureDetectorOptions options = detector;
        options.threshold = t;
        const GestureScore score =
            evaluateAt(sequences, vocabulary, tests, traced, options, nullptr);
        GestureScore& sum = inner[t];
        sum.actions += score.actions;
        sum.detections += score.detections;
        sum.truePositives += score.truePositives;
      }
    }
    double chosen = sweep.front();
    double bestRecall = -1.0;
    for (const auto& [t, score] : inner) {
      if (score.precision() >= minPrecision && score.recall() > bestRecall) {
        bestRecall = score.recall();
        chosen = t;
      }
    }
    std::vector<int> tests;
    for (std::size_t i = 0; i < sequences.size(); ++i)
      if (sequences[i].person == person) tests.push_back(static_cast<int>(i));
    GestureVocabulary vocabulary;
    const std::vector<GestureTrace> traced = traces(sequences, train, tests, spec, vocabulary);
    GestureDetectorOptions options = detector;
    options.threshold = chosen;
    std::vector<GestureScore> perGesture;
    const GestureScore score =
        evaluateAt(sequences, vocabulary, tests, traced, options, &perGesture);
    accumulate(heldOutPerGesture, perGesture);
    std::printf(
        "held out person %d: threshold %.2f (inner precision %.3f, recall %.3f): "
        "precision %.3f, recall %.3f, F1 %.3f (%d actions, %d detections)\n",
        person, chosen, inner[chosen].precision(), inner[chosen].recall(), score.precision(),
        score.recall(), score.f1(), score.actions, score.detections);
    for (const double t : sweep) {
      GestureDetectorOptions at = detector;
      at.threshold = t;
      const GestureScore s = evaluateAt(sequences, vocabulary, tests, traced, at, nullptr);
      GestureScore& sum = curve[t];
      sum.actions += s.actions;
      sum.detections += s.detections;
      sum.truePositives += s.truePositives;
    }
  }
  heldOut = totalScore(heldOutPerGesture);
  std::printf(
      "\nleave-one-person-out at the chosen thresholds: precision %.3f, recall %.3f, F1 %.3f "
      "(%d actions, %d detections)\n",
      heldOut.precision(), heldOut.recall(), heldOut.f1(), heldOut.actions, heldOut.detections);
  std::printf("%-28s %9s %9s %9s %8s %10s\n", "gesture", "precision", "recall", "F1", "actions",
              "detections");
  for (const GestureScore& g : heldOutPerGesture) {
    std::printf("%-28s %9.3f %9.3f %9.3f %8d %10d\n", g.name.c_str(), g.precision(), g.recall(),
                g.f1(), g.actions, g.detections);
  }
  std::vector<std::int64_t> latencies = heldOut.latencies;
  std::sort(latencies.begin(), latencies.end());
  if (!latencies.empty()) {
    auto at = [&latencies](double q) {
      return latencies[static_cast<std::size_t>(q * static_cast<double>(latencies.size() - 1))];
    };
    std::printf(
        "latency (detection - action point, frames): min %lld, 10%% %lld, median %lld, "
        "90%% %lld, max %lld\n",
        static_cast<long long>(latencies.front()), static_cast<long long>(at(0.1)),
        static_cast<long long>(at(0.5)), static_cast<long long>(at(0.9)),
        static_cast<long long>(latencies.back()));
  }
  std::printf("\nprecision/recall over thresholds (held-out people, one threshold for all):\n");
  for (const auto& [t, s] : curve) {
    std::printf("  %.2f: precision %.3f recall %.3f F1 %.3f\n", t, s.precision(), s.recall(),
                s.f1());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("evaluated in %.1f s\n", seconds);
  return 0;
}

}  // namespace
}  // namespace segue

int main(int argc, char** argv) {
  return segue::run(argc, argv);
}
