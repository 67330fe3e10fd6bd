#include "MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QRegularExpression>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QShowEvent>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>

#include <vtkVersion.h>

#include <cmath>
#include <cstdio>

#include "ScreenshotRunner.h"
#include "capture/CaptureView.h"
#include "capture/ReestimationController.h"
#include "capture/TimelinePanel.h"
#include "corpus/CorpusPanel.h"
#include "graph/MotionGraphPanel.h"
#include "plots/PlotsPanel.h"
#include "response/ResponsePanel.h"
#include "runtime/ProgressIndicator.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/session/ParameterKeys.h"
#include "segue/util/BuildInfo.h"
#include "session/CaptureFileFilters.h"
#include "session/ParametersPanel.h"
#include "session/RecordDialog.h"
#include "session/SessionPanel.h"
#include "similarity/SimilarityPanel.h"
#include "transition/TransitionPreviewPanel.h"

namespace segue::app {

MainWindow::MainWindow(Options options, QWidget* parent) : QMainWindow(parent), options_(options) {
  setObjectName(QStringLiteral("workbenchWindow"));
  setAcceptDrops(true);
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowNestedDocks |
                 QMainWindow::AllowTabbedDocks);
  buildCaptureViews();
  buildAnalysisPanels();
  buildGraphAndTransitionPanels();
  buildStatusBar();
  connectParameters();
  connectSession();
  buildMenus();
  // Most of the screen, never more than it: a 1280x800 laptop gets all of it.
  if (const QScreen* screen = QGuiApplication::primaryScreen()) {
    const QRect free = screen->availableGeometry();
    resize(std::min(free.width(), std::max(1280, free.width() * 85 / 100)),
           std::min(free.height(), std::max(800, free.height() * 85 / 100)));
  } else {
    resize(1280, 800);
  }

  mainView_->setFocus();  // not the capture list: arrows step frames
  if (options_.restoreLayout) {
    QSettings settings;
    restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
    layoutRestored_ = restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  }
  updateTitle();
}

// The main view in the centre and the second capture view docked at the right.
void MainWindow::buildCaptureViews() {
  mainView_ = new CaptureView(tr("Main view"), this);
  mainView_->setObjectName(QStringLiteral("mainCaptureView"));
  setCentralWidget(mainView_);
  panels_.emplace_back(QStringLiteral("capture"), mainView_);

  secondView_ = new CaptureView(tr("Second view"), this);
  secondView_->setObjectName(QStringLiteral("secondCaptureView"));
  connect(mainView_, &CaptureView::frameRequested, this, [this](std::int64_t frame) {
    session_.setPrimary({.capture = session_.primary().capture, .frame = frame});
  });
  connect(secondView_, &CaptureView::frameRequested, this, [this](std::int64_t frame) {
    session_.setSecondary({.capture = session_.secondary().capture, .frame = frame});
  });
  addPanel(QStringLiteral("capture2"), tr("Second capture view"), secondView_,
           Qt::RightDockWidgetArea);
}

// Similarity, session, parameters, timeline and plots, and the re-estimation they share.
void MainWindow::buildAnalysisPanels() {
  similarity_ = new SimilarityPanel(session_, parameters_, this);
  addPanel(QStringLiteral("similarity"), tr("Similarity"), similarity_, Qt::RightDockWidgetArea);
  sessionPanel_ = new SessionPanel(session_, this);
  addPanel(QStringLiteral("session"), tr("Session"), sessionPanel_, Qt::LeftDockWidgetArea);
  parametersPanel_ = new ParametersPanel(parameters_, undo_, this);
  addPanel(QStringLiteral("parameters"), tr("Parameters"), parametersPanel_, Qt::LeftDockWidgetArea,
           PanelFit::Scrolls);
  timeline_ = new TimelinePanel(session_, this);
  addPanel(QStringLiteral("timeline"), tr("Timeline"), timeline_, Qt::BottomDockWidgetArea);
  reestimation_ = new ReestimationController(session_, parameters_, this);
  plots_ = new PlotsPanel(session_, *reestimation_, parameters_, this);
  connect(plots_, &PlotsPanel::fitThresholdChosen, this, [this](double metres) {
    if (QDoubleSpinBox* box =
            parametersPanel_->spinBox(QString::fromLatin1(parameter_keys::kFitThreshold)))
      box->setValue(metres);  // an undoable edit, as if typed
  });
  connect(parametersPanel_, &ParametersPanel::noticeLinkActivated, this, [this] {
    plots_->setPlot(PlotsPanel::Plot::FitDistribution);
    showPanel(QStringLiteral("plots"));
  });
  QDockWidget* plotsDock =
      addPanel(QStringLiteral("plots"), tr("Plots"), plots_, Qt::BottomDockWidgetArea);
  splitDockWidget(findChild<QDockWidget*>(QStringLiteral("timelineDock")), plotsDock,
                  Qt::Horizontal);
  settledChecks_.push_back([this] { return plots_->settled(); });
  watchJobs(plots_->job());
  watchJobs(timeline_->job());
  connect(timeline_, &TimelinePanel::selectionExported, this,
          [this](bool ok, const QString& message) {
            if (ok)
              statusText_->setText(message);
            else
              showFailure(tr("Saving the range failed"), message);
          });
}

