#include "response/ResponseSession.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace segue::app {
namespace {

// The `preferred` skeleton (the sensor's, or the one fitted to the depth), else the other,
// else any.
const SkeletonTrack* personTrackOf(const Capture& capture,
                                   TrackRole preferred = TrackRole::Sensor) {
  const TrackRole other = preferred == TrackRole::Sensor ? TrackRole::Fitted : TrackRole::Sensor;
  if (const SkeletonTrack* track = capture.track(preferred)) return track;
  if (const SkeletonTrack* track = capture.track(other)) return track;
  return capture.tracks().empty() ? nullptr : &capture.tracks().front();
}

}  // namespace

Result<std::shared_ptr<const GestureVocabulary>> ResponseSession::vocabularyFromCaptures(
    const std::vector<std::shared_ptr<const Capture>>& captures, int person,
    const std::vector<MarkedAction>& marked, TrackRole preferred) {
  std::vector<TaggedTrack> tagged;
  for (std::size_t k = 0; k < captures.size(); ++k) {
    if (static_cast<int>(k) == person || !captures[k]) continue;
    const Capture& capture = *captures[k];
    const SkeletonTrack* track = personTrackOf(capture, preferred);
    if (track == nullptr) continue;
    TaggedTrack entry{capture.name(), track, {}};
    for (const FrameMarker& marker : capture.markers())
      entry.actions.emplace_back(marker.frame, marker.label);
    for (const MarkedAction& action : marked) {
      if (action.capture == static_cast<int>(k))
        entry.actions.emplace_back(action.frame, action.gesture);
    }
    if (!entry.actions.empty()) tagged.push_back(std::move(entry));
  }
  if (tagged.empty()) {
    return Status(StatusCode::InvalidArgument,
                  "no capture but the person's has a tagged action to learn gestures from: mark "
                  "actions with 'Add example' (or use captures whose markers name a gesture at "
                  "its action point, as MSRC-12's tags do)");
  }
  Result<GestureVocabulary> vocabulary = GestureVocabulary::fromTagged(tagged, {});
  if (!vocabulary) return vocabulary.status();
  return std::make_shared<const GestureVocabulary>(std::move(*vocabulary));
}

Result<ResponseSession> ResponseSession::make(std::shared_ptr<const PreviewLibrary> library,
                                              std::shared_ptr<const GestureVocabulary> vocabulary,
                                              const JointSet& personJoints,
                                              std::vector<int> clipOfGesture,
                                              const TransitionParameters& transition) {
  if (!library || !library->library) {
    return Status(StatusCode::InvalidArgument, "the character has no clips yet");
  }
  if (!vocabulary) {
    return Status(StatusCode::InvalidArgument, "choose a person and a gesture vocabulary");
  }
  if (clipOfGesture.size() != vocabulary->gestures().size()) {
    return Status(StatusCode::InvalidArgument,
                  "the gesture-to-clip map does not fit the vocabulary");
  }
  ResponseSession session;
  session.library_ = std::move(library);
  session.vocabulary_ = std::move(vocabulary);
  session.clipOfGesture_ = std::move(clipOfGesture);
  session.transition_ = transition;
  // The vocabulary's own margins where it has them (chosen for it), else the default detector.
  session.detector_ = detectorOptionsFor(
      *session.vocabulary_, defaultDetectorOptions(session.vocabulary_->spec().metric));
  const ClipLibrary& clips = *session.library_->library;
  GestureResponderOptions options;
  options.detector = session.detector_;
  for (std::size_t g = 0; g < session.clipOfGesture_.size(); ++g) {
    const int clip = session.clipOfGesture_[g];
    if (clip < 0) continue;
    if (clip >= clips.size()) {
      return Status(StatusCode::InvalidArgument, "gesture mapped to a clip the library lacks");
    }
    options.clipOfGesture.emplace_back(session.vocabulary_->gestures()[g].name,
                                       clips.clip(clip).name());
  }
  // The character waits in the first clip until the person does something.
  session.animator_ = std::make_shared<Animator>(session.library_->library, AnimatorOptions{});
  SEGUE_RETURN_IF_ERROR(session.animator_->play(0.0, 0));
  Result<GestureResponder> responder =
      GestureResponder::create(session.vocabulary_, personJoints, session.animator_,
                               TransitionPolicy(transition, session.library_->similarity), options);
  if (!responder) return responder.status();
  session.responder_.emplace(std::move(*responder));
  session.scratch_ = session.animator_->makeScratch();
  return session;
}

