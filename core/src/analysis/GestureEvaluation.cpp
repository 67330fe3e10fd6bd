#include "segue/analysis/GestureEvaluation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "segue/capture/Msrc12Reader.h"

namespace segue {

std::string performerOf(const std::string& captureName) {
  if (const std::optional<Msrc12Name> name = parseMsrc12Name(captureName)) {
    return "p" + std::to_string(name->person);
  }
  return captureName;
}

std::vector<GestureScore> GestureSweep::totals() const {
  std::vector<GestureScore> out;
  out.reserve(perGesture.size());
  for (const std::vector<GestureScore>& scores : perGesture)
    out.push_back(totalScore(scores));
  return out;
}

void GestureSweep::add(const GestureSweep& other) {
  if (perGesture.empty()) {
    *this = other;
    return;
  }
  for (std::size_t t = 0; t < perGesture.size() && t < other.perGesture.size(); ++t) {
    for (std::size_t g = 0; g < perGesture[t].size() && g < other.perGesture[t].size(); ++g) {
      GestureScore& into = perGesture[t][g];
      const GestureScore& from = other.perGesture[t][g];
      into.actions += from.actions;
      into.detections += from.detections;
      into.truePositives += from.truePositives;
      into.latencies.insert(into.latencies.end(), from.latencies.begin(), from.latencies.end());
    }
  }
}

const char* toString(GestureKnob knob) {
  return knob == GestureKnob::Margin ? "margin" : "threshold";
}

std::vector<double> defaultSweep(GestureKnob knob, GestureMetric metric) {
  const bool discriminant = metric == GestureMetric::Discriminant;
  int steps = 10;
  double low = 0.5;
  double step = 0.05;
  if (knob == GestureKnob::Threshold) {
    steps = discriminant ? 28 : 35;
    low = discriminant ? 0.2 : 0.1;
    step = discriminant ? 0.1 : 0.02;
  }
  std::vector<double> all;
  for (int i = 0; i <= steps; ++i)
    all.push_back(low + step * i);
  return all;
}

GestureDetectorOptions withKnob(GestureDetectorOptions detector, GestureKnob knob, double value) {
  if (knob == GestureKnob::Margin) {
    detector.margin = value;
    detector.gestureMargins.clear();
  } else {
    detector.threshold = value;
  }
  return detector;
}

Result<std::vector<GestureScore>> scoreVocabulary(const GestureVocabulary& vocabulary,
                                                  const std::vector<const GroupedTrack*>& tests,
                                                  const GestureDetectorOptions& detector,
                                                  int tolerance) {
  std::vector<Result<GestureTrace>> traces(tests.size(), Status(StatusCode::Internal, "not run"));
#pragma omp parallel for schedule(dynamic)
  for (std::size_t i = 0; i < tests.size(); ++i)
    traces[i] = scoreTrack(vocabulary, *tests[i]->tagged.track);
  std::vector<GestureScore> scores;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    if (!traces[i]) {
      return Status(traces[i].status().code(),
                    "'" + tests[i]->tagged.name + "': " + traces[i].status().message());
    }
    scoreEvents(vocabulary, detectEvents(*traces[i], detector), tests[i]->tagged.actions, tolerance,
                scores);
  }
  if (scores.empty()) scoreEvents(vocabulary, {}, {}, 0, scores);
  return scores;
}

namespace {

// The knob and the values a sweep runs over: the options' values, else the detector's own.
GestureSweep emptySweep(const GestureEvaluationOptions& options) {
  GestureSweep sweep;
  sweep.knob = options.knob;
  sweep.values = options.values;
  if (sweep.values.empty()) {
    sweep.values.push_back(options.knob == GestureKnob::Margin ? options.detector.margin
                                                               : options.detector.threshold);
  }
  return sweep;
}

}  // namespace

Result<GestureSweep> sweepVocabulary(const GestureVocabulary& vocabulary,
                                     const std::vector<const GroupedTrack*>& tests,
                                     const GestureEvaluationOptions& options) {
  std::vector<Result<GestureTrace>> traces(tests.size(), Status(StatusCode::Internal, "not run"));
#pragma omp parallel for schedule(dynamic)
  for (std::size_t i = 0; i < tests.size(); ++i)
    traces[i] = scoreTrack(vocabulary, *tests[i]->tagged.track);
  GestureSweep sweep = emptySweep(options);
  sweep.perGesture.resize(sweep.values.size());
  for (std::size_t t = 0; t < sweep.values.size(); ++t) {
    const GestureDetectorOptions detector =
        withKnob(options.detector, options.knob, sweep.values[t]);
    for (std::size_t i = 0; i < tests.size(); ++i) {
      if (!traces[i]) {
        return Status(traces[i].status().code(),
                      "'" + tests[i]->tagged.name + "': " + traces[i].status().message());
      }
      scoreEvents(vocabulary, detectEvents(*traces[i], detector), tests[i]->tagged.actions,
                  options.tolerance, sweep.perGesture[t]);
    }
    // A held-out set with no action of some gesture still lists it, so that sums line up.
    if (sweep.perGesture[t].empty()) scoreEvents(vocabulary, {}, {}, 0, sweep.perGesture[t]);
  }
  return sweep;
}