// The motion graph and the transition preview, tabbed and split with the plots along the bottom.
void MainWindow::buildGraphAndTransitionPanels() {
  QDockWidget* plotsDock = findChild<QDockWidget*>(QStringLiteral("plotsDock"));
  graph_ = new MotionGraphPanel(session_, parameters_, this);
  QDockWidget* graphDock =
      addPanel(QStringLiteral("graph"), tr("Motion graph"), graph_, Qt::BottomDockWidgetArea);
  settledChecks_.push_back([this] { return graph_->settled(); });
  watchJobs(graph_->job());
  watchJobs(graph_->cloudJob());
  watchJobs(graph_->cloudExportJob());
  watchExport(graph_->walkVideoExport());
  parametersPanel_->watch(graph_->job());
  graph_->setTrackSource([this](int capture) { return reestimation_->track(capture); });
  connect(reestimation_, &ReestimationController::updated, graph_,
          &MotionGraphPanel::tracksChanged);
  // The selected edge's frame pair is marked in the similarity heatmap.
  connect(graph_, &MotionGraphPanel::connectionSelected, similarity_,
          [this](int a, qint64 s, int b, qint64 t) { similarity_->highlightCell(a, s, b, t); });
  transition_ = new TransitionPreviewPanel(session_, *reestimation_, this);
  QDockWidget* transitionDock = addPanel(QStringLiteral("transition"), tr("Transition preview"),
                                         transition_, Qt::BottomDockWidgetArea);
  // Bottom row: timeline | plots and motion graph as tabs | transition preview, so a selected
  // graph edge and its preview are on screen together at 1280 px.
  splitDockWidget(plotsDock, transitionDock, Qt::Horizontal);
  tabifyDockWidget(plotsDock, graphDock);
  plotsDock->raise();
  connect(graph_, &MotionGraphPanel::connectionSelected, transition_,
          &TransitionPreviewPanel::previewConnection);
  settledChecks_.push_back([this] { return transition_->settled(); });
  // The live loop shares the transition preview's corner, as a tab beside it.
  response_ = new ResponsePanel(session_, *reestimation_, this);
  QDockWidget* responseDock = addPanel(QStringLiteral("response"), tr("Response"), response_,
                                       Qt::BottomDockWidgetArea, PanelFit::Scrolls);
  tabifyDockWidget(transitionDock, responseDock);
  transitionDock->raise();
  settledChecks_.push_back([this] { return response_->settled(); });
  watchJobs(response_->libraryJob());
  watchJobs(transition_->libraryJob());
  watchJobs(transition_->sweepJob());
  watchJobs(transition_->previewJob());
  watchJobs(transition_->cloudJob());
  watchExport(transition_->previewExport());
  parametersPanel_->watch(similarity_->job());
  parametersPanel_->watch(reestimation_->job());
  settledChecks_.push_back([this] { return similarity_->settled(); });
  settledChecks_.push_back([this] { return reestimation_->settled(); });
  similarity_->setTrackSource([this](int capture) { return reestimation_->track(capture); });
  connect(reestimation_, &ReestimationController::updated, this, &MainWindow::showReestimation);
  // A corpus output, tabbed with the similarity heatmap it extends to a whole database.
  corpus_ = new CorpusPanel(session_, this);
  QDockWidget* corpusDock = addPanel(QStringLiteral("corpus"), tr("Corpus"), corpus_,
                                     Qt::RightDockWidgetArea, PanelFit::Scrolls);
  tabifyDockWidget(findChild<QDockWidget*>(QStringLiteral("similarityDock")), corpusDock);
  findChild<QDockWidget*>(QStringLiteral("similarityDock"))->raise();
  settledChecks_.push_back([this] { return corpus_->settled(); });
  watchJobs(corpus_->job());
  connect(corpus_, &CorpusPanel::failed, this,
          [this](const QString& message) { statusText_->setText(message); });
}

void MainWindow::buildStatusBar() {
  // The bottom dock spans the full width; side docks keep their corners.
  setCorner(Qt::BottomLeftCorner, Qt::BottomDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::BottomDockWidgetArea);

  progress_ = new ProgressIndicator(this);
  progress_->setMaximumWidth(220);
  progress_->hide();
  cancelButton_ = new QToolButton(this);
  cancelButton_->setText(tr("Cancel"));
  cancelButton_->setObjectName(QStringLiteral("cancelJob"));
  cancelButton_->hide();
  statusText_ = new QLabel(this);
  statusText_->setObjectName(QStringLiteral("statusText"));
  statusBar()->addWidget(statusText_, 1);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancelButton_);
  watchJobs(session_.loader());
  watchJobs(similarity_->job());
  watchJobs(reestimation_->job());
}

