#pragma once
// The Response panel: the transition paper's live loop in the workbench. A capture of the
// session plays as "the person" (in real time, as a sensor would deliver it); the gesture
// recogniser watches it frame by frame, and each recognised gesture starts the transition of the
// character (the session's clips, as in the transition preview) to the clip it is mapped to, by
// the paper's policy. Beside the two figures: a scrolling strip of every gesture's lead over its
// runner-up with the events and the capture's tagged actions, and a log of what each event
// started (method, s, fade length). Keys 1-9 still trigger clip k by hand; space plays and
// pauses.
//
// The vocabulary comes from a file (segue recognize --build) or from the session's other
// captures' markers; the person's own capture is always left out of it.
//
// The person can also be live (Device...): a depth camera's frames, each given a skeleton as it
// arrives (the device's own, or one fitted to its depth: OpenNI2 devices have no tracker), fed
// to the same recogniser; Play streams, Pause releases the device.

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

#include <memory>
#include <optional>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "response/LivePersonFeed.h"
#include "response/ResponseSession.h"
#include "segue/render/CharacterScene.h"
#include "session/SessionController.h"
#include "transition/PreviewJobs.h"

class QComboBox;
class QLabel;
class QListWidget;
class QTableWidget;
class QToolButton;
class QVTKOpenGLNativeWidget;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

class vtkActor;

namespace segue::app {

class ReestimationController;
class ResponseStrip;

class ResponsePanel : public QWidget {
  Q_OBJECT

 public:
  ResponsePanel(SessionController& session, ReestimationController& reestimation,
                QWidget* parent = nullptr);
  ~ResponsePanel() override;

  // --- what the controls do
  void setPerson(int capture);
  // A live source (openni2://<URI>, as File > Record from device offers) plays the person.
  void setLiveSource(const QString& source);
  bool liveSelected() const;
  const LivePersonFeed& liveFeed() const { return feed_; }
  // Reads a vocabulary file; false (and the reason in `error`) when it cannot be used.
  bool loadVocabulary(const QString& file, QString* error);
  // Learns the gestures from the markers of the session's captures other than the person's and
  // from the actions marked here.
  bool buildVocabularyFromSession(QString* error);
  // Marks an action point of `gesture` at the main view's capture and frame (the timeline's
  // position): an example for the next "Learn from session". False when there is none to mark.
  bool addExample(const QString& gesture, QString* error);
  const std::vector<ResponseSession::MarkedAction>& markedActions() const { return marked_; }
  // Writes the vocabulary in use (JSON, as `segue recognize --build` writes it).
  bool saveVocabulary(const QString& file, QString* error) const;
  // The clip `gesture` (an index of the vocabulary) starts; -1: none.
  void setClipOfGesture(int gesture, int clip);
  void setPlaying(bool playing);
  void togglePlay() { setPlaying(!playing()); }
  // From the start of the person's capture, with a fresh character.
  void restart();
  // Plays to person time `time` at once (no waiting: for tests and scripts).
  void advanceTo(double time);
  // A live person: feeds the frames the device has given since the last call.
  void drainLive();
  void triggerNow(int clip);

  // --- state
  bool playing() const { return timer_.isActive(); }
  int person() const;
  const ResponseSession* response() const { return response_ ? &*response_ : nullptr; }
  const GestureVocabulary* vocabulary() const { return vocabulary_.get(); }
  const PreviewLibrary* library() const { return jobs_.library().get(); }
  int clipOfGesture(int gesture) const;
  QString statusText() const;
  int logRows() const;
  QString logRow(int row) const;
  bool settled() const { return !jobs_.libraryPending(); }
  JobSlot& libraryJob() { return jobs_.libraryJob(); }
  const render::CharacterScene& characterScene() const { return *character_; }
  const render::CharacterScene& personScene() const { return *personScene_; }
  // The person's depth points shown beside their skeleton (those near it); empty when the
  // capture has no depth or the cloud is off.
  const std::vector<Eigen::Vector3f>& personCloudPoints() const { return cloudPoints_; }
  void setCloudShown(bool shown);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  QWidget* buildControls();
  QWidget* buildExampleControls();
  QWidget* buildViews();
  void fillPeople();
  void adoptLibrary();
  void adoptVocabulary(std::shared_ptr<const GestureVocabulary> vocabulary, const QString& from);
  void fillMapping();
  void rebuildSession();
  void showNow();
  void showPersonCloud();
  void showCloudPoints();
  void chooseLiveSource();
  void updateLiveStatus(const LivePersonFeed::Frame& last);
  void appendLog(const ResponseLogEntry& entry);
  void tick();
  void setStatus(const QString& text);

  SessionController& session_;
  ReestimationController& reestimation_;
  PreviewJobs jobs_;
  std::shared_ptr<const GestureVocabulary> vocabulary_;
  QString vocabularySource_;
  std::vector<int> clipOfGesture_;
  std::vector<ResponseSession::MarkedAction> marked_;
  std::optional<ResponseSession> response_;
  QString liveSource_;  // the live entry of the person box; empty: none
  LivePersonFeed feed_;
  double liveOffset_ = 0.0;  // person time of this stream's first frame (after a pause)
  QElapsedTimer liveStatusClock_;

  QComboBox* personBox_ = nullptr;
  QComboBox* gestureName_ = nullptr;
  QToolButton* saveVocabulary_ = nullptr;
  QToolButton* playButton_ = nullptr;
  QToolButton* cloudButton_ = nullptr;
  QLabel* status_ = nullptr;
  QTableWidget* mapping_ = nullptr;
  QListWidget* log_ = nullptr;
  ResponseStrip* strip_ = nullptr;
  QVTKOpenGLNativeWidget* personWidget_ = nullptr;
  QVTKOpenGLNativeWidget* characterWidget_ = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> personWindow_;
  vtkNew<vtkRenderer> personRenderer_;
  vtkNew<vtkGenericOpenGLRenderWindow> characterWindow_;
  vtkNew<vtkRenderer> characterRenderer_;
  vtkNew<vtkRenderer> characterOverlay_;
  std::unique_ptr<render::CharacterScene> personScene_;
  std::unique_ptr<render::CharacterScene> character_;
  vtkSmartPointer<vtkActor> personCloud_;
  std::vector<Eigen::Vector3f> cloudPoints_;
  std::int64_t cloudFrame_ = -1;  // the frame whose points are shown
  bool framed_ = false;
  QTimer timer_;
  QElapsedTimer clock_;
  double clockStart_ = 0.0;
};

}  // namespace segue::app
