#pragma once
// Gesture recognition measured the way MSRC-12's protocol asks: a vocabulary built from some
// people recognises others it has never seen, and detections within a tolerance of a tagged
// action point of the same gesture count. Shared by `segue recognize --evaluate` and the
// evaluation program under benchmarks/evaluation.

#include <optional>
#include <string>
#include <vector>

#include "segue/analysis/GestureRecognition.h"
#include "segue/util/Progress.h"

namespace segue {

// A tagged track and who performed it: held out together, so that the vocabulary never holds
// the held-out person.
struct GroupedTrack {
  TaggedTrack tagged;
  std::string group;
};

// The person an MSRC-12 file name names ("p3"), else the capture's own name: a recording whose
// performer is unknown is held out alone.
std::string performerOf(const std::string& captureName);

// The detector setting a sweep varies: the margin is the precision knob (the threshold is a
// loose gate that stops limiting well before the margin does).
enum class GestureKnob { Margin, Threshold };
const char* toString(GestureKnob knob);

struct GestureSweep {
  GestureKnob knob = GestureKnob::Margin;
  std::vector<double> values;
  std::vector<std::vector<GestureScore>> perGesture;  // per value, the vocabulary's gestures
  std::vector<GestureScore> totals() const;           // per value
  void add(const GestureSweep& other);                // same values and gestures
};

struct GestureEvaluationOptions {
  GestureFeatureSpec spec;
  GestureDetectorOptions detector;  // the knob's setting is replaced by each of `values`
  GestureKnob knob = GestureKnob::Margin;
  std::vector<double> values;  // empty: the detector's own
  int tolerance = 10;          // frames either side of an action point (333 ms at 30 Hz)
};

// The values a sweep covers: margins 0.5 .. 1.0; thresholds 0.2 .. 3.0 for the discriminant
// metric's spreads, 0.1 .. 0.8 torso lengths for the landmark metric.
std::vector<double> defaultSweep(GestureKnob knob, GestureMetric metric);
// `detector` with the knob set to `value`; the margin knob sets one margin for every gesture.
GestureDetectorOptions withKnob(GestureDetectorOptions detector, GestureKnob knob, double value);

// Every track of `tests` streamed frame by frame through `vocabulary`, its events scored with
// `detector` as it is (per-gesture margins included).
Result<std::vector<GestureScore>> scoreVocabulary(const GestureVocabulary& vocabulary,
                                                  const std::vector<const GroupedTrack*>& tests,
                                                  const GestureDetectorOptions& detector,
                                                  int tolerance);

// Every track of `tests` streamed frame by frame through `vocabulary`, its events scored at each
// value of the knob.
Result<GestureSweep> sweepVocabulary(const GestureVocabulary& vocabulary,
                                     const std::vector<const GroupedTrack*>& tests,
                                     const GestureEvaluationOptions& options);

// The same through a vocabulary built from `training` (the held-out protocol).
Result<GestureSweep> sweepHeldOut(const std::vector<const GroupedTrack*>& training,
                                  const std::vector<const GroupedTrack*>& tests,
                                  const GestureEvaluationOptions& options);

// Each group held out in turn against a vocabulary of all the others; the sums over groups.
// InvalidArgument with fewer than two groups. Cancellable between groups.
Result<GestureSweep> leaveOneGroupOut(const std::vector<GroupedTrack>& tracks,
                                      const GestureEvaluationOptions& options,
                                      const ProgressReporter& progress = {});

// The scores of every track through the vocabulary built without its group: what a
// leave-one-group-out needs to try many detector settings without scoring the streams again.
struct HeldOutTraces {
  struct Entry {
    const GroupedTrack* track = nullptr;
    std::size_t vocabulary = 0;  // the fold's, in `vocabularies`
    GestureTrace trace;
  };
  std::vector<GestureVocabulary> vocabularies;  // one per group, each without it
  std::vector<Entry> entries;
};
// InvalidArgument with fewer than two groups, or when a fold's vocabulary lacks a gesture.
Result<HeldOutTraces> traceLeaveOneGroupOut(const std::vector<GroupedTrack>& tracks,
                                            const GestureFeatureSpec& spec,
                                            const ProgressReporter& progress = {});
// Every entry's events at `detector`, summed per gesture.
std::vector<GestureScore> scoreTraces(const HeldOutTraces& traces,
                                      const GestureDetectorOptions& detector, int tolerance);

// The operating point for precision: the value with the highest recall whose precision reaches
// `minPrecision`; when none does, the one of the highest precision.
std::size_t precisionOperatingPoint(const std::vector<GestureScore>& totals, double minPrecision);

// Per gesture, the margin of a sweep of one margin for all at that gesture's own precision
// operating point (highest recall at precision >= minPrecision, else the most precise). Measured
// and not the default: a gesture's false detections in another's recordings were pre-empted there
// by the other's own event, so lowering the other's margin exposes them (docs/recognition.md).
std::vector<double> perGestureMargins(const GestureSweep& marginSweep, double minPrecision);

// Per-gesture margins searched on held-out traces, starting from options.detector's margin for
// every gesture: repeatedly the one change of one gesture's margin (to a value of
// options.values, the default sweep when empty) that most raises the pooled recall while the
// pooled precision stays at or above `minPrecision` (nullopt: the starting margin's own pooled
// precision, so the table never does worse than one margin for all on these folds). Every try
// runs the detector itself, so the gestures' interactions are counted. A step must gain at
// least `minGain` true positives (fewer, larger steps fit the folds' people less closely).
std::vector<double> searchGestureMargins(const HeldOutTraces& traces,
                                         const GestureEvaluationOptions& options,
                                         std::optional<double> minPrecision = std::nullopt,
                                         int minGain = 1);

// The per-gesture margins chosen on `tracks` alone: traceLeaveOneGroupOut, then
// searchGestureMargins. InvalidArgument with fewer than two groups.
Result<std::vector<double>> chooseGestureMargins(const std::vector<GroupedTrack>& tracks,
                                                 const GestureEvaluationOptions& options,
                                                 std::optional<double> minPrecision = std::nullopt,
                                                 const ProgressReporter& progress = {});

}  // namespace segue
