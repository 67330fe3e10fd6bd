#include "segue/analysis/GestureEvaluation.h"

#include <omp.h>

#include <algorithm>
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
  (knob == GestureKnob::Margin ? detector.margin : detector.threshold) = value;
  return detector;
}

Result<GestureSweep> sweepVocabulary(const GestureVocabulary& vocabulary,
                                     const std::vector<const GroupedTrack*>& tests,
                                     const GestureEvaluationOptions& options) {
  std::vector<Result<GestureTrace>> traces(tests.size(), Status(StatusCode::Internal, "not run"));
#pragma omp parallel for schedule(dynamic)
  for (std::size_t i = 0; i < tests.size(); ++i)
    traces[i] = scoreTrack(vocabulary, *tests[i]->tagged.track);
  GestureSweep sweep;
  sweep.knob = options.knob;
  sweep.values = options.values;
  if (sweep.values.empty()) {
    sweep.values.push_back(options.knob == GestureKnob::Margin ? options.detector.margin
                                                               : options.detector.threshold);
  }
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

Result<GestureSweep> leaveOneGroupOut(const std::vector<GroupedTrack>& tracks,
                                      const GestureEvaluationOptions& options,
                                      const ProgressReporter& progress) {
  std::map<std::string, std::vector<const GroupedTrack*>> byGroup;
  for (const GroupedTrack& track : tracks)
    byGroup[track.group].push_back(&track);
  if (byGroup.size() < 2) {
    return Status(StatusCode::InvalidArgument,
                  "leave-one-person-out needs recordings of at least two people (found " +
                      std::to_string(byGroup.size()) + ")");
  }
  GestureSweep total;
  std::size_t done = 0;
  for (const auto& [group, heldOut] : byGroup) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "evaluation cancelled");
    progress.report(static_cast<double>(done) / static_cast<double>(byGroup.size()),
                    "holding out " + group);
    std::vector<const GroupedTrack*> training;
    for (const GroupedTrack& track : tracks) {
      if (track.group != group) training.push_back(&track);
    }
    Result<GestureSweep> sweep = sweepHeldOut(training, heldOut, options);
    if (!sweep) return sweep.status();
    // Vocabularies built without some gesture would list fewer; the protocol needs every
    // gesture performed by more than one person.
    if (!total.perGesture.empty() &&
        sweep->perGesture.front().size() != total.perGesture.front().size()) {
      return Status(StatusCode::InvalidArgument,
                    "without " + group +
                        " the vocabulary lacks a gesture: every gesture needs "
                        "examples of at least two people");
    }
    total.add(*sweep);
    ++done;
  }
  progress.report(1.0, "evaluated");
  return total;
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

}  // namespace segue
