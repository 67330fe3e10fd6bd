#pragma once
// The live loop of the transition paper (Kinect-based interactive animation): a person's
// skeleton stream in, a character that answers out. Each frame of the person goes through the
// gesture recogniser; a recognised gesture triggers, at that very frame's time, the transition
// to the clip it is mapped to by the paper's policy (T, fade length, similarity weight). The
// engine adds no delay of its own: the character's pose at the decision time already holds the
// target (tested), so the response latency is the recognition's.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "segue/analysis/GestureRecognition.h"
#include "segue/animation/Animator.h"
#include "segue/animation/TransitionPolicy.h"

namespace segue {

struct GestureResponse {
  GestureEvent event;
  std::string gesture;
  double time = 0.0;  // stream time of the decision: when the character's transition starts
  TransitionDecision decision;
};

struct GestureResponderOptions {
  GestureDetectorOptions detector;
  TransitionMethod method = TransitionMethod::Policy;
  // Gesture name -> clip name of the animator's library; gestures not listed are recognised
  // (and reported) but start nothing.
  std::vector<std::pair<std::string, std::string>> clipOfGesture;
};

class GestureResponder {
 public:
  // InvalidArgument naming the problem: the stream's joint set is not the vocabulary's, a
  // mapping names a gesture the vocabulary lacks or a clip the library lacks.
  static Result<GestureResponder> create(std::shared_ptr<const GestureVocabulary> vocabulary,
                                         const JointSet& streamJoints,
                                         std::shared_ptr<Animator> animator,
                                         TransitionPolicy policy,
                                         const GestureResponderOptions& options);

  // The person's next frame at stream time `time` (increasing). `response` receives the
  // transition it started, if any: a recognised gesture with no clip, or one whose trigger the
  // engine refused, starts none (the latter is the Status).
  Status push(double time, std::span<const Eigen::Vector3f> positions,
              std::span<const TrackingState> states, std::optional<GestureResponse>& response);
  // A frame without a skeleton (the person left the view): the recogniser stays silent until
  // it has seen a full window again.
  Status pushMissing(double time, std::optional<GestureResponse>& response);

  // The last frame's scores: one per gesture, then the background (NaN while silent).
  std::span<const float> scores() const { return scores_; }
  const GestureVocabulary& vocabulary() const { return *vocabulary_; }
  const Animator& animator() const { return *animator_; }
  // Events recognised so far, with or without a transition.
  const std::vector<GestureEvent>& events() const { return events_; }

 private:
  GestureResponder(std::shared_ptr<const GestureVocabulary> vocabulary, GestureScorer scorer,
                   std::shared_ptr<Animator> animator, TransitionPolicy policy,
                   GestureDetectorOptions detector, TransitionMethod method,
                   std::vector<int> clipOfGesture);
  Status respond(double time, std::span<const float> scores,
                 std::optional<GestureResponse>& response);

  std::shared_ptr<const GestureVocabulary> vocabulary_;
  GestureScorer scorer_;
  GestureDetector detector_;
  std::shared_ptr<Animator> animator_;
  TransitionPolicy policy_;
  TransitionMethod method_;
  std::vector<int> clipOfGesture_;  // by gesture index; -1: none
  std::vector<float> scores_;
  std::vector<GestureEvent> events_;
  std::int64_t frame_ = 0;
};

}  // namespace segue