void MainWindow::connectParameters() {
  // Parameters live in the session: loaded with it, written back on every change, so that every
  // way of saving (Save, Save as, the prompt on closing) writes the live set.
  connect(&session_, &SessionController::sessionChanged, this, [this] {
    const QSignalBlocker block(&parameters_);  // the panels recompute on the new session anyway
    parameters_.load(session_.parameters());
    parametersPanel_->refresh();
    transition_->setThreshold(
        parameters_.value(QString::fromLatin1(parameter_keys::kPolicyThreshold)));
    undo_.clear();
    if (!parameters_.problems().isEmpty()) statusText_->setText(parameters_.problems());
  });
  connect(&parameters_, &PipelineParameters::changed, this, [this] {
    parameters_.store(session_.parameters());
    session_.markModified();
  });
  // T lives in the parameters (undoable, saved) and in the transition preview, kept in step.
  const QString policyKey = QString::fromLatin1(parameter_keys::kPolicyThreshold);
  connect(&parameters_, &PipelineParameters::changed, this,
          [this, policyKey](const QString& key, double value) {
            if (key == policyKey) transition_->setThreshold(value);
          });
  connect(transition_, &TransitionPreviewPanel::thresholdEdited, this,
          [this, policyKey](double threshold) {
            if (QDoubleSpinBox* box = parametersPanel_->spinBox(policyKey))
              box->setValue(threshold);
          });
}

void MainWindow::connectSession() {
  connect(&session_, &SessionController::primaryChanged, this,
          [this](FrameRef ref) { showInView(*mainView_, ref); });
  connect(&session_, &SessionController::secondaryChanged, this,
          [this](FrameRef ref) { showInView(*secondView_, ref); });
  connect(&session_, &SessionController::failed, this, &MainWindow::showFailure);
  connect(&session_, &SessionController::sessionChanged, this, &MainWindow::updateTitle);
  connect(&session_, &SessionController::modifiedChanged, this, &MainWindow::updateTitle);
  connect(&session_, &SessionController::recentFilesChanged, this, &MainWindow::rebuildRecentMenu);
  connect(&session_, &SessionController::saved, this, [this](const QString& file) {
    statusText_->setText(tr("Saved %1").arg(file));
    updateTitle();
  });
}

MainWindow::~MainWindow() = default;

void MainWindow::showInView(CaptureView& view, FrameRef ref) {
  view.showFrame(session_.capture(ref.capture), ref.frame);
  view.setReestimatedTrack(reestimation_->track(ref.capture));
  view.setPersonClouds(reestimation_->personClouds(ref.capture));
  view.setFrameNote(reestimation_->frameNote(ref), reestimation_->frameDetail(ref));
}

void MainWindow::showReestimation() {
  const auto& outcome = reestimation_->outcome();
  for (int k = 0; k < session_.captureCount(); ++k) {
    const auto result = reestimation_->capture(k);
    std::vector<std::uint8_t> statuses;
    std::vector<double> fit;
    if (result) {
      for (const FrameReestimation& frame : result->frames) {
        statuses.push_back(static_cast<std::uint8_t>(frame.status));
        fit.push_back(frame.fitBefore);
      }
    }
    timeline_->strips().setStatuses(k, std::move(statuses), std::move(fit),
                                    reestimation_->threshold());
  }
  showInView(*mainView_, session_.primary());
  showInView(*secondView_, session_.secondary());
  similarity_->tracksChanged();
  if (outcome && !outcome->status && outcome->status.code() != StatusCode::Cancelled) {
    statusText_->setText(
        tr("re-estimation: %1").arg(QString::fromStdString(outcome->status.describe())));
  }
  warnOfMostlyRejected();
}

void MainWindow::warnOfMostlyRejected() {
  // At the paper's 0.1 m a capture whose skeleton sits a few centimetres off everywhere is
  // rejected whole, which looks like a failure of the tool rather than of the threshold.
  QStringList captures;
  for (int k = 0; k < session_.captureCount(); ++k) {
    const auto result = reestimation_->capture(k);
    if (result && result->summary.frames > 0 && result->summary.fractionRejected() > 0.5) {
      captures << tr("%1 (%2 %)")
                      .arg(session_.captureName(k))
                      .arg(100.0 * result->summary.fractionRejected(), 0, 'f', 0);
    }
  }
  parametersPanel_->setNotice(
      captures.isEmpty()
          ? QString()
          : tr("Most frames are rejected at %1 m: %2. <a href=\"distribution\">See the fits and "
               "a suggested threshold</a>.")
                .arg(reestimation_->threshold(), 0, 'f', 3)
                .arg(captures.join(QStringLiteral(", "))));
}

QSize MainWindow::floatedViewSize(QSize screen) {
  return QSize(screen.width() * 3 / 5, screen.height() * 3 / 5).boundedTo(QSize(1400, 900));
}

