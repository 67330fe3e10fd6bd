#pragma once
// Online gesture recognition: the character of the transition paper (Kinect-based interactive
// animation) answers what the person does, so each new motion must be recognised the moment it
// happens.
//
// A gesture is defined by examples: windows of body-normalised poses ending a fixed number of
// frames after a tagged action point (MSRC-12 tagstreams, a capture's markers). The recogniser
// consumes a skeleton stream frame by frame: a scorer gives, per gesture, the distance of the
// window ending at the current frame to the gesture's nearest example; a detector turns the
// scores into events at the lowest point of each dip below a threshold. Splitting the two lets
// an evaluation score a stream once and sweep the detector's thresholds cheaply.
//
// Person independence: poses are taken relative to the hip centre, turned about the vertical so
// the shoulders and hips face one way (the person's heading relative to the sensor drops out),
// and divided by the torso length (hip centre to shoulder centre: body size drops out).

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "segue/analysis/SubsequenceDtw.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/skeleton/JointSet.h"
#include "segue/util/Status.h"

namespace segue {

// How a window is compared with the examples.
enum class GestureMetric {
  // Mean landmark distance in torso lengths over the window's poses: every landmark and every
  // moment weighs the same.
  Landmark,
  // Euclidean distance after a linear discriminant projection learnt from the examples (the
  // gestures and the background as classes): the directions that tell gestures apart, scaled to
  // their spread within a gesture. Scores are in those spreads (root mean square per axis).
  Discriminant,
  // Open-begin subsequence DTW (SPRING) of the stream against every example, pose by pose
  // (segue/analysis/SubsequenceDtw.h): the alignment cost of the whole example to the stretch of
  // the stream ending now, per template pose, in mean landmark distances (torso lengths). The
  // examples are sampled every sampleStride frames, and so is the stream's warping. Gestures
  // only: the background and near misses are not scored (the score after the gestures is NaN).
  Dtw,
};

struct GestureFeatureSpec {
  // Hands, elbows, head, knees and feet: what gestures move, present in every built-in set.
  static std::vector<Anatomy> defaultJoints() {
    return {Anatomy::HandLeft,   Anatomy::HandRight, Anatomy::ElbowLeft,
            Anatomy::ElbowRight, Anatomy::Head,      Anatomy::KneeLeft,
            Anatomy::KneeRight,  Anatomy::FootLeft,  Anatomy::FootRight};
  }
  std::vector<Anatomy> joints = defaultJoints();
  // Measured on MSRC-12 leave-one-person-out (benchmarks/evaluation/evaluate_recognition).
  int windowSamples = 12;  // poses per window
  int sampleStride = 4;    // frames between them: a window spans (samples - 1) * stride + 1
  // The example window ends this many frames after the action point: the recogniser has seen
  // the movement through the action, and its events come about this late.
  int detectionOffset = 0;
  // Windows that are no gesture (the rest pose, the way into and out of a gesture): every
  // backgroundStride-th frame at least backgroundGap frames from any tagged action. A candidate
  // must beat them too, which is what keeps a person standing still from triggering anything.
  int backgroundStride = 15;
  int backgroundGap = 20;
  GestureMetric metric = GestureMetric::Discriminant;
  // Examples whose distances are averaged into a gesture's score (fewer when it has fewer): one
  // odd example (a tag set late, a person who paused) does not decide alone.
  int nearest = 3;
  // Discriminant metric: added to the within-gesture covariance, as a fraction of its mean
  // variance, so that directions no example varies in do not dominate.
  double ridge = 0.3;
  // Windows this many frames before and after each action point form classes of their own
  // ("G1 early 24", "G1 late 24") that never trigger: a detection must beat them too, so that
  // events come at the action point and not on the way into or out of the gesture.
  std::vector<int> nearMissOffsets = {24};

  int windowFrames() const { return (windowSamples - 1) * sampleStride + 1; }
  Status validate() const;
};

// Body-normalised poses of one joint set, frame by frame.
class GesturePoseNormaliser {
 public:
  // NotFound naming the landmark when the joint set lacks one the spec needs (or the hips and
  // shoulders that normalisation needs).
  static Result<GesturePoseNormaliser> create(const JointSet& joints,
                                              const GestureFeatureSpec& spec);
  int featureSize() const { return static_cast<int>(featureJoints_.size()) * 3; }
  // Writes featureSize() floats; false (nothing written) when the frame has no usable skeleton:
  // a needed joint not tracked, or a degenerate torso.
  bool normalise(std::span<const Eigen::Vector3f> positions, std::span<const TrackingState> states,
                 float* out) const;

