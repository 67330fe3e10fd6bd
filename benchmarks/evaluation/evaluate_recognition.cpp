// Online gesture recognition on MSRC-12, leave-one-person-out: for each held-out person, the
// vocabulary is built from the other people's tagged actions, the held-out sequences are
// streamed through the recogniser, and detections within +-10 frames of a tagged action point of
// the same gesture count. The detector's margin (or, with --knob threshold, its threshold) is
// chosen on the training people only (an inner leave-one-person-out among them) for precision:
// the highest recall whose precision reaches --min-precision. Prints per person, per gesture, the
// latency distribution and the precision/recall curve over the knob on the held-out people.
//
//   evaluate_recognition <folder of MSRC-12 .csv + .tagstream> [--curve] [--min-precision 0.9]
//       [--samples 12] [--stride 4] [--offset 0] [--peak 2] [--margin 0.9] [--refractory 20]
//       [--tolerance 10] [--metric discriminant|landmark|dtw] [--ridge 0.3] [--threshold T]
//       [--nearest 3] [--knob margin|threshold] [--min-precision 0.8]
//       [--respond] [--per-gesture-margins] [--gesture-min-precision 0.8] [--grid]
// --respond replays every held-out sequence into the live loop (recogniser and transition
// engine) and prints the response latency and its parts instead.
// --grid also chooses the threshold and the margin together on the inner folds (every pair of
// their default sweeps; for precision by the same rule, and for the highest inner F1) and prints
// the held-out people at both pairs.
// --curve skips the inner selection and prints the held-out curve only (`segue recognize
// --evaluate` prints the same curve).
// --per-gesture-margins also searches a margin per gesture on the same inner folds (the highest
// pooled recall at inner precision >= --gesture-min-precision, default: that of the default
// margin) and prints the held-out people at those margins against the default margin, with
// the other ways of choosing them that were measured.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "segue/analysis/GestureEvaluation.h"
#include "segue/animation/GestureResponse.h"
#include "segue/capture/Msrc12Reader.h"