Result<GestureSweep> sweepHeldOut(const std::vector<const GroupedTrack*>& training,
                                  const std::vector<const GroupedTrack*>& tests,
                                  const GestureEvaluationOptions& options) {
  std::vector<TaggedTrack> tagged;
  tagged.reserve(training.size());
  for (const GroupedTrack* track : training)
    tagged.push_back(track->tagged);
  Result<GestureVocabulary> vocabulary = GestureVocabulary::fromTagged(tagged, options.spec);
  if (!vocabulary) return vocabulary.status();
  return sweepVocabulary(*vocabulary, tests, options);
}

Result<HeldOutTraces> traceLeaveOneGroupOut(const std::vector<GroupedTrack>& tracks,
                                            const GestureFeatureSpec& spec,
                                            const ProgressReporter& progress) {
  std::map<std::string, std::vector<const GroupedTrack*>> byGroup;
  for (const GroupedTrack& track : tracks)
    byGroup[track.group].push_back(&track);
  if (byGroup.size() < 2) {
    return Status(StatusCode::InvalidArgument,
                  "leave-one-person-out needs recordings of at least two people (found " +
                      std::to_string(byGroup.size()) + ")");
  }
  HeldOutTraces traces;
  traces.vocabularies.reserve(byGroup.size());
  for (const auto& [group, heldOut] : byGroup) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "evaluation cancelled");
    progress.report(
        static_cast<double>(traces.vocabularies.size()) / static_cast<double>(byGroup.size()),
        "holding out " + group);
    std::vector<TaggedTrack> training;
    for (const GroupedTrack& track : tracks) {
      if (track.group != group) training.push_back(track.tagged);
    }
    Result<GestureVocabulary> vocabulary = GestureVocabulary::fromTagged(training, spec);
    if (!vocabulary) return vocabulary.status();
    // Vocabularies built without some gesture would list fewer; the protocol needs every
    // gesture performed by more than one person.
    if (!traces.vocabularies.empty() &&
        vocabulary->gestures().size() != traces.vocabularies.front().gestures().size()) {
      return Status(StatusCode::InvalidArgument,
                    "without " + group +
                        " the vocabulary lacks a gesture: every gesture needs "
                        "examples of at least two people");
    }
    traces.vocabularies.push_back(std::move(*vocabulary));
    const GestureVocabulary& fold = traces.vocabularies.back();
    // A structured binding cannot be named inside an OpenMP region (clang): a plain reference.
    const std::vector<const GroupedTrack*>& streamed = heldOut;
    std::vector<Result<GestureTrace>> scored(streamed.size(),
                                             Status(StatusCode::Internal, "not run"));
#pragma omp parallel for schedule(dynamic)
    for (std::size_t i = 0; i < streamed.size(); ++i)
      scored[i] = scoreTrack(fold, *streamed[i]->tagged.track);
    for (std::size_t i = 0; i < heldOut.size(); ++i) {
      if (!scored[i]) {
        return Status(scored[i].status().code(),
                      "'" + heldOut[i]->tagged.name + "': " + scored[i].status().message());
      }
      traces.entries.push_back({heldOut[i], traces.vocabularies.size() - 1, std::move(*scored[i])});
    }
  }
  progress.report(1.0, "evaluated");
  return traces;
}

std::vector<GestureScore> scoreTraces(const HeldOutTraces& traces,
                                      const GestureDetectorOptions& detector, int tolerance) {
  std::vector<GestureScore> scores;
  for (const HeldOutTraces::Entry& entry : traces.entries) {
    scoreEvents(traces.vocabularies[entry.vocabulary], detectEvents(entry.trace, detector),
                entry.track->tagged.actions, tolerance, scores);
  }
  if (scores.empty() && !traces.vocabularies.empty())
    scoreEvents(traces.vocabularies.front(), {}, {}, 0, scores);
  return scores;
}

Result<GestureSweep> leaveOneGroupOut(const std::vector<GroupedTrack>& tracks,
                                      const GestureEvaluationOptions& options,
                                      const ProgressReporter& progress) {
  Result<HeldOutTraces> traces = traceLeaveOneGroupOut(tracks, options.spec, progress);
  if (!traces) return traces.status();
  GestureSweep sweep = emptySweep(options);
  for (const double value : sweep.values) {
    sweep.perGesture.push_back(
        scoreTraces(*traces, withKnob(options.detector, options.knob, value), options.tolerance));
  }
  return sweep;
}