QDockWidget* MainWindow::addPanel(const QString& name, const QString& title, QWidget* widget,
                                  Qt::DockWidgetArea area, PanelFit fit) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(name + QStringLiteral("Dock"));  // the key restoreState() finds it by
  if (fit == PanelFit::Scrolls) {
    // Rows of controls scroll in a low or narrow dock instead of making the window larger
    // than a laptop's screen; the views beside them keep the space.
    auto* scroll = new QScrollArea(dock);
    scroll->setObjectName(name + QStringLiteral("Scroll"));
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);  // rows scroll, never sideways
    scroll->setWidget(widget);
    scroll->setMinimumWidth(widget->minimumSizeHint().width() +
                            scroll->verticalScrollBar()->sizeHint().width());
    dock->setWidget(scroll);
  } else {
    dock->setWidget(widget);
    // A view is floated to look closer: it opens roomy, not at the size it had in its dock.
    connect(dock, &QDockWidget::topLevelChanged, dock, [dock](bool floating) {
      if (!floating || dock->screen() == nullptr) return;
      const QSize roomy = floatedViewSize(dock->screen()->availableGeometry().size());
      if (dock->width() < roomy.width() || dock->height() < roomy.height())
        dock->resize(dock->size().expandedTo(roomy));
    });
  }
  addDockWidget(area, dock);
  panels_.emplace_back(name, widget);
  return dock;
}

void MainWindow::showPanel(const QString& name) {
  QWidget* widget = panel(name);
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    if (dock->widget() == widget || dock->widget()->isAncestorOf(widget)) {
      dock->show();
      dock->raise();  // the front tab when it shares its place with others
    }
  }
}

QWidget* MainWindow::panel(const QString& name) const {
  for (const auto& [key, widget] : panels_) {
    if (key == name) return widget;
  }
  return nullptr;
}

void MainWindow::watchJobs(JobSlot& slot) {
  jobs_.push_back(&slot);
  connect(&slot, &JobSlot::started, this, [this, &slot] { jobClocks_[&slot].start(); });
  connect(&slot, &JobSlot::progress, this, [this, &slot](double fraction, const QString& message) {
    progress_->show();
    cancelButton_->show();
    progress_->setValue(static_cast<int>(fraction * 1000.0));
    statusText_->setText(message + timeLeftText(jobClocks_[&slot], fraction));
    cancelButton_->disconnect();
    connect(cancelButton_, &QToolButton::clicked, &slot, &JobSlot::cancel);
  });
  auto hideWhenIdle = [this] {
    if (anyWorkRunning()) return false;
    progress_->hide();
    cancelButton_->hide();
    return true;
  };
  connect(&slot, &JobSlot::finished, this, [this, hideWhenIdle] {
    if (hideWhenIdle()) showIdleStatus();
  });
  connect(&slot, &JobSlot::cancelled, this, [this, hideWhenIdle](const QString& name) {
    statusText_->setText(tr("%1: cancelled").arg(name));
    hideWhenIdle();
  });
  connect(&slot, &JobSlot::failed, this,
          [this, hideWhenIdle](const QString& name, const QString& message) {
            hideWhenIdle();
            showFailure(tr("%1 failed").arg(name), message);
          });
}

bool MainWindow::anyWorkRunning() const {
  for (const JobSlot* job : jobs_) {
    if (job->running()) return true;
  }
  for (const PreviewExport* exporter : exports_) {
    if (exporter->running()) return true;
  }
  return false;
}

void MainWindow::watchExport(PreviewExport& exporter) {
  exports_.push_back(&exporter);
  connect(&exporter, &PreviewExport::progress, this,
          [this, &exporter](double fraction, const QString& message) {
            progress_->show();
            cancelButton_->show();
            progress_->setValue(static_cast<int>(fraction * 1000.0));
            statusText_->setText(message);
            cancelButton_->disconnect();
            connect(cancelButton_, &QToolButton::clicked, &exporter, &PreviewExport::cancel);
          });
  connect(&exporter, &PreviewExport::finished, this, [this](bool, const QString& message) {
    if (anyWorkRunning()) return;
    progress_->hide();
    cancelButton_->hide();
    statusText_->setText(message);
  });
}

QString MainWindow::timeLeftText(const QElapsedTimer& clock, double fraction) {
  // Only once the rate can be told: a few seconds in and a few per cent done.
  if (!clock.isValid() || fraction < 0.02 || fraction >= 1.0 || clock.elapsed() < 3000) return {};
  const double left = clock.elapsed() / 1000.0 * (1.0 - fraction) / fraction;
  const auto seconds = static_cast<long long>(std::ceil(left));
  return seconds < 60 ? tr(" · about %1 s left").arg(seconds)
                      : tr(" · about %1 min %2 s left").arg(seconds / 60).arg(seconds % 60);
}