 private:
  std::vector<int> featureJoints_;
  int hipLeft_ = -1, hipRight_ = -1, shoulderLeft_ = -1, shoulderRight_ = -1;
  int pelvis_ = -1;          // -1: the hips' midpoint
  int shoulderCentre_ = -1;  // -1: the shoulders' midpoint
};

struct GestureExample {
  std::string source;  // capture or file it came from
  std::int64_t actionFrame = 0;
  std::vector<float> window;  // windowSamples x featureSize, oldest pose first
};

struct GestureClass {
  std::string name;
  std::vector<GestureExample> examples;
};

// A labelled skeleton track: the frames at which each gesture's action happens.
struct TaggedTrack {
  std::string name;
  const SkeletonTrack* track = nullptr;
  std::vector<std::pair<std::int64_t, std::string>> actions;  // frame, gesture name
};

class GestureVocabulary {
 public:
  // Examples from every tagged action whose window lies within the track and has a skeleton
  // throughout (others are skipped and counted in `skipped`). Gestures sorted by name. The
  // joint set is the first track's; every track must have the same.
  static Result<GestureVocabulary> fromTagged(std::span<const TaggedTrack> tracks,
                                              const GestureFeatureSpec& spec,
                                              int* skipped = nullptr);
  static Result<GestureVocabulary> read(const std::filesystem::path& file);
  Status write(const std::filesystem::path& file) const;
  std::string toJson() const;
  static Result<GestureVocabulary> fromJson(std::string_view text, const std::string& where);

  const GestureFeatureSpec& spec() const { return spec_; }
  const std::string& jointSetName() const { return jointSetName_; }
  const std::vector<GestureClass>& gestures() const { return gestures_; }
  const std::vector<GestureExample>& background() const { return background_; }
  const std::vector<GestureClass>& nearMisses() const { return nearMisses_; }
  // Per gesture (in gestures()' order), the detector margin chosen for it when the vocabulary
  // was built (GestureDetectorOptions::gestureMargins); empty when none was chosen.
  const std::vector<double>& gestureMargins() const { return gestureMargins_; }
  // InvalidArgument unless empty or one margin in (0, 1] per gesture.
  Status setGestureMargins(std::vector<double> margins);
  int featureSize() const { return featureSize_; }
  std::size_t exampleCount() const;

  // Discriminant metric: the projection (rows: axes, columns: window entries) and every class's
  // projected examples (columns): the gestures, the background (when it has windows), the near
  // misses. Empty for the landmark metric.
  const Eigen::MatrixXf& projection() const { return projection_; }
  const std::vector<Eigen::MatrixXf>& projectedExamples() const { return projected_; }
  // DTW metric: the gestures' examples as templates (classes: gestures() in order). Empty for
  // the other metrics.
  const DtwTemplateSet& dtwTemplates() const { return dtwTemplates_; }

 private:
  // Derives what the metric needs from the examples (after they are built or read).
  Status prepareMetric();

  GestureFeatureSpec spec_;
  std::string jointSetName_;
  int featureSize_ = 0;
  std::vector<GestureClass> gestures_;
  std::vector<GestureExample> background_;
  Eigen::MatrixXf projection_;
  std::vector<Eigen::MatrixXf> projected_;
  DtwTemplateSet dtwTemplates_;
  std::vector<GestureClass> nearMisses_;
  std::vector<double> gestureMargins_;
};

// Per frame, per gesture: the mean landmark distance (torso lengths) between the window ending
// at this frame and the gesture's nearest example, then (one more entry) the nearest background
// window. NaN until a full window with a skeleton in every sampled frame has been seen. The DTW
// metric gives, per gesture, its examples' alignment costs ending at this frame (NaN only for a
// frame without a skeleton) and NaN for the background.
class GestureScorer {
 public:
  // InvalidArgument when the joint set is not the vocabulary's (by name) or lacks a landmark.
  static Result<GestureScorer> create(const GestureVocabulary& vocabulary, const JointSet& joints);
  // The next frame of the stream. Returns its scores: one per gesture, then the background.
  std::span<const float> push(std::span<const Eigen::Vector3f> positions,
                              std::span<const TrackingState> states);
  // A frame without a skeleton (the person left the view): scores are NaN until a full window
  // has been seen again.
  std::span<const float> pushMissing();
  int gestureCount() const {
    return static_cast<int>(scores_.size()) - 1;
  }  // without the background

 private:
  GestureScorer(const GestureVocabulary& vocabulary, GesturePoseNormaliser normaliser);
  std::span<const float> score();