std::size_t precisionOperatingPoint(const std::vector<GestureScore>& totals, double minPrecision) {
  std::size_t chosen = 0;
  bool reached = false;
  for (std::size_t t = 0; t < totals.size(); ++t) {
    const GestureScore& score = totals[t];
    if (score.detections == 0) continue;
    if (score.precision() >= minPrecision) {
      if (!reached || score.recall() > totals[chosen].recall()) chosen = t;
      reached = true;
    } else if (!reached && score.precision() > totals[chosen].precision()) {
      chosen = t;
    }
  }
  return chosen;
}

std::vector<double> perGestureMargins(const GestureSweep& marginSweep, double minPrecision) {
  std::vector<double> margins;
  if (marginSweep.perGesture.empty()) return margins;
  for (std::size_t g = 0; g < marginSweep.perGesture.front().size(); ++g) {
    std::vector<GestureScore> row;  // this gesture at each margin
    row.reserve(marginSweep.values.size());
    for (const std::vector<GestureScore>& scores : marginSweep.perGesture)
      row.push_back(scores[g]);
    margins.push_back(marginSweep.values[precisionOperatingPoint(row, minPrecision)]);
  }
  return margins;
}

namespace {

// Pooled precision and recall of one table on the traces, ordered by the search's aim: a table
// that keeps the precision floor beats one that does not; among those that keep it, the higher
// recall (then precision); among those that do not, the higher precision.
struct TableScore {
  bool keepsFloor = false;
  int truePositives = 0;
  int detections = 0;
  double precision = 0.0;

  bool betterThan(const TableScore& other) const {
    if (keepsFloor != other.keepsFloor) return keepsFloor;
    if (keepsFloor && truePositives != other.truePositives)
      return truePositives > other.truePositives;
    return precision > other.precision + 1e-12;
  }
};

TableScore scoreTable(const HeldOutTraces& traces, const GestureDetectorOptions& detector,
                      int tolerance, double floor) {
  const GestureScore total = totalScore(scoreTraces(traces, detector, tolerance));
  return {total.precision() >= floor, total.truePositives, total.detections, total.precision()};
}

}  // namespace

std::vector<double> searchGestureMargins(const HeldOutTraces& traces,
                                         const GestureEvaluationOptions& options,
                                         std::optional<double> minPrecision, int minGain) {
  if (traces.vocabularies.empty()) return {};
  const std::vector<double> grid = options.values.empty()
                                       ? defaultSweep(GestureKnob::Margin, options.spec.metric)
                                       : options.values;
  GestureDetectorOptions detector = options.detector;
  detector.gestureMargins.assign(traces.vocabularies.front().gestures().size(),
                                 options.detector.margin);
  const double floor = minPrecision.value_or(
      totalScore(scoreTraces(traces, detector, options.tolerance)).precision());
  TableScore current = scoreTable(traces, detector, options.tolerance, floor);
  // Steepest ascent, one gesture's margin at a time: every step is a measured gain, and it stops
  // where no single change helps. Bounded, as each step adds a true positive or precision.
  for (int step = 0; step < 1000; ++step) {
    std::optional<std::pair<std::size_t, double>> bestChange;
    TableScore best = current;
    for (std::size_t g = 0; g < detector.gestureMargins.size(); ++g) {
      const double kept = detector.gestureMargins[g];
      for (const double margin : grid) {
        if (std::abs(margin - kept) < 1e-9) continue;
        detector.gestureMargins[g] = margin;
        const TableScore tried = scoreTable(traces, detector, options.tolerance, floor);
        const bool enough = !tried.keepsFloor || !current.keepsFloor ||
                            tried.truePositives >= current.truePositives + minGain;
        if (enough && tried.betterThan(best)) {
          best = tried;
          bestChange = {g, margin};
        }
      }
      detector.gestureMargins[g] = kept;
    }
    if (!bestChange) break;
    detector.gestureMargins[bestChange->first] = bestChange->second;
    current = best;
  }
  return detector.gestureMargins;
}

Result<std::vector<double>> chooseGestureMargins(const std::vector<GroupedTrack>& tracks,
                                                 const GestureEvaluationOptions& options,
                                                 std::optional<double> minPrecision,
                                                 const ProgressReporter& progress) {
  Result<HeldOutTraces> traces = traceLeaveOneGroupOut(tracks, options.spec, progress);
  if (!traces) return traces.status();
  return searchGestureMargins(*traces, options, minPrecision);
}

}  // namespace segue