void MainWindow::showIdleStatus() {
  if (anyWorkRunning()) return;  // it reports itself, and calls this when it ends
  // A computation waiting out its short pause (a slider still moving, a session just opened) is
  // not done: say so until it has started and ended.
  if (session_.busy() || !reestimation_->settled() || !similarity_->settled()) {
    statusText_->setText(tr("queued: the next computation starts in a moment"));
    QTimer::singleShot(300, this, &MainWindow::showIdleStatus);
    return;
  }
  statusText_->setText(tr("up to date"));
}

bool MainWindow::settled() const {
  if (session_.busy() || !mainView_->settled() || !secondView_->settled()) return false;
  for (const auto& check : settledChecks_) {
    if (!check()) return false;
  }
  for (const JobSlot* job : jobs_) {
    if (job->running()) return false;
  }
  return true;
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(
      tr("&New session"), this,
      [this] {
        if (confirmDiscard()) session_.newSession();
      },
      QKeySequence::New);
  file->addAction(tr("&Open session..."), this, &MainWindow::openSessionDialog, QKeySequence::Open);
  file->addAction(tr("Open &capture folder..."), this, &MainWindow::openCaptureDialog,
                  QKeySequence(tr("Ctrl+Shift+O")));
  file->addAction(tr("&Import capture file..."), this, &MainWindow::importCaptureDialog,
                  QKeySequence(tr("Ctrl+I")));
  file->addAction(tr("Record from &device..."), this, &MainWindow::recordDialog);
  QAction* fitAs = file->addAction(tr("&Fit a skeleton to the capture as..."), this,
                                   &MainWindow::fitCaptureDialog);
  fitAs->setObjectName(QStringLiteral("fitCaptureAs"));
  fitAs->setToolTip(
      tr("Fit a body to the person in the main view's capture and save it, with the "
         "fitted track, as a new capture of the session (for depth-only captures)"));
  file->addAction(tr("Open co&rpus output..."), this, [this] {
    if (QDockWidget* dock = findChild<QDockWidget*>(QStringLiteral("corpusDock"))) dock->raise();
    corpus_->chooseCorpus();
  });
  recentMenu_ = file->addMenu(tr("Open &recent"));
  file->addSeparator();
  file->addAction(tr("&Save"), this, &MainWindow::save, QKeySequence::Save);
  file->addAction(tr("Save &as..."), this, &MainWindow::saveAsDialog, QKeySequence::SaveAs);
  file->addSeparator();
  // The panels' own Export buttons, gathered: the same code as the command line's writers.
  QMenu* exportMenu = file->addMenu(tr("&Export"));
  exportMenu->addAction(tr("Similarity heatmap or matrix..."), similarity_,
                        &SimilarityPanel::chooseExport);
  exportMenu->addAction(tr("Plot..."), plots_, &PlotsPanel::chooseExport);
  exportMenu->addAction(tr("Motion graph..."), graph_, &MotionGraphPanel::chooseExport);
  using Kind = TransitionPreviewPanel::ExportKind;
  exportMenu->addAction(tr("Transition preview as PNG sequence..."), transition_,
                        [this] { transition_->chooseExport(Kind::PngSequence); });
  exportMenu->addAction(tr("Transition preview as video..."), transition_,
                        [this] { transition_->chooseExport(Kind::Video); });
  exportMenu->addAction(tr("Transition preview as BVH..."), transition_,
                        [this] { transition_->chooseExport(Kind::Bvh); });
  exportMenu->addAction(tr("Main view's frame as a point cloud..."), this,
                        [this] { exportFrameCloud(); });
  QMenu* screenshotMenu = exportMenu->addMenu(tr("Screenshot of"));
  for (const auto& [name, widget] : panels_) {
    screenshotMenu->addAction(name, this, [this, panelName = name] { saveScreenshot(panelName); });
  }
  screenshotMenu->addAction(tr("the whole window"), this,
                            [this] { saveScreenshot(QStringLiteral("window")); });
  file->addSeparator();
  file->addAction(tr("&Quit"), this, &QWidget::close, QKeySequence::Quit);
  rebuildRecentMenu();

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undoAction = undo_.createUndoAction(this, tr("&Undo"));
  undoAction->setShortcut(QKeySequence::Undo);
  QAction* redoAction = undo_.createRedoAction(this, tr("&Redo"));
  redoAction->setShortcut(QKeySequence::Redo);
  edit->addAction(undoAction);
  edit->addAction(redoAction);

  QMenu* playback = menuBar()->addMenu(tr("&Playback"));
  auto shortcut = [this, playback](const QString& text, const QKeySequence& keys, auto slot) {
    QAction* action = playback->addAction(text, timeline_, slot);
    action->setShortcut(keys);
    action->setShortcutContext(Qt::WindowShortcut);
    addAction(action);  // stays active while the menu bar is hidden
    return action;
  };
  shortcut(tr("Play / pause"), QKeySequence(Qt::Key_Space), &TimelinePanel::togglePlay);
  shortcut(tr("Next frame"), QKeySequence(Qt::Key_Right), &TimelinePanel::stepForward);
  shortcut(tr("Previous frame"), QKeySequence(Qt::Key_Left), &TimelinePanel::stepBack);
  shortcut(tr("First frame"), QKeySequence(Qt::Key_Home), &TimelinePanel::goToStart);
  shortcut(tr("Last frame"), QKeySequence(Qt::Key_End), &TimelinePanel::goToEnd);
  playback->addSeparator();
  shortcut(tr("Range starts here (in)"), QKeySequence(Qt::Key_I), &TimelinePanel::setInPoint);
  shortcut(tr("Range ends here (out)"), QKeySequence(Qt::Key_O), &TimelinePanel::setOutPoint);
  playback->addAction(tr("Save range as..."), timeline_, &TimelinePanel::chooseExportSelection);
  playback->addSeparator();
  auto jump = [this, playback](const QString& text, const QKeySequence& keys, auto go) {
    QAction* action = playback->addAction(text, this, go);
    action->setShortcut(keys);
    action->setShortcutContext(Qt::WindowShortcut);
    addAction(action);
  };
  jump(tr("Next rejected frame"), QKeySequence(tr("Ctrl+Right")),
       [this] { jumpToFrame(FrameKind::Rejected, +1); });
  jump(tr("Previous rejected frame"), QKeySequence(tr("Ctrl+Left")),
       [this] { jumpToFrame(FrameKind::Rejected, -1); });
  jump(tr("Next re-estimated frame"), QKeySequence(tr("Ctrl+Shift+Right")),
       [this] { jumpToFrame(FrameKind::Reestimated, +1); });
  jump(tr("Previous re-estimated frame"), QKeySequence(tr("Ctrl+Shift+Left")),
       [this] { jumpToFrame(FrameKind::Reestimated, -1); });
  jump(tr("Worst-fitting frame"), QKeySequence(tr("Ctrl+B")), [this] { jumpToWorstFit(); });

  viewMenu_ = menuBar()->addMenu(tr("&View"));
  for (QDockWidget* dock : findChildren<QDockWidget*>())
    viewMenu_->addAction(dock->toggleViewAction());
  viewMenu_->addSeparator();
  // VTK's own "r" reset the zoom but not the rotation; these reset both, in both capture views.
  const std::pair<QString, CaptureView::CameraView> cameras[] = {
      {tr("Reset camera"), CaptureView::CameraView::Default},
      {tr("Camera from the front"), CaptureView::CameraView::Front},
      {tr("Camera from the side"), CaptureView::CameraView::Side},
      {tr("Camera from the top"), CaptureView::CameraView::Top}};
  int cameraKey = 0;
  for (const auto& [name, camera] : cameras) {
    QAction* action = viewMenu_->addAction(name, this, [this, cameraView = camera] {
      mainView_->setCameraView(cameraView);
      secondView_->setCameraView(cameraView);
    });
    action->setShortcut(QKeySequence(QStringLiteral("Ctrl+%1").arg(cameraKey++)));
    action->setObjectName(QStringLiteral("camera%1").arg(static_cast<int>(camera)));
  }
  // The person in both capture views: the background dimmed or hidden, the camera following.
  QAction* hideBackground = viewMenu_->addAction(tr("Hide the background points"));
  hideBackground->setObjectName(QStringLiteral("hideBackground"));
  hideBackground->setCheckable(true);
  hideBackground->setShortcut(QKeySequence(Qt::Key_B));
  connect(hideBackground, &QAction::toggled, this, [this](bool hidden) {
    mainView_->setBackgroundHidden(hidden);
    secondView_->setBackgroundHidden(hidden);
  });
  QAction* follow = viewMenu_->addAction(tr("Frame and follow the person"));
  follow->setObjectName(QStringLiteral("followPerson"));
  follow->setCheckable(true);
  follow->setChecked(true);
  follow->setShortcut(QKeySequence(Qt::Key_F));
  connect(follow, &QAction::toggled, this, [this](bool on) {
    mainView_->setFollowPerson(on);
    secondView_->setFollowPerson(on);
  });
  viewMenu_->addSeparator();
  viewMenu_->addAction(tr("Reset layout"), this, [this] {
    QSettings().remove(QStringLiteral("window/state"));
    for (QDockWidget* dock : findChildren<QDockWidget*>()) {
      dock->setFloating(false);
      dock->show();
    }
    applyDefaultLayout();
  });

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About Segue"), this,
                  [this] { QMessageBox::about(this, tr("About Segue"), aboutText()); });
}