Result<ResponseSession> ResponseSession::create(std::shared_ptr<const PreviewLibrary> library,
                                                std::shared_ptr<const GestureVocabulary> vocabulary,
                                                std::shared_ptr<const Capture> person,
                                                std::vector<int> clipOfGesture,
                                                const TransitionParameters& transition) {
  if (!person)
    return Status(StatusCode::InvalidArgument, "choose a person and a gesture vocabulary");
  const SkeletonTrack* track = personTrackOf(*person);
  if (track == nullptr || track->frameCount() == 0) {
    return Status(StatusCode::InvalidArgument,
                  "capture '" + person->name() + "' has no skeleton to recognise gestures in");
  }
  Result<ResponseSession> made = make(std::move(library), std::move(vocabulary), track->jointSet(),
                                      std::move(clipOfGesture), transition);
  if (!made) return made.status();
  ResponseSession& session = *made;
  session.person_ = std::move(person);
  session.track_ = track;
  const double start = track->timestamp(0);
  for (const FrameMarker& marker : session.person_->markers()) {
    const auto& gestures = session.vocabulary_->gestures();
    const bool known = std::any_of(gestures.begin(), gestures.end(),
                                   [&](const GestureClass& g) { return g.name == marker.label; });
    if (known && marker.frame >= 0 && marker.frame < track->frameCount()) {
      session.tagged_.emplace_back(track->timestamp(marker.frame) - start,
                                   QString::fromStdString(marker.label));
    }
  }
  return made;
}

Result<ResponseSession> ResponseSession::createLive(
    std::shared_ptr<const PreviewLibrary> library,
    std::shared_ptr<const GestureVocabulary> vocabulary, std::string source,
    std::vector<int> clipOfGesture, const TransitionParameters& transition) {
  Result<ResponseSession> made = make(std::move(library), std::move(vocabulary),
                                      JointSet::kinectV1(), std::move(clipOfGesture), transition);
  if (!made) return made.status();
  made->liveSource_ = source;
  made->liveTrack_.emplace(std::move(source), TrackRole::Fitted,
                           sharedJointSet(JointSet::kinectV1()));
  return made;
}

std::string ResponseSession::personName() const {
  return person_ ? person_->name() : liveSource_;
}

double ResponseSession::duration() const {
  if (!track_) return time_;
  return track_->frameCount() > 0
             ? track_->timestamp(track_->frameCount() - 1) - track_->timestamp(0)
             : 0.0;
}

void ResponseSession::feed(double at, std::span<const Eigen::Vector3f> positions,
                           std::span<const TrackingState> states) {
  const auto gestures = static_cast<std::size_t>(vocabulary_->gestures().size());
  std::optional<GestureResponse> response;
  const std::size_t eventsBefore = responder_->events().size();
  const Status pushed = positions.empty() ? responder_->pushMissing(at, response)
                                          : responder_->push(at, positions, states, response);
  frameTimes_.push_back(at);
  if (liveTrack_) {
    const auto joints = static_cast<std::size_t>(liveTrack_->jointCount());
    static const std::vector<float> kNoConfidence(joints, 0.0F);
    static const std::vector<float> kConfident(joints, 1.0F);
    static const std::vector<TrackingState> kNotTracked(joints, TrackingState::NotTracked);
    static const std::vector<Eigen::Vector3f> kNowhere(joints, Eigen::Vector3f::Zero());
    if (positions.size() == joints) {
      liveTrack_->appendFrame(at, positions, states, kConfident);
    } else {
      liveTrack_->appendFrame(at, kNowhere, kNotTracked, kNoConfidence);
    }
  }
  const std::span<const float> scores = responder_->scores();
  for (std::size_t g = 0; g < gestures; ++g) {
    float runnerUp = scores.back();
    for (std::size_t o = 0; o < gestures; ++o) {
      if (o != g && !(scores[o] >= runnerUp)) runnerUp = scores[o];
    }
    const float lead = std::isnan(scores[g]) || !(runnerUp > 0.0F)
                           ? std::numeric_limits<float>::quiet_NaN()
                           : std::max(0.0F, 1.0F - scores[g] / runnerUp);
    leads_.push_back(lead);
  }
  if (pushed && responder_->events().size() > eventsBefore) {
    // Recognised; the decision is absent when the gesture starts no clip.
    const GestureEvent& event = responder_->events().back();
    log_.push_back({at, event.gesture,
                    QString::fromStdString(
                        vocabulary_->gestures()[static_cast<std::size_t>(event.gesture)].name),
                    event.confidence, response ? std::optional(response->decision) : std::nullopt});
  }
}