  const GestureVocabulary* vocabulary_ = nullptr;
  GesturePoseNormaliser normaliser_;
  std::vector<float> history_;      // ring of windowFrames poses
  std::vector<char> historyValid_;  // by slot
  std::int64_t pushed_ = 0;
  std::vector<float> window_;
  Eigen::VectorXf projectedWindow_;
  SubsequenceDtw dtw_;  // the DTW metric's columns
  std::vector<float> scores_;
};

struct GestureDetectorOptions {
  // A score below this may be an event: a loose gate, in within-gesture spreads for the
  // discriminant metric (the default; defaultDetectorOptions gives the landmark metric's).
  double threshold = 2.0;
  // ... when it is at most this times the next gesture's and every non-triggering class's score
  // (background, near misses). The precision knob: lower is surer and rarer.
  double margin = 0.8;
  // Per gesture (the vocabulary's order), the margin that replaces `margin` for that gesture
  // when it is the best: gestures whose windows lie close to another's rarely win by the global
  // margin, others stay precise well beyond it. Empty: `margin` for every gesture.
  std::vector<double> gestureMargins;
  int peakFrames = 2;         // look-ahead to find the dip's lowest point (declared latency)
  int refractoryFrames = 20;  // after an event, none for this many frames

  double marginOf(int gesture) const {
    return static_cast<std::size_t>(gesture) < gestureMargins.size()
               ? gestureMargins[static_cast<std::size_t>(gesture)]
               : margin;
  }
};

// The measured operating point of each metric (docs/recognition.md).
GestureDetectorOptions defaultDetectorOptions(GestureMetric metric);
// `options` with the vocabulary's per-gesture margins, when it has them and `options` has none.
GestureDetectorOptions detectorOptionsFor(const GestureVocabulary& vocabulary,
                                          GestureDetectorOptions options);

struct GestureEvent {
  int gesture = 0;
  std::int64_t frame = 0;         // the frame at which it is emitted (stream time of the decision)
  std::int64_t matchedFrame = 0;  // the frame whose window matched (peakFrames or fewer before)
  double distance = 0.0;
  // 1 - distance / the runner-up's (next gesture, background, near miss), in
  // [1 - the gesture's margin, 1]: how clearly this gesture won.
  double confidence = 0.0;
};

// Turns score streams into events: within a dip of one gesture's score below the threshold
// (and below its margin times every other gesture's and the background's score), the lowest
// point, once peakFrames frames later have not gone lower. Silent while scores are NaN.
class GestureDetector {
 public:
  explicit GestureDetector(GestureDetectorOptions options) : options_(options) {}
  // Scores of frame `frame` (frames in increasing order): one per gesture, then the background
  // (as GestureScorer gives them). Returns the event decided now, if any.
  std::optional<GestureEvent> push(std::int64_t frame, std::span<const float> scores);

 private:
  GestureDetectorOptions options_;
  std::optional<GestureEvent> pending_;
  std::int64_t quietUntil_ = -1;
};

// Scores and detects a whole track at once (what an evaluation or `segue recognize` does).
struct GestureTrace {
  std::vector<float> scores;  // frames x (gestures + 1): the background last
  int gestures = 0;
};
Result<GestureTrace> scoreTrack(const GestureVocabulary& vocabulary, const SkeletonTrack& track);
std::vector<GestureEvent> detectEvents(const GestureTrace& trace,
                                       const GestureDetectorOptions& options);

// Events against tagged actions: a detection matches an unmatched action of its gesture within
// `tolerance` frames; other detections are false positives.
struct GestureScore {
  std::string name;
  int actions = 0;
  int detections = 0;
  int truePositives = 0;
  std::vector<std::int64_t> latencies;  // detection frame - action frame, per true positive
  double precision() const {
    return detections > 0 ? static_cast<double>(truePositives) / detections : 1.0;
  }
  double recall() const { return actions > 0 ? static_cast<double>(truePositives) / actions : 0.0; }
  double f1() const {
    const double p = precision();
    const double r = recall();
    return p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
  }
};
// Adds one track's events to `scores` (indexed by the vocabulary's gestures; actions of a
// gesture not in it are ignored).
void scoreEvents(const GestureVocabulary& vocabulary, std::span<const GestureEvent> events,
                 std::span<const std::pair<std::int64_t, std::string>> actions, int tolerance,
                 std::vector<GestureScore>& scores);
GestureScore totalScore(std::span<const GestureScore> scores);

}  // namespace segue