namespace segue {
namespace {

struct Sequence {
  Capture capture;
  GroupedTrack grouped;
};

// Response latency parts over every held-out person (frames at 30 frames/s).
std::vector<double> gRecognitionDelays;
std::vector<double> gEngineDelays;

void printScores(const std::vector<GestureScore>& perGesture) {
  std::printf("%-28s %9s %9s %9s %8s %10s\n", "gesture", "precision", "recall", "F1", "actions",
              "detections");
  for (const GestureScore& g : perGesture) {
    std::printf("%-28s %9.3f %9.3f %9.3f %8d %10d\n", g.name.c_str(), g.precision(), g.recall(),
                g.f1(), g.actions, g.detections);
  }
  std::vector<std::int64_t> latencies = totalScore(perGesture).latencies;
  std::sort(latencies.begin(), latencies.end());
  if (latencies.empty()) return;
  auto at = [&latencies](double q) {
    return static_cast<long long>(
        latencies[static_cast<std::size_t>(q * static_cast<double>(latencies.size() - 1))]);
  };
  std::printf(
      "latency (detection - action point, frames): min %lld, 10%% %lld, median %lld, 90%% %lld, "
      "max %lld\n",
      at(0.0), at(0.1), at(0.5), at(0.9), at(1.0));
}

// The live loop end to end: every held-out sequence replayed frame by frame into a responder
// whose character has one clip per gesture (cut from a training recording of it; what the clips
// show does not change when they start). For every recognised action: the recognition delay
// (decision minus action point) and the engine's (the first output frame, at the stream's rate,
// that shows the target clip, minus the decision).
void measureResponse(const std::vector<Sequence>& sequences, const std::string& person,
                     const GestureEvaluationOptions& options) {
  std::vector<TaggedTrack> training;
  std::map<std::string, const Sequence*> clipSource;
  for (const Sequence& s : sequences) {
    if (s.grouped.group == person) continue;
    training.push_back(s.grouped.tagged);
    const std::string gesture =
        s.grouped.tagged.actions.empty() ? std::string() : s.grouped.tagged.actions.front().second;
    if (!gesture.empty() && clipSource.count(gesture) == 0) clipSource[gesture] = &s;
  }
  auto vocabulary = std::make_shared<const GestureVocabulary>(
      GestureVocabulary::fromTagged(training, options.spec).value());
  std::vector<ClipSource> sources;
  GestureResponderOptions responder;
  responder.detector = options.detector;
  for (const auto& [gesture, s] : clipSource) {
    sources.push_back({gesture, s->grouped.tagged.track, 30.0, WrapMode::Loop, 0, 89});
    responder.clipOfGesture.emplace_back(gesture, gesture);
  }
  auto library = std::make_shared<const ClipLibrary>(ClipLibrary::build(sources).value());
  for (const Sequence& s : sequences) {
    if (s.grouped.group != person) continue;
    auto animator = std::make_shared<Animator>(library);
    auto loop = GestureResponder::create(vocabulary, s.grouped.tagged.track->jointSet(), animator,
                                         TransitionPolicy({}, nullptr), responder)
                    .value();
    const SkeletonTrack& track = *s.grouped.tagged.track;
    std::vector<GestureResponse> responses;
    for (std::int64_t f = 0; f < track.frameCount(); ++f) {
      std::optional<GestureResponse> response;
      const Status pushed = track.hasSkeleton(f) ? loop.push(track.timestamp(f), track.positions(f),
                                                             track.states(f), response)
                                                 : loop.pushMissing(track.timestamp(f), response);
      if (pushed && response) responses.push_back(*response);
    }
    std::array<LayerState, 16> layers{};
    for (const GestureResponse& r : responses) {
      // The tagged action it answers (same gesture, within the tolerance), if any.
      std::optional<std::int64_t> action;
      for (const auto& [frame, name] : s.grouped.tagged.actions) {
        if (name == r.gesture && std::abs(r.event.frame - frame) <= options.tolerance)
          action = frame;
      }
      if (!action) continue;
      std::int64_t shown = r.event.frame;
      for (; shown < track.frameCount(); ++shown) {
        const int count = animator->layers(track.timestamp(shown), layers);
        const bool plays = std::any_of(layers.begin(), layers.begin() + count, [&](const auto& l) {
          return l.clip == r.decision.targetClip && l.normalizedWeight > 0.0F;
        });
        if (plays) break;
      }
      gRecognitionDelays.push_back(static_cast<double>(r.event.frame - *action));
      gEngineDelays.push_back(static_cast<double>(shown - r.event.frame));
    }
  }
}

void printDistribution(const char* what, std::vector<double> frames) {
  if (frames.empty()) return;
  std::sort(frames.begin(), frames.end());
  auto at = [&frames](double q) {
    return frames[static_cast<std::size_t>(q * static_cast<double>(frames.size() - 1))] * 1000.0 /
           30.0;
  };
  std::printf("  %-38s 10%% %6.0f ms, median %6.0f ms, 90%% %6.0f ms, max %6.0f ms (n %zu)\n", what,
              at(0.1), at(0.5), at(0.9), at(1.0), frames.size());
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: evaluate_recognition <msrc12 folder> [options]\n");
    return 2;
  }
  GestureEvaluationOptions options;
  double minPrecision = 0.8;
  bool curveOnly = false;   // --curve: no inner selection, the held-out curve alone (fast)
  bool respond = false;     // --respond: the live loop's latency at the default setting
  bool perGesture = false;  // --per-gesture-margins: a margin per gesture, chosen by the inner loop
  bool grid = false;        // --grid: threshold and margin chosen together by the inner loop
  double gestureMinPrecision = 0.0;  // 0: the default margin's own inner precision
  for (int i = 2; i < argc; ++i) {
    curveOnly = curveOnly || std::string(argv[i]) == "--curve";
    respond = respond || std::string(argv[i]) == "--respond";
    perGesture = perGesture || std::string(argv[i]) == "--per-gesture-margins";
    grid = grid || std::string(argv[i]) == "--grid";
  }
  for (int i = 2; i + 1 < argc; ++i) {
    const std::string flag = argv[i];
    const double value = std::atof(argv[i + 1]);
    if (flag == "--min-precision") minPrecision = value;
    if (flag == "--gesture-min-precision") gestureMinPrecision = value;
    if (flag == "--samples") options.spec.windowSamples = static_cast<int>(value);
    if (flag == "--stride") options.spec.sampleStride = static_cast<int>(value);
    if (flag == "--offset") options.spec.detectionOffset = static_cast<int>(value);
    if (flag == "--ridge") options.spec.ridge = value;
    if (flag == "--nearest") options.spec.nearest = static_cast<int>(value);
    if (flag == "--background-gap") options.spec.backgroundGap = static_cast<int>(value);
    if (flag == "--background-stride") options.spec.backgroundStride = static_cast<int>(value);
    if (flag == "--metric") {
      const std::string metric = argv[i + 1];
      options.spec.metric = metric == "landmark" ? GestureMetric::Landmark
                            : metric == "dtw"    ? GestureMetric::Dtw
                                                 : GestureMetric::Discriminant;
    }
    if (flag == "--tolerance") options.tolerance = static_cast<int>(value);
  }
  options.detector = defaultDetectorOptions(options.spec.metric);
  for (int i = 2; i + 1 < argc; ++i) {  // the flags again: they override the metric's defaults
    const std::string flag = argv[i];
    const double value = std::atof(argv[i + 1]);
    if (flag == "--peak") options.detector.peakFrames = static_cast<int>(value);
    if (flag == "--margin") options.detector.margin = value;
    if (flag == "--refractory") options.detector.refractoryFrames = static_cast<int>(value);
    if (flag == "--threshold") options.detector.threshold = value;
    if (flag == "--knob") {
      options.knob =
          std::string(argv[i + 1]) == "threshold" ? GestureKnob::Threshold : GestureKnob::Margin;
    }
  }
  options.values = defaultSweep(options.knob, options.spec.metric);
  if (perGesture && (curveOnly || options.knob != GestureKnob::Margin)) {
    std::fprintf(stderr, "--per-gesture-margins needs the inner selection over the margin\n");
    return 2;
  }
  if (grid && curveOnly) {
    std::fprintf(stderr, "--grid needs the inner selection\n");
    return 2;
  }
  // --grid: every pair of the threshold's and the margin's default sweeps.
  std::vector<GestureDetectorOptions> gridPairs;
  if (grid) {
    for (const double threshold : defaultSweep(GestureKnob::Threshold, options.spec.metric)) {
      for (const double margin : defaultSweep(GestureKnob::Margin, options.spec.metric)) {
        gridPairs.push_back(withKnob(withKnob(options.detector, GestureKnob::Threshold, threshold),
                                     GestureKnob::Margin, margin));
      }
    }
  }
  // Each held-out person at the pair chosen for precision (the rule of the one-knob selection),
  // then at the pair of the highest inner F1.
  std::array<GestureSweep, 2> atGrid;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(argv[1])) {
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Sequence> sequences;
  sequences.reserve(files.size());
  std::set<std::string> people;
  for (const auto& file : files) {
    Result<Capture> capture = readMsrc12(file);
    if (!capture) continue;
    Sequence& s = sequences.emplace_back(Sequence{std::move(*capture), {}});
    s.grouped.tagged.name = file.stem().string();
    s.grouped.group = performerOf(s.grouped.tagged.name);
    for (const FrameMarker& marker : s.capture.markers())
      s.grouped.tagged.actions.emplace_back(marker.frame, marker.label);
    people.insert(s.grouped.group);
  }
  for (Sequence& s : sequences)
    s.grouped.tagged.track = &s.capture.tracks()[0];
  std::printf("%zu sequences of %zu people\n", sequences.size(), people.size());
  const auto start = std::chrono::steady_clock::now();

  if (respond) {
    for (const std::string& person : people)
      measureResponse(sequences, person, options);
    std::printf(
        "response latency, action point to the character's first frame of the "
        "transition (threshold %.2f, margin %.2f):\n",
        options.detector.threshold, options.detector.margin);
    printDistribution("recognition (decision - action)", gRecognitionDelays);
    printDistribution("engine (first frame shown - decision)", gEngineDelays);
    std::vector<double> total;
    for (std::size_t i = 0; i < gRecognitionDelays.size(); ++i)
      total.push_back(gRecognitionDelays[i] + gEngineDelays[i]);
    printDistribution("total", total);
    return 0;
  }
  GestureSweep curve;
  GestureSweep atChosen;  // each held-out person at the setting chosen without them
  // Per-gesture margins, each way of choosing them from the inner folds (the default first).
  struct MarginRule {
    std::string name;
    std::function<std::vector<double>(const HeldOutTraces&, const GestureSweep&)> choose;
  };
  std::vector<MarginRule> rules;
  rules.push_back({gestureMinPrecision > 0.0
                       ? "search, inner precision >= " + std::to_string(gestureMinPrecision)
                       : std::string("search, inner precision >= the default margin's"),
                   [&](const HeldOutTraces& traces, const GestureSweep&) {
                     return searchGestureMargins(traces, options,
                                                 gestureMinPrecision > 0.0
                                                     ? std::optional<double>(gestureMinPrecision)
                                                     : std::nullopt);
                   }});
  for (const int gain : {5, 15}) {
    rules.push_back({"search, default's precision, steps of >= " + std::to_string(gain) + " hits",
                     [&options, gain](const HeldOutTraces& traces, const GestureSweep&) {
                       return searchGestureMargins(traces, options, std::nullopt, gain);
                     }});
  }
  for (const double floor : {0.8, 0.85}) {
    rules.push_back({"search, inner precision >= " + std::to_string(floor).substr(0, 4),
                     [&options, floor](const HeldOutTraces& traces, const GestureSweep&) {
                       return searchGestureMargins(traces, options, floor);
                     }});
  }
  rules.push_back({"each gesture's own precision >= 0.80 in the sweep",
                   [](const HeldOutTraces&, const GestureSweep& sweep) {
                     return perGestureMargins(sweep, 0.8);
                   }});
  std::vector<GestureSweep> atGestureMargins(rules.size());
  for (const std::string& person : people) {
    std::vector<const GroupedTrack*> training;
    std::vector<const GroupedTrack*> tests;
    std::vector<GroupedTrack> trainingCopies;
    for (const Sequence& s : sequences) {
      (s.grouped.group == person ? tests : training).push_back(&s.grouped);
      if (s.grouped.group != person) trainingCopies.push_back(s.grouped);
    }
    // Inner leave-one-person-out on the training people picks the knob's setting.
    std::size_t chosen = 0;
    std::vector<GestureScore> innerTotals;
    GestureSweep innerSweep;
    Result<HeldOutTraces> innerTraces = Status(StatusCode::Internal, "not run");
    if (!curveOnly) {
      innerTraces = traceLeaveOneGroupOut(trainingCopies, options.spec);
      if (!innerTraces) {
        std::fprintf(stderr, "%s\n", innerTraces.status().describe().c_str());
        return 1;
      }
      innerSweep.knob = options.knob;
      innerSweep.values = options.values;
      for (const double value : options.values) {
        innerSweep.perGesture.push_back(scoreTraces(
            *innerTraces, withKnob(options.detector, options.knob, value), options.tolerance));
      }
      innerTotals = innerSweep.totals();
      chosen = precisionOperatingPoint(innerTotals, minPrecision);
    }
    std::vector<TaggedTrack> trainingTagged;
    for (const GroupedTrack* track : training)
      trainingTagged.push_back(track->tagged);
    Result<GestureVocabulary> vocabulary =
        GestureVocabulary::fromTagged(trainingTagged, options.spec);
    if (!vocabulary) {
      std::fprintf(stderr, "%s\n", vocabulary.status().describe().c_str());
      return 1;
    }
    Result<GestureSweep> heldOut = sweepVocabulary(*vocabulary, tests, options);
    if (!heldOut) {
      std::fprintf(stderr, "%s\n", heldOut.status().describe().c_str());
      return 1;
    }
    curve.add(*heldOut);
    if (curveOnly) continue;
    if (grid) {
      std::vector<GestureScore> innerPairs;
      innerPairs.reserve(gridPairs.size());
      for (const GestureDetectorOptions& pair : gridPairs)
        innerPairs.push_back(totalScore(scoreTraces(*innerTraces, pair, options.tolerance)));
      std::size_t forF1 = 0;
      for (std::size_t k = 0; k < innerPairs.size(); ++k) {
        if (innerPairs[k].f1() > innerPairs[forF1].f1()) forF1 = k;
      }
      const std::array<std::size_t, 2> picks{precisionOperatingPoint(innerPairs, minPrecision),
                                             forF1};
      for (std::size_t rule = 0; rule < picks.size(); ++rule) {
        const GestureDetectorOptions& pair = gridPairs[picks[rule]];
        Result<std::vector<GestureScore>> scores =
            scoreVocabulary(*vocabulary, tests, pair, options.tolerance);
        if (!scores) {
          std::fprintf(stderr, "%s\n", scores.status().describe().c_str());
          return 1;
        }
        const GestureScore total = totalScore(*scores);
        std::printf(
            "held out %s, %s: threshold %.2f margin %.2f (inner precision %.3f, recall %.3f): "
            "precision %.3f, recall %.3f, F1 %.3f\n",
            person.c_str(), rule == 0 ? "pair for precision" : "pair for F1", pair.threshold,
            pair.margin, innerPairs[picks[rule]].precision(), innerPairs[picks[rule]].recall(),
            total.precision(), total.recall(), total.f1());
        GestureSweep fold;
        fold.values = {0.0};
        fold.perGesture = {std::move(*scores)};
        atGrid[rule].add(fold);
      }
    }
    if (perGesture) {
      for (std::size_t k = 0; k < rules.size(); ++k) {
        GestureDetectorOptions detector = options.detector;
        const auto chooseStart = std::chrono::steady_clock::now();
        detector.gestureMargins = rules[k].choose(*innerTraces, innerSweep);
        const double chooseSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - chooseStart).count();
        std::printf("held out %s, %s (%.1f s):", person.c_str(), rules[k].name.c_str(),
                    chooseSeconds);
        for (std::size_t g = 0; g < detector.gestureMargins.size(); ++g) {
          std::printf(" %s %.2f", vocabulary->gestures()[g].name.c_str(),
                      detector.gestureMargins[g]);
        }
        std::printf("\n");
        Result<std::vector<GestureScore>> scores =
            scoreVocabulary(*vocabulary, tests, detector, options.tolerance);
        if (!scores) {
          std::fprintf(stderr, "%s\n", scores.status().describe().c_str());
          return 1;
        }
        GestureSweep fold;
        fold.values = {static_cast<double>(k)};
        fold.perGesture = {std::move(*scores)};
        atGestureMargins[k].add(fold);
      }
    }
    GestureSweep at;
    at.knob = options.knob;
    at.values = {options.values[chosen]};
    at.perGesture = {heldOut->perGesture[chosen]};
    atChosen.add(at);
    const GestureScore score = totalScore(heldOut->perGesture[chosen]);
    std::printf(
        "held out %s: %s %.2f (inner precision %.3f, recall %.3f): precision %.3f, "
        "recall %.3f, F1 %.3f (%d actions, %d detections)\n",
        person.c_str(), toString(options.knob), options.values[chosen],
        innerTotals[chosen].precision(), innerTotals[chosen].recall(), score.precision(),
        score.recall(), score.f1(), score.actions, score.detections);
  }
  if (!curveOnly) {
    const std::vector<GestureScore>& chosenPerGesture = atChosen.perGesture.front();
    const GestureScore total = totalScore(chosenPerGesture);
    std::printf(
        "\nleave-one-person-out at the chosen settings: precision %.3f, recall %.3f, F1 %.3f "
        "(%d actions, %d detections)\n",
        total.precision(), total.recall(), total.f1(), total.actions, total.detections);
    printScores(chosenPerGesture);
  }
  if (grid) {
    for (std::size_t rule = 0; rule < atGrid.size(); ++rule) {
      const GestureScore total = totalScore(atGrid[rule].perGesture.front());
      std::printf(
          "\nleave-one-person-out, threshold and margin chosen together %s: precision %.3f, "
          "recall %.3f, F1 %.3f (%d actions, %d detections)\n",
          rule == 0 ? "for precision" : "for F1", total.precision(), total.recall(), total.f1(),
          total.actions, total.detections);
      printScores(atGrid[rule].perGesture.front());
    }
  }
  if (perGesture) {
    const auto defaultAt = static_cast<std::size_t>(
        std::find_if(curve.values.begin(), curve.values.end(),
                     [&](double m) { return std::abs(m - options.detector.margin) < 1e-9; }) -
        curve.values.begin());
    if (defaultAt < curve.values.size()) {
      const GestureScore global = totalScore(curve.perGesture[defaultAt]);
      std::printf(
          "\nheld out at the default margin %.2f for every gesture: precision %.3f, recall %.3f, "
          "F1 %.3f (%d detections)\n",
          options.detector.margin, global.precision(), global.recall(), global.f1(),
          global.detections);
      printScores(curve.perGesture[defaultAt]);
    }
    std::printf("\nheld out at per-gesture margins chosen on the inner folds:\n");
    for (std::size_t k = 0; k < rules.size(); ++k) {
      const GestureScore total = totalScore(atGestureMargins[k].perGesture.front());
      std::printf("  %-52s precision %.3f recall %.3f F1 %.3f (%d detections)\n",
                  rules[k].name.c_str(), total.precision(), total.recall(), total.f1(),
                  total.detections);
    }
    std::printf("\nper gesture at per-gesture margins (%s):\n", rules[0].name.c_str());
    printScores(atGestureMargins[0].perGesture.front());
  }
  std::printf("\nprecision/recall over the %s (held-out people, one setting for all):\n",
              toString(options.knob));
  const std::vector<GestureScore> totals = curve.totals();
  std::size_t best = 0;
  for (std::size_t t = 0; t < totals.size(); ++t) {
    std::printf("  %.2f: precision %.3f recall %.3f F1 %.3f\n", curve.values[t],
                totals[t].precision(), totals[t].recall(), totals[t].f1());
    if (totals[t].f1() > totals[best].f1()) best = t;
  }
  std::printf("\nper gesture at the best F1 (%s %.2f):\n", toString(options.knob),
              curve.values[best]);
  printScores(curve.perGesture[best]);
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