QString MainWindow::aboutText() const {
  QStringList folders;
  for (const std::filesystem::path& folder : defaultPluginSearchPath())
    folders << QString::fromStdString(folder.string()).toHtmlEscaped();
  return tr("<h3>Segue %1</h3>"
            "<p>Depth-camera human motion: skeleton repair, motion similarity, motion graphs and "
            "transitions.</p>"
            "<p>Build %2<br>Qt %3, VTK %4</p>"
            "<p>Plugins are looked for in:<br>%5</p>")
      .arg(QString::fromUtf8(segueVersion()), QString::fromUtf8(segueBuildId()),
           QString::fromUtf8(qVersion()), QString::fromUtf8(vtkVersion::GetVTKVersion()),
           folders.join(QStringLiteral("<br>")));
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  const QStringList files = SessionController::recentFiles();
  for (const QString& file : files) {
    recentMenu_->addAction(file, this, [this, file] {
      if (confirmDiscard()) session_.open(file.toStdString());
    });
  }
  recentMenu_->setEnabled(!files.isEmpty());
}

void MainWindow::updateTitle() {
  const Session& session = session_.session();
  const QString name =
      session.filePath().empty()
          ? QString::fromStdString(session.name())
          : QFileInfo(QString::fromStdString(session.filePath().string())).fileName();
  setWindowTitle(QStringLiteral("%1%2 - Segue workbench")
                     .arg(name, session_.modified() ? QStringLiteral(" *") : QString()));
}

