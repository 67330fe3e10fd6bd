#pragma once
// The transition preview: pick a source and a target clip (the session's captures, their
// re-estimated skeleton when there is one, else the sensor's), a trigger time (the source's
// normalised play time s), the threshold T and the method; the resulting animation plays live
// in a 3D view (skeleton and the synthetic body posed by it) over the engine's per-frame
// curves and metrics. Keys 1-9 trigger a transition to clip k at the current moment, standing
// in for the user motions a sensor would recognise; space plays and pauses.
//
// The clips are built on a worker (JobSlot) when the session or its re-estimation changes, and
// so are one preview (a few seconds of poses and their metrics) and the sweep of the metric
// over every trigger time; playing a preview samples the Animator on the GUI thread.

#include <QWidget>

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <QElapsedTimer>
#include <QTimer>

#include "graph/PlayerClouds.h"
#include "runtime/JobSlot.h"
#include "segue/render/CharacterScene.h"
#include "session/SessionController.h"
#include "transition/PreviewExport.h"
#include "transition/PreviewJobs.h"
#include "transition/TransitionPreview.h"

class QCheckBox;
class QComboBox;
class QHBoxLayout;
class QSplitter;
class QDoubleSpinBox;
class QLabel;
class QSlider;
class QToolButton;
class QVTKOpenGLNativeWidget;
class vtkActor;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace segue::app {

class ReestimationController;
class TransitionCurves;

class TransitionPreviewPanel : public QWidget {
  Q_OBJECT

 public:
  TransitionPreviewPanel(SessionController& session, ReestimationController& reestimation,
                         QWidget* parent = nullptr);

  ~TransitionPreviewPanel() override;

  enum class ExportKind { PngSequence, Video, Bvh, Gltf };
  // Asks where, then exports the preview: PNG frames, an Ogg Theora video, or BVH.
  void chooseExport(ExportKind kind);

  // --- choices (what the controls set)
  void setClips(int sourceClip, int targetClip);
  void setTriggerFraction(double s);  // [0, 1]
  void setThreshold(double threshold);
  void setMethod(TransitionMethod method);
  void setClipFrames(ClipFrames frames);
  // Triggers a transition to `clip` at the current playback time (keys 1-9: clip key - 1).
  void triggerNow(int clip);
  void setPlaying(bool playing);
  void togglePlay() { setPlaying(!playing()); }
  void seek(double time);

  // --- state, for tests and the screenshot mode
  const PreviewLibrary* library() const { return jobs_.library().get(); }
  const PlayedPreview* preview() const { return preview_ ? &*preview_ : nullptr; }
  int sourceClip() const;
  int targetClip() const;
  double triggerFraction() const;
  double threshold() const;
  TransitionMethod method() const;
  bool playing() const { return timer_.isActive(); }
  double time() const { return time_; }
  // The joint positions shown now (the Animator's at time()).
  const std::vector<Eigen::Vector3f>& shownPose() const { return shownPose_; }
  // The transition whose metrics the readout shows (the latest trigger at or before time(),
  // else the first), and the readout's text.
  int shownTransition() const { return shownTransition_; }
  QString metricsText() const;
  const render::CharacterScene& scene() const { return *scene_; }
  TransitionCurves& curves() { return *curves_; }
  JobSlot& libraryJob() { return jobs_.libraryJob(); }
  JobSlot& sweepJob() { return jobs_.sweepJob(); }
  JobSlot& previewJob() { return jobs_.previewJob(); }
  const std::vector<ArtifactMetrics>& sweep() const { return jobs_.sweep(); }
  bool settled() const;
  // Shows the person's cloud instead of the synthetic body: the cloud of the frame the dominant
  // clip plays, posed onto the pose shown (docs/cloud-animation.md). The clouds load first.
  void setShowCloud(bool show);
  JobSlot& cloudJob() { return cloudJob_; }
  // The cloud drawn now (empty when none).
  const std::vector<Eigen::Vector3f>& cloudPoints() const { return cloudPoints_; }
  // Whether it took the camera's colours (its capture has colour registered to its depth).
  bool cloudInCameraColour() const { return cloudInCameraColour_; }
  // Whether an export spread over the event loop is still writing.
  bool exporting() const { return export_.running(); }
  PreviewExport& previewExport() { return export_; }