int ResponseSession::advanceTo(double time) {
  const std::size_t logged = log_.size();
  if (track_) {
    const double start = track_->timestamp(0);
    while (nextFrame_ < track_->frameCount() && track_->timestamp(nextFrame_) - start <= time) {
      const std::int64_t f = nextFrame_++;
      if (track_->hasSkeleton(f)) {
        feed(track_->timestamp(f) - start, track_->positions(f), track_->states(f));
      } else {
        feed(track_->timestamp(f) - start, {}, {});
      }
    }
  }
  time_ = std::max(time_, time);
  return static_cast<int>(log_.size() - logged);
}

int ResponseSession::pushLive(double time, std::span<const Eigen::Vector3f> positions,
                              std::span<const TrackingState> states) {
  const std::size_t logged = log_.size();
  if (!live() || (!frameTimes_.empty() && time <= frameTimes_.back())) return 0;
  // Frames the stream skipped (a device dropping frames while the fit catches up) are filled in
  // at the recogniser's rate, so that its windows span the time its examples do: between two
  // skeletons by straight lines, across a longer gap or beside a frame without one as missing.
  constexpr double kPeriod = 1.0 / kLiveFramesPerSecond;
  constexpr double kLongestFill = 0.5;  // seconds
  if (!frameTimes_.empty()) {
    const double last = frameTimes_.back();
    const bool bridge = !livePose_.empty() && !positions.empty() &&
                        livePose_.size() == positions.size() && time - last <= kLongestFill;
    std::vector<Eigen::Vector3f> between(positions.size());
    for (double at = last + kPeriod; at < time - 0.5 * kPeriod; at += kPeriod) {
      if (!bridge) {
        feed(at, {}, {});
        continue;
      }
      const auto w = static_cast<float>((at - last) / (time - last));
      for (std::size_t j = 0; j < positions.size(); ++j)
        between[j] = (1.0F - w) * livePose_[j] + w * positions[j];
      feed(at, between, states);
    }
  }
  feed(time, positions, states);
  livePose_.assign(positions.begin(), positions.end());
  ++liveFrames_;
  time_ = std::max(time_, time);
  return static_cast<int>(log_.size() - logged);
}

Status ResponseSession::trigger(int clip) {
  const TransitionPolicy policy(transition_, library_->similarity);
  Result<TransitionDecision> decision = policy.trigger(
      *animator_, std::max(time_, animator_->lastCommandTime()), clip, TransitionMethod::Policy);
  if (!decision) return decision.status();
  log_.push_back({time_, -1, QString(), 1.0, *decision});
  return Status::ok();
}

std::int64_t ResponseSession::personFrame() const {
  if (!track_) return livePose_.empty() ? -1 : liveFrames_ - 1;
  for (std::int64_t f = std::min(nextFrame_, track_->frameCount()) - 1; f >= 0; --f) {
    if (track_->hasSkeleton(f)) return f;
    if (nextFrame_ - f > 5) break;  // the person has gone: show nothing stale
  }
  return -1;
}

std::span<const Eigen::Vector3f> ResponseSession::personPose() const {
  if (!track_) return livePose_;
  const std::int64_t frame = personFrame();
  return frame < 0 ? std::span<const Eigen::Vector3f>() : track_->positions(frame);
}

const std::vector<Eigen::Vector3f>& ResponseSession::characterPose() {
  characterPose_.resize(static_cast<std::size_t>(characterRig().jointCount()));
  animator_->samplePositions(time_, characterPose_, scratch_);
  return characterPose_;
}

}  // namespace segue::app