void MainWindow::showFailure(const QString& title, const QString& message) {
  lastError_ = message;
  statusText_->setText(title);
  if (options_.interactive) {
    QMessageBox::warning(this, title, message);
  } else {
    std::fprintf(stderr, "segue-workbench: %s: %s\n", qPrintable(title), qPrintable(message));
  }
}

bool MainWindow::jumpToFrame(FrameKind kind, int direction) {
  const FrameRef at = session_.primary();
  const std::shared_ptr<const CaptureReestimation> result = reestimation_->capture(at.capture);
  const QString what = kind == FrameKind::Rejected ? tr("rejected") : tr("re-estimated");
  if (!result) {
    statusText_->setText(tr("no re-estimation yet to find %1 frames in").arg(what));
    return false;
  }
  const FrameStatus wanted =
      kind == FrameKind::Rejected ? FrameStatus::Rejected : FrameStatus::Reestimated;
  const auto frames = static_cast<std::int64_t>(result->frames.size());
  for (std::int64_t f = at.frame + direction; f >= 0 && f < frames; f += direction) {
    if (result->frames[static_cast<std::size_t>(f)].status != wanted) continue;
    session_.setPrimaryFrame(f);
    return true;
  }
  statusText_->setText(direction > 0 ? tr("no %1 frame after frame %2").arg(what).arg(at.frame)
                                     : tr("no %1 frame before frame %2").arg(what).arg(at.frame));
  return false;
}

bool MainWindow::jumpToWorstFit() {
  const FrameRef at = session_.primary();
  const std::shared_ptr<const CaptureReestimation> result = reestimation_->capture(at.capture);
  std::int64_t worst = -1;
  double worstFit = -1.0;
  for (std::size_t f = 0; result && f < result->frames.size(); ++f) {
    const double fit = result->frames[f].fitBefore;
    if (std::isfinite(fit) && fit > worstFit) {
      worstFit = fit;
      worst = static_cast<std::int64_t>(f);
    }
  }
  if (worst < 0) {
    statusText_->setText(tr("no fitted frame to compare"));
    return false;
  }
  session_.setPrimaryFrame(worst);
  statusText_->setText(tr("worst fit: frame %1, %2 m").arg(worst).arg(worstFit, 0, 'f', 3));
  return true;
}

bool MainWindow::confirmDiscard() {
  if (!session_.modified() || !options_.interactive) return true;
  const auto answer = QMessageBox::question(
      this, tr("Unsaved changes"), tr("The session has unsaved changes. Save them first?"),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Save) return save();
  return answer == QMessageBox::Discard;
}

bool MainWindow::save() {
  // A number typed into a parameter box counts even before Enter or a change of focus.
  parametersPanel_->commitTypedValues();
  if (!session_.hasFile()) return saveAsDialog();
  return session_.save();
}

void MainWindow::openSessionDialog() {
  if (!confirmDiscard()) return;
  const QString file = QFileDialog::getOpenFileName(this, tr("Open session"), QString(),
                                                    tr("Segue sessions (*.json);;All files (*)"));
  if (!file.isEmpty()) session_.openSession(file.toStdString());
}

bool MainWindow::saveScreenshot(const QString& name, const QString& givenFile) {
  QWidget* widget = name == QStringLiteral("window") ? this : panel(name);
  if (widget == nullptr) return false;
  QString file = givenFile;
  if (file.isEmpty()) {
    file = QFileDialog::getSaveFileName(this, tr("Save screenshot"), name + QStringLiteral(".png"),
                                        tr("PNG images (*.png)"));
    if (file.isEmpty()) return false;
  }
  if (widget != this) showPanel(name);
  if (grabPanel(*widget).save(file, "PNG")) {
    statusText_->setText(tr("Saved %1").arg(file));
    return true;
  }
  showFailure(tr("Screenshot"), tr("Cannot write %1").arg(file));
  return false;
}