  // --- export (the same code as the command line: render/AnimationExport.h, core Bvh.h)
  // Starts writing every frame of the preview as folder/<prefix>_NNNNN.png, one frame per
  // event-loop turn; exportFinished() says how it went.
  bool exportPngSequence(const QString& folder, int width, int height, QString* error);
  bool exportVideo(const QString& file, int width, int height, QString* error);
  bool exportBvh(const QString& file, QString* error) const;
  bool exportGltf(const QString& file, QString* error) const;

 public slots:
  // A motion-graph edge: the source clip of `sourceCapture` triggered at its frame
  // `sourceFrame`, entering the target clip of `targetCapture` at its frame `targetFrame`.
  // Graph edges address whole captures, so the clips become whole captures.
  void previewConnection(int sourceCapture, qint64 sourceFrame, int targetCapture,
                         qint64 targetFrame);

 signals:
  void previewChanged();
  // The user changed T in this panel (not setThreshold).
  void thresholdEdited(double threshold);
  void exportFinished(bool ok, const QString& message);

 protected:
  bool event(QEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  // The constructor's steps.
  QHBoxLayout* buildChoices();
  QHBoxLayout* buildTransport();
  QSplitter* buildView();
  void connectControls();
  void forgetClips();
  void scheduleLibrary();
  void adoptLibrary();
  void fillClipBoxes();
  void rebuild(std::vector<TriggerEvent> triggers);
  void adoptPreview(Result<PlayedPreview> played, int targetClip);
  void rebuildFromControls();
  void showAt(double time);
  void loadClouds();
  void showCloud(double time);
  void updateCurves();
  void updateReadout();
  void scheduleSweep();
  void tick();
  void applyPendingConnection();
  bool handleKey(QEvent* event);
  QString sweepTitle() const;
  std::vector<double> sweepValues() const;

  SessionController& session_;
  ReestimationController& reestimation_;
  QComboBox* sourceBox_ = nullptr;
  QComboBox* targetBox_ = nullptr;
  QComboBox* methodBox_ = nullptr;
  QComboBox* framesBox_ = nullptr;
  QDoubleSpinBox* thresholdBox_ = nullptr;
  QSlider* triggerSlider_ = nullptr;
  QLabel* triggerLabel_ = nullptr;
  QToolButton* playButton_ = nullptr;
  QToolButton* exportButton_ = nullptr;
  QCheckBox* cloudBox_ = nullptr;
  QLabel* caption_ = nullptr;
  QLabel* readout_ = nullptr;
  QVTKOpenGLNativeWidget* vtkWidget_ = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkRenderer> overlay_;
  std::unique_ptr<render::CharacterScene> scene_;
  TransitionCurves* curves_ = nullptr;

  PreviewJobs jobs_;
  std::optional<PlayedPreview> preview_;
  std::vector<Eigen::Vector3f> shownPose_;
  AnimatorScratch scratch_;
  double time_ = 0.0;
  int shownTransition_ = -1;
  QTimer timer_;
  QElapsedTimer clock_;
  double clockStart_ = 0.0;  // playback time when the clock started

  struct Connection {
    int sourceCapture;
    qint64 sourceFrame;
    int targetCapture;
    qint64 targetFrame;
  };
  std::optional<Connection> pendingConnection_;
  std::vector<TriggerEvent> requestedTriggers_;  // of the newest preview asked for
  std::pair<int, int> keptPair_{-1, -1};         // the clips chosen before the clips were rebuilt
  std::pair<int, int> framedPair_{-1, -1};       // the clip pair the camera was framed on
  // Where the target is entered (a motion-graph edge's frame), for that clip pair.
  std::pair<int, int> entryPair_{-1, -1};
  double entryClipTime_ = 0.0;
  PreviewExport export_;

  // The person's clouds, by session capture (unusable where none), and the one drawn.
  JobSlot cloudJob_{QStringLiteral("person clouds")};
  std::vector<PlayerCloudClip> clouds_;
  std::unique_ptr<render::WalkPointColours> cameraColours_;  // of clouds_
  bool cloudInCameraColour_ = false;
  vtkSmartPointer<vtkActor> cloud_;
  std::vector<Eigen::Vector3f> cloudPoints_;
};

}  // namespace segue::app
