#pragma once
// The workbench window: the main capture view in the middle, every other panel in a dock
// (moved, stacked, floated; the layout is kept between runs), the File menu with open / save /
// save as / recent files, and drag and drop of sessions and captures.

#include <QElapsedTimer>
#include <QMainWindow>
#include <QString>

#include <functional>
#include <map>
#include <vector>

#include <QUndoStack>

#include "session/PipelineParameters.h"
#include "session/SessionController.h"

class QDockWidget;
class QLabel;
class QMenu;
class QToolButton;

namespace segue::app {

class PreviewExport;

class CaptureView;
class CorpusPanel;
class MotionGraphPanel;
class ParametersPanel;
class PlotsPanel;
class ProgressIndicator;
class ReestimationController;
class SessionPanel;
class SimilarityPanel;
class TimelinePanel;
class TransitionPreviewPanel;
class ResponsePanel;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  struct Options {
    bool interactive = true;    // false: errors go to stderr instead of message boxes
    bool restoreLayout = true;  // false: the default layout (screenshots, tests)
  };
  explicit MainWindow(Options options, QWidget* parent = nullptr);
  ~MainWindow() override;

  SessionController& session() { return session_; }
  // File > Save (Ctrl+S): the session with its live parameters, to its file, or asks for one.
  // False when nothing was written.
  bool save();
  CaptureView& mainView() { return *mainView_; }
  CaptureView& secondView() { return *secondView_; }
  TimelinePanel& timeline() { return *timeline_; }
  SimilarityPanel& similarity() { return *similarity_; }
  SessionPanel& sessionPanel() { return *sessionPanel_; }
  // " · about 1 min 20 s left" from a job's clock and done share (empty while unknown).
  static QString timeLeftText(const QElapsedTimer& clock, double fraction);
  CorpusPanel& corpus() { return *corpus_; }
  ParametersPanel& parametersPanel() { return *parametersPanel_; }
  PipelineParameters& parameters() { return parameters_; }
  ReestimationController& reestimation() { return *reestimation_; }
  PlotsPanel& plots() { return *plots_; }
  TransitionPreviewPanel& transitionPreview() { return *transition_; }
  ResponsePanel& response() { return *response_; }
  MotionGraphPanel& motionGraph() { return *graph_; }
  QUndoStack& undoStack() { return undo_; }

  // Panels by name ("capture", "capture2", "timeline", "session", ...), in display order.
  const std::vector<std::pair<QString, QWidget*>>& panels() const { return panels_; }
  QWidget* panel(const QString& name) const;
  // Shows the panel's dock and brings it to the front of its tab group (screenshots, links).
  void showPanel(const QString& name);
  // Saves a picture of a panel ("window": the whole window) as PNG; asks for the file when
  // `file` is empty. False when nothing was written (cancelled, or the write failed).
  bool saveScreenshot(const QString& name, const QString& file = {});
  // Writes the main view's frame as a .pcd or .ply cloud (the point_cloud_writer exporter), in
  // the camera's colours when the capture's colour is registered; asks for the file when
  // `file` is empty. False when nothing was written (no capture, cancelled, or the write
  // failed: the message is shown).
  bool exportFrameCloud(const QString& file = {});
  // The frames re-estimation could not repair and those it did, and the worst fit, a key away
  // (Playback menu).
  enum class FrameKind { Rejected, Reestimated };
  // Moves the main view to the next (direction +1) or previous (-1) frame of that kind; false,
  // with a note in the status bar, when there is none.
  bool jumpToFrame(FrameKind kind, int direction);
  // Moves the main view to the frame whose sensor skeleton fits its points worst.
  bool jumpToWorstFit();

  // True when nothing is loading or computing and every view shows what was asked for.
  bool settled() const;

  // What Help > About says: version, build, the libraries it runs on, where plugins come from.
  QString aboutText() const;

  // The last message shown for a failure (for tests and the screenshot mode).
  const QString& lastError() const { return lastError_; }

 protected:
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  // The constructor's steps, in order.
  void buildCaptureViews();
  void buildAnalysisPanels();
  void buildGraphAndTransitionPanels();
  void buildStatusBar();
  void connectParameters();
  void connectSession();
  void buildMenus();
  void showInView(CaptureView& view, FrameRef ref);
  void showReestimation();
  // The Parameters panel warns when most of a capture's frames are rejected.
  void warnOfMostlyRejected();
  // "up to date" once nothing runs or waits to run; "queued" while something waits.
  void showIdleStatus();

  // Panels of controls scroll when their dock is smaller than they are; views fill theirs.
  enum class PanelFit { Fills, Scrolls };
  // The size a view's dock takes when floated on a screen of `screen` (available) size.
  static QSize floatedViewSize(QSize screen);
  QDockWidget* addPanel(const QString& name, const QString& title, QWidget* widget,
                        Qt::DockWidgetArea area, PanelFit fit = PanelFit::Fills);
  void watchJobs(JobSlot& slot);
  // An export written on the GUI thread, a frame per event-loop turn: progress and cancel in the
  // status bar as for jobs.
  void watchExport(PreviewExport& exporter);
  bool anyWorkRunning() const;
  void rebuildRecentMenu();
  void updateTitle();
  void showFailure(const QString& title, const QString& message);
  bool confirmDiscard();
  void openSessionDialog();
  void openCaptureDialog();
  void importCaptureDialog();
  void recordDialog();
  void fitCaptureDialog();
  bool saveAsDialog();
  void saveLayout();
  void applyDefaultLayout();

  Options options_;
  SessionController session_;
  PipelineParameters parameters_;
  QUndoStack undo_;
  CaptureView* mainView_ = nullptr;
  CaptureView* secondView_ = nullptr;
  TimelinePanel* timeline_ = nullptr;
  SessionPanel* sessionPanel_ = nullptr;
  SimilarityPanel* similarity_ = nullptr;
  CorpusPanel* corpus_ = nullptr;
  ParametersPanel* parametersPanel_ = nullptr;
  ReestimationController* reestimation_ = nullptr;
  PlotsPanel* plots_ = nullptr;
  MotionGraphPanel* graph_ = nullptr;
  TransitionPreviewPanel* transition_ = nullptr;
  ResponsePanel* response_ = nullptr;
  std::vector<std::function<bool()>> settledChecks_;
  QMenu* recentMenu_ = nullptr;
  QMenu* viewMenu_ = nullptr;
  ProgressIndicator* progress_ = nullptr;
  QToolButton* cancelButton_ = nullptr;
  QLabel* statusText_ = nullptr;
  std::vector<std::pair<QString, QWidget*>> panels_;
  std::vector<JobSlot*> jobs_;
  std::vector<PreviewExport*> exports_;
  std::map<const JobSlot*, QElapsedTimer> jobClocks_;  // since each job's last start
  QString lastError_;
  bool layoutRestored_ = false;
  bool layoutApplied_ = false;
};

}  // namespace segue::app
