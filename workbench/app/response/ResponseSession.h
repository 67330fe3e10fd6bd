#pragma once
// What the Response panel plays, without widgets: the person, fed frame by frame to the gesture
// recogniser, whose events start transitions of the character (the session's clips) by the
// transition paper's policy. The person is one capture of the session replayed (a virtual
// person: its skeleton frames at their own times), or a live source's frames pushed as they
// arrive (LivePersonStream: a device's skeleton, or one fitted to its depth). Keys 1-9 still
// trigger by hand. Time only moves forward; restarting rebuilds the responder, so the same
// capture gives the same events every time.

#include <QString>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "segue/animation/GestureResponse.h"
#include "segue/capture/Capture.h"
#include "transition/TransitionPreview.h"

namespace segue::app {

// One row of the panel's log: a recognised gesture (clip < 0: it maps to none) or a key.
struct ResponseLogEntry {
  double time = 0.0;      // person time of the decision
  int gestureIndex = -1;  // into the vocabulary's gestures; -1: triggered by hand
  QString gesture;        // its name; empty: triggered by hand
  double confidence = 0.0;
  std::optional<TransitionDecision> decision;  // none: nothing started
};

class ResponseSession {
 public:
  // The recogniser's rate for a live person: vocabularies are learnt from Kinect-class
  // recordings at 30 frames/s, and its windows count frames.
  static constexpr double kLiveFramesPerSecond = 30.0;

  // An action point marked in the workbench: `gesture` happens at `frame` of capture `capture`.
  struct MarkedAction {
    int capture = -1;
    std::int64_t frame = 0;
    std::string gesture;
  };
  // Builds a vocabulary from tagged captures (their markers, and the actions marked in the
  // workbench), leaving `person` out so that the recogniser never holds examples of the
  // recording it is shown. Examples come from each capture's `preferred` skeleton where it has
  // one: the kind the person will be seen with (a live depth camera's is fitted, and a fitted
  // skeleton differs from a sensor's in where it puts the hands). Errors name the problem.
  static Result<std::shared_ptr<const GestureVocabulary>> vocabularyFromCaptures(
      const std::vector<std::shared_ptr<const Capture>>& captures, int person,
      const std::vector<MarkedAction>& marked = {}, TrackRole preferred = TrackRole::Sensor);

  // `clipOfGesture`: per gesture of the vocabulary, a clip of `library` or -1.
  static Result<ResponseSession> create(std::shared_ptr<const PreviewLibrary> library,
                                        std::shared_ptr<const GestureVocabulary> vocabulary,
                                        std::shared_ptr<const Capture> person,
                                        std::vector<int> clipOfGesture,
                                        const TransitionParameters& transition);

  // A live person: frames come from pushLive(), in Kinect v1 joints; `source` names them.
  static Result<ResponseSession> createLive(std::shared_ptr<const PreviewLibrary> library,
                                            std::shared_ptr<const GestureVocabulary> vocabulary,
                                            std::string source, std::vector<int> clipOfGesture,
                                            const TransitionParameters& transition);

  // Feeds every person frame up to person time `time` (seconds from its first frame) to the
  // recogniser; returns how many log entries were added. A live person only moves the clock.
  int advanceTo(double time);
  // A live person's next frame at `time` (seconds from the stream's first frame, increasing);
  // empty `positions`: no skeleton in it. Frames the stream skipped are filled in at
  // kLiveFramesPerSecond. Returns how many log entries were added.
  int pushLive(double time, std::span<const Eigen::Vector3f> positions,
               std::span<const TrackingState> states);
  bool live() const { return person_ == nullptr; }
  // What a live person's recogniser was fed, frames filled in included (fitted role, Kinect v1
  // joints; frames without a skeleton not tracked); null for a replayed capture.
  const SkeletonTrack* liveTrack() const { return liveTrack_ ? &*liveTrack_ : nullptr; }
  // The capture replayed, or the live source's name.
  std::string personName() const;
  // A transition to `clip` now, by hand (keys 1-9).
  Status trigger(int clip);

  double time() const { return time_; }
  // The capture's length; a live person's time so far.
  double duration() const;
  // The replayed capture's track and capture; null for a live person.
  const SkeletonTrack* personTrack() const { return track_; }
  const Capture* person() const { return person_.get(); }
  // The person's pose at time(): the latest frame at or before it (empty when it has none).
  std::span<const Eigen::Vector3f> personPose() const;
  // The frame personPose() shows (of the capture, or the count of live frames pushed before it);
  // -1 when it shows none.
  std::int64_t personFrame() const;
  // The character's joint positions at time().
  const std::vector<Eigen::Vector3f>& characterPose();
  const Rig& characterRig() const { return library_->library->rig(); }
  const PreviewLibrary& library() const { return *library_; }
  const GestureVocabulary& vocabulary() const { return *vocabulary_; }
  const std::vector<int>& clipOfGesture() const { return clipOfGesture_; }

  // Per fed frame: its person time and each gesture's lead over its runner-up,
  // max(0, 1 - score / runner-up's score) (what the detector's margin is set against); NaN while
  // the recogniser is silent.
  const std::vector<double>& frameTimes() const { return frameTimes_; }
  const std::vector<float>& leads() const { return leads_; }  // frames x gestures
  const std::vector<ResponseLogEntry>& log() const { return log_; }
  // The person capture's tagged actions (markers naming a gesture of the vocabulary), as times.
  const std::vector<std::pair<double, QString>>& taggedActions() const { return tagged_; }
  double margin() const { return detector_.margin; }

 private:
  ResponseSession() = default;
  static Result<ResponseSession> make(std::shared_ptr<const PreviewLibrary> library,
                                      std::shared_ptr<const GestureVocabulary> vocabulary,
                                      const JointSet& personJoints, std::vector<int> clipOfGesture,
                                      const TransitionParameters& transition);
  // One person frame through the recogniser (empty positions: none), its leads and its event.
  void feed(double at, std::span<const Eigen::Vector3f> positions,
            std::span<const TrackingState> states);

  std::shared_ptr<const PreviewLibrary> library_;
  std::shared_ptr<const GestureVocabulary> vocabulary_;
  std::shared_ptr<const Capture> person_;
  const SkeletonTrack* track_ = nullptr;
  std::vector<int> clipOfGesture_;
  GestureDetectorOptions detector_;
  std::shared_ptr<Animator> animator_;
  std::optional<GestureResponder> responder_;
  TransitionParameters transition_;
  std::int64_t nextFrame_ = 0;
  double time_ = 0.0;
  std::vector<double> frameTimes_;
  std::vector<float> leads_;
  std::vector<ResponseLogEntry> log_;
  std::vector<std::pair<double, QString>> tagged_;
  std::string liveSource_;
  std::optional<SkeletonTrack> liveTrack_;
  std::vector<Eigen::Vector3f> livePose_;  // the last live frame's; empty: it had none
  std::int64_t liveFrames_ = 0;
  std::vector<Eigen::Vector3f> characterPose_;
  AnimatorScratch scratch_;
};

}  // namespace segue::app
