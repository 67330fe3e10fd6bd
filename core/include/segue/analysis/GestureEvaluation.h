#pragma once
// Gesture recognition measured the way MSRC-12's protocol asks: a vocabulary built from some
// people recognises others it has never seen, and detections within a tolerance of a tagged
// action point of the same gesture count. Shared by `segue recognize --evaluate` and the
// evaluation program under benchmarks/evaluation.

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
// `detector` with the knob set to `value`.
GestureDetectorOptions withKnob(GestureDetectorOptions detector, GestureKnob knob, double value);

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

// The operating point for precision: the value with the highest recall whose precision reaches
// `minPrecision`; when none does, the one of the highest precision.
std::size_t precisionOperatingPoint(const std::vector<GestureScore>& totals, double minPrecision);

}  // namespace segue