bool MainWindow::exportFrameCloud(const QString& givenFile) {
  const FrameRef shown = session_.primary();
  const std::shared_ptr<const Capture> capture = session_.capture(shown.capture);
  if (!capture || !capture->hasDepth()) {
    showFailure(tr("Export point cloud"), tr("The main view shows no capture with depth frames."));
    return false;
  }
  QString file = givenFile;
  if (file.isEmpty()) {
    // Recorded captures are named after their device URI: no folders in the suggestion.
    QString name = QString::fromStdString(capture->name());
    name.replace(QRegularExpression(QStringLiteral("[/\\\\:]+")), QStringLiteral("_"));
    const QString suggested = name + QStringLiteral("_%1.ply").arg(shown.frame);
    file = QFileDialog::getSaveFileName(this, tr("Export point cloud"), suggested,
                                        tr("PLY clouds (*.ply);;PCD clouds (*.pcd)"));
    if (file.isEmpty()) return false;
  }
  PluginOptions options;
  options.set("frame", std::to_string(shown.frame));
  // One frame: written here, in well under a second.
  const Status written = processPluginRegistry().write(*capture, nullptr, file.toStdString(),
                                                       options, "point_cloud_writer");
  if (!written.isOk()) {
    showFailure(tr("Export point cloud"), QString::fromStdString(written.describe()));
    return false;
  }
  statusText_->setText(tr("Saved %1").arg(file));
  return true;
}

void MainWindow::importCaptureDialog() {
  // Every format an importer plugin reads (MSRC-12, UTKinect, NTU, BVH, PCD/PLY, ONI, ...).
  const QStringList filters = captureFileFilters(processPluginRegistry());
  const QString file = QFileDialog::getOpenFileName(this, tr("Import capture file"), QString(),
                                                    filters.join(QStringLiteral(";;")));
  if (!file.isEmpty()) session_.openCapture(file.toStdString());
}

void MainWindow::fitCaptureDialog() {
  const int index = session_.primary().capture;
  const auto capture = session_.capture(index);
  if (!capture || !capture->hasDepth()) {
    QMessageBox::information(this, tr("Fit a skeleton"),
                             tr("The main view shows no capture with depth frames to fit to."));
    return;
  }
  const QString folder =
      QFileDialog::getSaveFileName(this, tr("Save the capture with its fitted skeleton as"),
                                   QString::fromStdString(capture->name() + "_fitted"));
  if (!folder.isEmpty()) session_.fitCaptureAs(index, folder.toStdString());
}

void MainWindow::recordDialog() {
  RecordDialog dialog(this);
  if (dialog.exec() != QDialog::Accepted) return;
  session_.recordCapture(dialog.source(), dialog.frames(), dialog.folder(), dialog.oniFile(),
                         dialog.registration(), dialog.fitSkeleton());
}

void MainWindow::openCaptureDialog() {
  // Native captures are folders; plugin formats are files.
  const QString folder = QFileDialog::getExistingDirectory(this, tr("Open capture folder"));
  if (!folder.isEmpty()) session_.openCapture(folder.toStdString());
}

bool MainWindow::saveAsDialog() {
  const QString file = QFileDialog::getSaveFileName(this, tr("Save session as"), QString(),
                                                    tr("Segue sessions (*.segue.json *.json)"));
  if (file.isEmpty()) return false;
  return session_.saveAs(file.toStdString());
}

void MainWindow::saveLayout() {
  QSettings settings;
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
}

void MainWindow::applyDefaultLayout() {
  // Default proportions: the main view widest, the right column split between the second
  // view and the similarity heatmap.
  auto dock = [this](const char* name) {
    return findChild<QDockWidget*>(QString::fromLatin1(name) + QStringLiteral("Dock"));
  };
  resizeDocks({dock("session"), dock("capture2")}, {240, 520}, Qt::Horizontal);
  resizeDocks({dock("capture2"), dock("similarity")}, {330, 420}, Qt::Vertical);
  resizeDocks({dock("session"), dock("parameters")}, {300, 360}, Qt::Vertical);
  // The bottom row a third of the height: the views and the parameters above need the rest.
  resizeDocks({dock("timeline")}, {std::max(280, height() * 34 / 100)}, Qt::Vertical);
  resizeDocks({dock("timeline"), dock("plots"), dock("transition")}, {330, 500, 450},
              Qt::Horizontal);
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  // Dock proportions only take once the window has its real size.
  if (!layoutRestored_ && !layoutApplied_) {
    layoutApplied_ = true;
    applyDefaultLayout();
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!confirmDiscard()) {
    event->ignore();
    return;
  }
  if (options_.restoreLayout) saveLayout();
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (!event->mimeData()->hasUrls()) return;
  for (const QUrl& url : event->mimeData()->urls()) {
    if (!url.isLocalFile()) return;
  }
  event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  for (const QUrl& url : event->mimeData()->urls()) {
    session_.open(url.toLocalFile().toStdString());
  }
  event->acceptProposedAction();
}

}  // namespace segue::app
