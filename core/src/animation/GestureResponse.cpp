#include "segue/animation/GestureResponse.h"

#include <algorithm>
#include <cmath>

namespace segue {

GestureResponder::GestureResponder(std::shared_ptr<const GestureVocabulary> vocabulary,
                                   GestureScorer scorer, std::shared_ptr<Animator> animator,
                                   TransitionPolicy policy, GestureDetectorOptions detector,
                                   TransitionMethod method, std::vector<int> clipOfGesture)
    : vocabulary_(std::move(vocabulary)),
      scorer_(std::move(scorer)),
      detector_(detector),
      animator_(std::move(animator)),
      policy_(std::move(policy)),
      method_(method),
      clipOfGesture_(std::move(clipOfGesture)) {}

Result<GestureResponder> GestureResponder::create(
    std::shared_ptr<const GestureVocabulary> vocabulary, const JointSet& streamJoints,
    std::shared_ptr<Animator> animator, TransitionPolicy policy,
    const GestureResponderOptions& options) {
  if (!vocabulary || !animator) {
    return Status(StatusCode::InvalidArgument, "a responder needs a vocabulary and an animator");
  }
  SEGUE_RETURN_IF_ERROR(policy.parameters().validate());
  Result<GestureScorer> scorer = GestureScorer::create(*vocabulary, streamJoints);
  if (!scorer) return scorer.status();
  std::vector<int> clips(vocabulary->gestures().size(), -1);
  for (const auto& entry : options.clipOfGesture) {
    const std::string& gesture = entry.first;
    const std::string& clip = entry.second;
    const auto& gestures = vocabulary->gestures();
    const auto found = std::find_if(gestures.begin(), gestures.end(),
                                    [&](const GestureClass& g) { return g.name == gesture; });
    if (found == gestures.end()) {
      return Status(StatusCode::InvalidArgument, "the vocabulary has no gesture '" + gesture +
                                                     "' to map to clip '" + clip + "'");
    }
    const std::optional<int> index = animator->library().find(clip);
    if (!index) {
      return Status(StatusCode::InvalidArgument, "gesture '" + gesture + "' is mapped to clip '" +
                                                     clip + "', which the library lacks (" +
                                                     animator->library().names() + ")");
    }
    clips[static_cast<std::size_t>(found - gestures.begin())] = *index;
  }
  return GestureResponder(std::move(vocabulary), std::move(*scorer), std::move(animator),
                          std::move(policy), options.detector, options.method, std::move(clips));
}

Status GestureResponder::push(double time, std::span<const Eigen::Vector3f> positions,
                              std::span<const TrackingState> states,
                              std::optional<GestureResponse>& response) {
  return respond(time, scorer_.push(positions, states), response);
}

Status GestureResponder::pushMissing(double time, std::optional<GestureResponse>& response) {
  return respond(time, scorer_.pushMissing(), response);
}

Status GestureResponder::respond(double time, std::span<const float> scores,
                                 std::optional<GestureResponse>& response) {
  response.reset();
  if (!std::isfinite(time)) {
    return Status(StatusCode::InvalidArgument, "a stream frame's time is not finite");
  }
  scores_.assign(scores.begin(), scores.end());
  const std::optional<GestureEvent> event = detector_.push(frame_++, scores);
  if (!event) return Status::ok();
  events_.push_back(*event);
  const int clip = clipOfGesture_[static_cast<std::size_t>(event->gesture)];
  if (clip < 0) return Status::ok();
  // The decision is made now, on this frame: the transition starts at its time.
  Result<TransitionDecision> decision = policy_.trigger(*animator_, time, clip, method_);
  if (!decision) return decision.status();
  response = GestureResponse{*event,
                             vocabulary_->gestures()[static_cast<std::size_t>(event->gesture)].name,
                             time, *decision};
  return Status::ok();
}

}  // namespace segue
