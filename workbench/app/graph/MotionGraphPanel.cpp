#include "graph/MotionGraphPanel.h"

#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMessageBox>
#include <QPixmap>
#include <QSplitter>
#include <QStyle>
#include <QToolButton>
#include <QVBoxLayout>

#include "graph/GraphPlayerView.h"
#include "graph/MotionGraphColours.h"
#include "graph/MotionGraphView.h"
#include "graph/WalkTimeline.h"
#include "segue/analysis/GraphWalk.h"
#include "segue/analysis/MotionGraphExport.h"
#include "segue/animation/Bvh.h"
#include "segue/capture/NativeFormat.h"
#include "segue/session/ParameterKeys.h"

namespace segue::app {

namespace {

constexpr int kMaxCandidates = 9;  // number keys 1-9

// What a walk-cloud export wrote and what its report measured, in a line.
QString describeWalkExport(const render::WalkExportResult& written,
                           const std::filesystem::path& file) {
  QString text = QObject::tr("wrote %1 frames of the walk's clouds beside %2")
                     .arg(written.frames)
                     .arg(QString::fromStdString(file.string()));
  if (written.colouredFrames > 0)
    text += QObject::tr(", %1 in camera colour").arg(written.colouredFrames);
  if (written.heldFrames > 0) text += QObject::tr(", %1 held").arg(written.heldFrames);
  if (!written.measured) return text;
  int inside = 0;
  for (const SeamCloudMeasure& seam : written.animation.seams)
    inside += seam.jump <= written.animation.withinClipP95 ? 1 : 0;
  text += QObject::tr(
              "; %1 of %2 seams jump within the clips' own 95th percentile (%3 mm); "
              "report in %4_report.json")
              .arg(inside)
              .arg(written.animation.seams.size())
              .arg(1000.0 * written.animation.withinClipP95, 0, 'f', 1)
              .arg(QString::fromStdString(file.stem().string()));
  return text;
}
// The mode box's coverage entry (the others hold TransitionMode values) and its target.
constexpr int kCoverageMode = 100;
constexpr double kPanelCoverage = 0.9;

QIcon swatch(const QColor& colour) {
  QPixmap pixmap(12, 12);
  pixmap.fill(colour);
  return QIcon(pixmap);
}

// Keys the panel takes for itself while it has focus (before the window's shortcuts).
bool isPanelKey(const QKeyEvent& key) {
  const Qt::KeyboardModifiers modifiers = key.modifiers() & ~Qt::KeypadModifier;
  if (modifiers != Qt::NoModifier) return false;
  switch (key.key()) {
    case Qt::Key_Space:
    case Qt::Key_Escape:
    case Qt::Key_Right:
      return true;
    default:
      return key.key() >= Qt::Key_1 && key.key() <= Qt::Key_9;
  }
}

}  // namespace

MotionGraphPanel::MotionGraphPanel(SessionController& session, PipelineParameters& parameters,
                                   QWidget* parent)
    : QWidget(parent), session_(session), parameters_(parameters) {
  setFocusPolicy(Qt::StrongFocus);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(3);
  auto* controls = new QHBoxLayout;
  roleBox_ = new QComboBox(this);
  roleBox_->addItem(tr("Sensor"), static_cast<int>(TrackRole::Sensor));
  roleBox_->addItem(tr("Re-estimated"), static_cast<int>(TrackRole::Reestimated));
  roleBox_->addItem(tr("Truth"), static_cast<int>(TrackRole::GroundTruth));
  roleBox_->setToolTip(tr("The skeleton track the graph is built from"));
  controls->addWidget(roleBox_);
  modeBox_ = new QComboBox(this);
  modeBox_->addItem(tr("Best pair (paper)"), static_cast<int>(TransitionMode::BestPair));
  modeBox_->addItem(tr("Local minima (Kovar)"), static_cast<int>(TransitionMode::AllLocalMinima));
  modeBox_->addItem(tr("Coverage 90 %"), kCoverageMode);
  modeBox_->setToolTip(
      tr("Transition edges: the one best frame pair of each ordered clip pair "
         "(the motion-graph paper), every local minimum of DistMotion below the "
         "threshold (at most 8 per clip pair), or the best pairs plus the cheapest "
         "further minima until the largest strongly connected component holds 90 % "
         "of the frames"));
  controls->addWidget(modeBox_);
  for (QComboBox* box : {roleBox_, modeBox_}) {
    // Narrow docks: the boxes give way before the window grows.
    box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    box->setMinimumContentsLength(4);
  }
  exportButton_ = new QToolButton(this);
  exportButton_->setText(tr("Export..."));
  exportButton_->setToolTip(tr("Write the graph as JSON, GraphML, Graphviz DOT or NumPy arrays"));
  layout->addLayout(controls);

  auto* splitter = new QSplitter(Qt::Horizontal, this);
  view_ = new MotionGraphView(splitter);
  view_->setObjectName(QStringLiteral("motionGraphView"));
  splitter->addWidget(view_);
  splitter->addWidget(buildPlayerColumn());
  splitter->setStretchFactor(0, 3);
  splitter->setStretchFactor(1, 2);
  splitter->setSizes({600, 400});  // as proportions: the player needs room for its list
  splitter->setChildrenCollapsible(false);
  layout->addWidget(splitter, 1);
  controls->addSpacing(6);
  controls->addWidget(playButton_);
  controls->addWidget(stepButton_);
  controls->addWidget(followBox_);
  controls->addStretch(1);
  controls->addWidget(exportButton_);

  readout_ = new QLabel(this);
  readout_->setObjectName(QStringLiteral("readout"));
  readout_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  summary_ = new QLabel(this);
  summary_->setObjectName(QStringLiteral("summary"));
  summary_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  layout->addWidget(readout_);
  layout->addWidget(summary_);

  debounce_.setSingleShot(true);
  debounce_.setInterval(250);
  connect(&debounce_, &QTimer::timeout, this, &MotionGraphPanel::recompute);
  for (QComboBox* box : {roleBox_, modeBox_}) {
    connect(box, qOverload<int>(&QComboBox::currentIndexChanged), this,
            &MotionGraphPanel::scheduleRecompute);
  }
  connect(&parameters_, &PipelineParameters::changed, this, [this](const QString& key) {
    if (key.startsWith(QStringLiteral("similarity.")) ||
        key.startsWith(QStringLiteral("transition.")) ||
        key.startsWith(QStringLiteral("selfloop."))) {
      scheduleRecompute();
    }
  });
  connect(&session_, &SessionController::sessionChanged, this, [this] {
    job_.cancel();  // a graph of the previous captures must not arrive after the new session
    cloudJob_.cancel();
    setClouds({});
    result_.reset();
    view_->clear();
    player_.setGraph(nullptr);
    playerView_->setTracks({});
    summary_->clear();
    scheduleRecompute();
  });
  connect(view_, &MotionGraphView::edgeHovered, this, &MotionGraphPanel::showHover);
  connect(view_, &MotionGraphView::edgeClicked, this, &MotionGraphPanel::selectEdge);
  connect(view_, &MotionGraphView::nodeHovered, this, [this](int node) {
    const MotionGraph* graph = view_->graph();
    if (graph == nullptr || node < 0) {
      readout_->setText(readoutText_);
      return;
    }
    const GraphNode& n = graph->nodes()[static_cast<std::size_t>(node)];
    const bool kept = static_cast<std::size_t>(node) < result_->inLargestComponent.size() &&
                      result_->inLargestComponent[static_cast<std::size_t>(node)];
    readout_->setText(
        tr("node %1: %2 frames %3-%4 (%5 frames)%6; click to play from here")
            .arg(node)
            .arg(QString::fromStdString(graph->clips()[static_cast<std::size_t>(n.clip)].name))
            .arg(n.firstFrame)
            .arg(n.lastFrame)
            .arg(n.frameCount())
            .arg(kept ? QString() : tr(", pruned")));
  });
  connect(view_, &MotionGraphView::nodeClicked, this, [this](int node, std::int64_t frame) {
    player_.seek(view_->graph()->nodes()[static_cast<std::size_t>(node)].clip, frame);
  });
  connect(&player_, &GraphPlayer::positionChanged, this, &MotionGraphPanel::playerMoved);
  connect(&walkVideo_, &PreviewExport::finished, this, [this](bool ok, const QString& message) {
    playerStatus_->setText(message);
    emit walkCloudsExported(ok, message);
  });
  connect(&player_, &GraphPlayer::pickChanged, this, &MotionGraphPanel::updateCandidates);
  connect(&player_, &GraphPlayer::playingChanged, this, [this](bool playing) {
    playButton_->setIcon(
        style()->standardIcon(playing ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
    playButton_->setText(playing ? tr("Pause") : tr("Play"));
  });
  connect(&player_, &GraphPlayer::deadEnd, this, [this](int node) {
    playerStatus_->setText(tr("node %1 has no way on: the walk ends here").arg(node));
  });
  connect(exportButton_, &QToolButton::clicked, this, &MotionGraphPanel::chooseExport);
  readoutText_ = tr("hover an edge for its frames and cost; click to select it");
  readout_->setText(readoutText_);
  if (session_.captureCount() > 0) scheduleRecompute();
}

QWidget* MotionGraphPanel::buildPlayerColumn() {
  auto* column = new QWidget(this);
  auto* layout = new QVBoxLayout(column);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  playerView_ = new GraphPlayerView(column);
  playerView_->setObjectName(QStringLiteral("graphPlayerView"));
  showsBox_ = new QComboBox(column);
  layout->addWidget(showsBox_);
  layout->addWidget(playerView_, 1);
  walkTimeline_ = new WalkTimeline(column);
  walkTimeline_->setObjectName(QStringLiteral("walkTimeline"));
  layout->addWidget(walkTimeline_);
  connect(walkTimeline_, &WalkTimeline::seamHovered, this, &MotionGraphPanel::showHover);
  playButton_ = new QToolButton(column);
  playButton_->setObjectName(QStringLiteral("graphPlayButton"));
  playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  playButton_->setText(tr("Play"));
  playButton_->setToolTip(tr("Play / pause the walk through the graph (Space)"));
  stepButton_ = new QToolButton(column);
  stepButton_->setIcon(style()->standardIcon(QStyle::SP_MediaSeekForward));
  stepButton_->setToolTip(tr("One frame on (Right)"));
  followBox_ = new QCheckBox(tr("Follow"), column);
  followBox_->setChecked(true);
  followBox_->setToolTip(tr("The main capture view follows the player"));
  showsBox_->setObjectName(QStringLiteral("playerShowsBox"));
  showsBox_->addItem(tr("Skeleton"), static_cast<int>(PlayerShows::Skeleton));
  showsBox_->addItem(tr("Cloud"), static_cast<int>(PlayerShows::CloudDepth));
  showsBox_->addItem(tr("Cloud by bone"), static_cast<int>(PlayerShows::CloudBones));
  showsBox_->addItem(tr("Cloud in colour"), static_cast<int>(PlayerShows::CloudCamera));
  showsBox_->setToolTip(
      tr("What the player shows: the skeleton, or the captured person's cloud (coloured by "
         "depth, by the bone each point is bound to, or by the camera where the capture has "
         "registered colour), posed onto the smoothed skeleton "
         "around each seam"));
  showsBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  showsBox_->setMinimumContentsLength(5);
  connect(showsBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    const auto shows = static_cast<PlayerShows>(showsBox_->currentData().toInt());
    playerView_->setShows(shows);
    if (shows != PlayerShows::Skeleton && clouds_.empty()) loadClouds();
    playerMoved();
  });
  playerStatus_ = new QLabel(column);
  playerStatus_->setObjectName(QStringLiteral("playerStatus"));
  playerStatus_->setWordWrap(true);
  playerStatus_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  layout->addWidget(playerStatus_);
  candidateLayout_ = new QVBoxLayout;
  candidateLayout_->setSpacing(1);
  for (int k = 0; k < kMaxCandidates; ++k) {
    auto* button = new QToolButton(column);
    button->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    button->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    button->setCheckable(true);
    button->setFocusPolicy(Qt::NoFocus);
    button->hide();
    connect(button, &QToolButton::clicked, this, [this, k] {
      if (k < static_cast<int>(shownCandidates_.size())) {
        player_.pick(shownCandidates_[static_cast<std::size_t>(k)]);
      }
      updateCandidates();  // a click must not leave the button's own check state behind
    });
    candidateLayout_->addWidget(button);
    candidateButtons_.push_back(button);
  }
  layout->addLayout(candidateLayout_);
  connect(playButton_, &QToolButton::clicked, &player_, &GraphPlayer::togglePlay);
  connect(stepButton_, &QToolButton::clicked, this, [this] {
    QKeyEvent right(QEvent::KeyPress, Qt::Key_Right, Qt::NoModifier);
    keyPressEvent(&right);
  });
  return column;
}

void MotionGraphPanel::setRole(TrackRole role) {
  roleBox_->setCurrentIndex(roleBox_->findData(static_cast<int>(role)));
}

void MotionGraphPanel::setMode(TransitionMode mode) {
  modeBox_->setCurrentIndex(modeBox_->findData(static_cast<int>(mode)));
}

void MotionGraphPanel::setFollowMainView(bool follow) {
  followBox_->setChecked(follow);
}

void MotionGraphPanel::setClouds(std::vector<PlayerCloudClip> clouds) {
  clouds_ = std::move(clouds);
  hoveredJumps_.clear();
  playerView_->setClouds(clouds_);
  if (!clouds_.empty()) startPendingVideo();
}

void MotionGraphPanel::setPlayerShows(PlayerShows shows) {
  showsBox_->setCurrentIndex(showsBox_->findData(static_cast<int>(shows)));
}

void MotionGraphPanel::loadClouds() {
  if (!result_ || !result_->status) return;
  std::vector<std::shared_ptr<const Capture>> captures;
  for (int k = 0; k < session_.captureCount(); ++k) {
    auto capture = session_.capture(k);
    if (!capture) return;
    captures.push_back(std::move(capture));
  }
  const auto tracks = result_->tracks;
  const std::filesystem::path recipe = render::recipeBeside(session_.session().filePath());
  playerStatus_->setText(tr("loading the person's clouds..."));
  cloudJob_.start([this, captures = std::move(captures), tracks,
                   recipe](const ProgressReporter& progress) -> std::function<void()> {
    auto loaded =
        std::make_shared<PlayerClouds>(loadPlayerClouds(captures, tracks, recipe, progress));
    return [this, loaded] {
      if (!loaded->status) {
        playerStatus_->setText(
            tr("no person clouds: %1").arg(QString::fromStdString(loaded->status.describe())));
        return;
      }
      setClouds(loaded->clips);
      int usable = 0;
      for (const PlayerCloudClip& clip : clouds_)
        usable += clip.usable() ? 1 : 0;
      playerStatus_->setText(tr("person clouds of %1 of %2 captures; %3 background points "
                                "dropped")
                                 .arg(usable)
                                 .arg(clouds_.size())
                                 .arg(loaded->droppedPoints));
      playerMoved();
    };
  });
}

std::vector<Eigen::Vector3f> MotionGraphPanel::seamPoseNow() const {
  const MotionGraph* graph = player_.graph().get();
  const PlayerPosition& at = player_.position();
  const int n = parameters_.intValue(QString::fromLatin1(parameter_keys::kSmoothFrames));
  if (graph == nullptr || at.node < 0 || clouds_.empty() || n <= 0) return {};
  // About to cross: the edge the player will take at this node's end.
  const GraphNode& node = graph->nodes()[static_cast<std::size_t>(at.node)];
  const std::int64_t toEnd = node.lastFrame - at.frame;
  if (toEnd < n) {
    const int e = player_.edgeTakenAfter(at.node);
    if (e >= 0) {
      const GraphEdge& edge = graph->edges()[static_cast<std::size_t>(e)];
      if (edge.kind != EdgeKind::Continuation) {
        return seamPose(clouds_,
                        {edge.sourceClip, edge.sourceFrame, edge.targetClip, edge.targetFrame},
                        -(toEnd + 1), n)
            .value_or(std::vector<Eigen::Vector3f>{});
      }
    }
  }
  // Just crossed: the walk's last two segments meet at a jump.
  const GraphWalk& walk = player_.walk();
  if (walk.segments.size() >= 2 && !walk.connections.empty()) {
    const WalkSegment& now = walk.segments.back();
    const WalkSegment& before = walk.segments[walk.segments.size() - 2];
    const std::int64_t since = at.frame - now.firstFrame;
    if (now.clip == at.clip && since >= 0 && since < n) {
      return seamPose(clouds_, {before.clip, before.lastFrame, now.clip, now.firstFrame - 1}, since,
                      n)
          .value_or(std::vector<Eigen::Vector3f>{});
    }
  }
  return {};
}

void MotionGraphPanel::setTrackSource(
    std::function<std::shared_ptr<const SkeletonTrack>(int capture)> source) {
  trackSource_ = std::move(source);
}

void MotionGraphPanel::tracksChanged() {
  if (static_cast<TrackRole>(roleBox_->currentData().toInt()) == TrackRole::Reestimated) {
    scheduleRecompute();
  }
}

void MotionGraphPanel::scheduleRecompute() {
  if (session_.captureCount() == 0) return;
  debounce_.start();
}

void MotionGraphPanel::recompute() {
  std::vector<std::shared_ptr<const Capture>> captures;
  for (int k = 0; k < session_.captureCount(); ++k) {
    auto capture = session_.capture(k);
    if (!capture) return;
    captures.push_back(std::move(capture));
  }
  if (captures.empty()) return;
  MotionGraphRequest request;
  request.role = static_cast<TrackRole>(roleBox_->currentData().toInt());
  if (modeBox_->currentData().toInt() == kCoverageMode) {
    request.mode = TransitionMode::BestPair;
    request.targetCoverage = kPanelCoverage;
  } else {
    request.mode = static_cast<TransitionMode>(modeBox_->currentData().toInt());
  }
  request.window = parameters_.intValue(QStringLiteral("similarity.window"));
  request.features = parameters_.features();
  request.transitionThreshold = parameters_.value(QStringLiteral("transition.threshold"));
  request.selfLoopThreshold = parameters_.value(QStringLiteral("selfloop.threshold"));
  request.minLoopSeconds = parameters_.value(QStringLiteral("selfloop.minLoopSeconds"));
  request.selfLoopRule = parameters_.selfLoopRule();
  request.maxPeriodSeconds = parameters_.maxPeriodSeconds();
  if (request.role == TrackRole::Reestimated && trackSource_) {
    for (int k = 0; k < static_cast<int>(captures.size()); ++k)
      request.tracks.push_back(trackSource_(k));
  }
  summary_->setText(
      tr("building the motion graph of %n capture(s)...", "", static_cast<int>(captures.size())));
  job_.start([this, captures = std::move(captures),
              request](const ProgressReporter& progress) -> std::function<void()> {
    auto result =
        std::make_shared<const MotionGraphResult>(computeMotionGraph(captures, request, progress));
    return [this, result] { showResult(result); };
  });
}

void MotionGraphPanel::showResult(std::shared_ptr<const MotionGraphResult> result) {
  // What the user was looking at, found again in the new graph where it still exists.
  std::optional<GraphEdge> selected;
  if (const MotionGraph* old = view_->graph(); old != nullptr && view_->selectedEdge() >= 0) {
    selected = old->edges()[static_cast<std::size_t>(view_->selectedEdge())];
  }
  const PlayerPosition position = player_.position();
  const bool wasPlaying = player_.playing();

  result_ = std::move(result);
  view_->setResult(result_);
  // The clouds are bound to the graph's tracks: a new graph may have others.
  cloudJob_.cancel();
  setClouds({});
  if (!result_->status) {
    player_.setGraph(nullptr);
    playerView_->setTracks({});
    summary_->setText(QString::fromStdString(result_->status.describe()));
    emit computed();
    return;
  }
  const MotionGraph& graph = result_->graph;
  playerView_->setTracks(result_->tracks);
  if (playerView_->shows() != PlayerShows::Skeleton) loadClouds();
  player_.setGraph(std::shared_ptr<const MotionGraph>(result_, &result_->graph));
  if (position.node >= 0) player_.seek(position.clip, position.frame);
  if (wasPlaying) player_.play();
  if (selected) {
    const std::optional<int> again = graph.findEdge(selected->sourceClip, selected->sourceFrame,
                                                    selected->targetClip, selected->targetFrame);
    if (again) view_->setSelectedEdge(*again);
  }

  QStringList lines;
  const QString cycle = result_->pruning.keptNodes > 0
                            ? tr("pruning keeps %1").arg(result_->pruning.keptNodes)
                            : tr("no cycle: pruning keeps none");
  const GraphConnectivity& reach = result_->connectivity;
  QString covered =
      tr("largest strongly connected component: %1 of %2 frames (%3 %), %4 of %5 clips")
          .arg(reach.sccFrames)
          .arg(reach.frames)
          .arg(100.0 * reach.frameShare(), 0, 'f', 1)
          .arg(reach.sccClips)
          .arg(reach.clips);
  if (std::isfinite(reach.costMedian)) {
    covered += tr("; its jumps cost median %1, 90th percentile %2, max %3 m")
                   .arg(reach.costMedian, 0, 'f', 3)
                   .arg(reach.costP90, 0, 'f', 3)
                   .arg(reach.costMax, 0, 'f', 3);
  }
  if (!result_->coverageReached)
    covered += tr(" (coverage target not reached below the threshold)");
  lines << tr("%1 nodes, %2 edges (%3 self-loops, %4 transitions, %5 continuations); %6")
               .arg(graph.nodeCount())
               .arg(graph.edgeCount())
               .arg(graph.edgeCount(EdgeKind::SelfLoop))
               .arg(graph.edgeCount(EdgeKind::Transition))
               .arg(graph.edgeCount(EdgeKind::Continuation))
               .arg(cycle);
  QStringList noLoop;
  for (std::size_t c = 0; c < result_->selfLoopStatus.size(); ++c) {
    if (!result_->selfLoopStatus[c]) noLoop << QString::fromStdString(graph.clips()[c].name);
  }
  QString settings =
      tr("%1 track, N = %2, transition < %3 m, self-loop < %4 m, loops >= %5 s")
          .arg(QString::fromUtf8(toString(result_->roleUsed)))
          .arg(parameters_.intValue(QStringLiteral("similarity.window")))
          .arg(parameters_.value(QStringLiteral("transition.threshold")), 0, 'f', 2)
          .arg(parameters_.value(QStringLiteral("selfloop.threshold")), 0, 'f', 2)
          .arg(parameters_.value(QStringLiteral("selfloop.minLoopSeconds")), 0, 'f', 1);
  if (parameters_.selfLoopRule() == SelfLoopRule::Paper) settings += tr(", paper loop rule");
  if (!noLoop.isEmpty())
    settings += tr("; no self-loop: %1").arg(noLoop.join(QStringLiteral(", ")));
  lines << settings;
  lines.insert(1, covered);
  // The reachable share first: a narrow dock cuts the end of the line.
  QString reachable = tr("%1 % of frames reachable").arg(100.0 * reach.frameShare(), 0, 'f', 0);
  if (!result_->coverageReached)
    reachable += tr(" (%1 % not reachable below the threshold)").arg(kPanelCoverage * 100.0);
  summary_->setText(reachable + QStringLiteral("; ") + lines.front());
  summary_->setToolTip(lines.join(QStringLiteral("\n")));
  emit computed();
}

QString MotionGraphPanel::describeEdge(int e) const {
  const MotionGraph* graph = view_->graph();
  if (graph == nullptr || e < 0 || e >= graph->edgeCount()) return {};
  const GraphEdge& edge = graph->edges()[static_cast<std::size_t>(e)];
  const auto name = [graph](int clip) {
    return QString::fromStdString(graph->clips()[static_cast<std::size_t>(clip)].name);
  };
  switch (edge.kind) {
    case EdgeKind::Continuation:
      return tr("continuation: %1 frame %2 to %3 (node %4 to %5)")
          .arg(name(edge.sourceClip))
          .arg(edge.sourceFrame)
          .arg(edge.sourceFrame + 1)
          .arg(edge.source)
          .arg(edge.target);
    case EdgeKind::SelfLoop: {
      const double fps = graph->clips()[static_cast<std::size_t>(edge.sourceClip)].fps;
      const std::int64_t length = edge.sourceFrame - edge.targetFrame;
      return tr("self-loop of %1: frame %2 back to %3 (%4 frames, %5 s), DistMotion %6")
          .arg(name(edge.sourceClip))
          .arg(edge.sourceFrame)
          .arg(edge.targetFrame)
          .arg(length)
          .arg(static_cast<double>(length) / fps, 0, 'f', 2)
          .arg(edge.cost, 0, 'f', 3);
    }
    case EdgeKind::Transition:
      return tr("transition: %1 frame %2 to %3 frame %4, DistMotion %5")
          .arg(name(edge.sourceClip))
          .arg(edge.sourceFrame)
          .arg(name(edge.targetClip))
          .arg(edge.targetFrame)
          .arg(edge.cost, 0, 'f', 3);
  }
  return {};
}

void MotionGraphPanel::showHover(int edge) {
  if (edge < 0) {
    readout_->setText(readoutText_);
    return;
  }
  QString text = describeEdge(edge);
  const MotionGraph* graph = view_->graph();
  if (graph != nullptr && !clouds_.empty() && edge < graph->edgeCount()) {
    // With the person's clouds loaded: how far the cloud jumps across this seam.
    const GraphEdge& e = graph->edges()[static_cast<std::size_t>(edge)];
    if (e.kind != EdgeKind::Continuation) {
      const int n = parameters_.intValue(QString::fromLatin1(parameter_keys::kSmoothFrames));
      auto cached = hoveredJumps_.find(edge);
      if (cached == hoveredJumps_.end() || cached->second.smoothFrames != n) {
        const PlayerSeam seam{e.sourceClip, e.sourceFrame, e.targetClip, e.targetFrame};
        cached =
            hoveredJumps_.insert_or_assign(edge, HoveredJump{n, seamCloudJump(clouds_, seam, n)})
                .first;
      }
      const std::optional<SeamCloudJump>& jump = cached->second.jump;
      if (jump) {
        text += tr("; the cloud jumps %1 mm at the seam as cut").arg(1000.0 * jump->cut, 0, 'f', 1);
        if (std::isfinite(jump->posed)) {
          text += tr(", %1 mm posed").arg(1000.0 * jump->posed, 0, 'f', 1);
        }
        if (std::isfinite(jump->truthCut)) {
          text += tr("; %1 mm from the true body as cut").arg(1000.0 * jump->truthCut, 0, 'f', 1);
          if (std::isfinite(jump->truthPosed))
            text += tr(", %1 mm posed").arg(1000.0 * jump->truthPosed, 0, 'f', 1);
        }
      }
    }
  }
  readout_->setText(text);
}

int MotionGraphPanel::selectedEdge() const {
  return view_->selectedEdge();
}

void MotionGraphPanel::selectEdge(int e) {
  const MotionGraph* graph = view_->graph();
  if (graph == nullptr || e < 0 || e >= graph->edgeCount()) {
    view_->setSelectedEdge(-1);
    readoutText_ = tr("hover an edge for its frames and cost; click to select it");
    readout_->setText(readoutText_);
    return;
  }
  view_->setSelectedEdge(e);
  readoutText_ = tr("selected %1").arg(describeEdge(e));
  readout_->setText(readoutText_);
  // At a branch point ahead, selecting one of its edges is a pick.
  if (std::find(shownCandidates_.begin(), shownCandidates_.end(), e) != shownCandidates_.end()) {
    player_.pick(e);
  }
  const GraphEdge& edge = graph->edges()[static_cast<std::size_t>(e)];
  if (edge.kind == EdgeKind::Continuation) return;
  if (!player_.playing()) {
    // The two matched frames side by side, as a heatmap click shows them.
    session_.setPrimary({.capture = edge.sourceClip, .frame = edge.sourceFrame});
    session_.setSecondary({.capture = edge.targetClip, .frame = edge.targetFrame});
  }
  emit connectionSelected(edge.sourceClip, edge.sourceFrame, edge.targetClip, edge.targetFrame);
}

void MotionGraphPanel::playerMoved() {
  const PlayerPosition& at = player_.position();
  view_->setPlayhead(at.clip, at.frame);
  walkTimeline_->setWalk(player_.walk(), player_.graph().get(),
                         parameters_.intValue(QString::fromLatin1(parameter_keys::kSmoothFrames)));
  playerView_->showPose(at.clip, at.frame,
                        playerView_->shows() == PlayerShows::Skeleton
                            ? std::vector<Eigen::Vector3f>{}
                            : seamPoseNow());
  updateCandidates();
  if (at.node >= 0 && player_.playing() && followBox_->isChecked()) {
    session_.setPrimary({.capture = at.clip, .frame = at.frame});
  }
}

void MotionGraphPanel::updateCandidates() {
  const MotionGraph* graph = player_.graph().get();
  const PlayerPosition& at = player_.position();
  std::optional<UpcomingBranch> branch;
  if (graph != nullptr && at.node >= 0) branch = player_.upcomingBranch(player_.lookAheadFrames());
  shownCandidates_ = branch ? branch->candidates : std::vector<int>{};
  if (shownCandidates_.size() > static_cast<std::size_t>(kMaxCandidates)) {
    shownCandidates_.resize(kMaxCandidates);
  }
  const int taken = player_.pickedEdge().value_or(branch ? branch->defaultEdge : -1);
  view_->setCandidates(shownCandidates_, taken);
  std::vector<GhostPose> ghosts;
  for (std::size_t k = 0; k < candidateButtons_.size(); ++k) {
    QToolButton* button = candidateButtons_[k];
    if (k >= shownCandidates_.size()) {
      button->hide();
      continue;
    }
    const int e = shownCandidates_[k];
    const GraphEdge& edge = graph->edges()[static_cast<std::size_t>(e)];
    const QColor colour = graphColours::candidate(static_cast<int>(k));
    const QString target =
        QString::fromStdString(graph->clips()[static_cast<std::size_t>(edge.targetClip)].name);
    QString text;
    switch (edge.kind) {
      case EdgeKind::SelfLoop:
        text = tr("%1  loop back to %2").arg(k + 1).arg(edge.targetFrame + 1);
        break;
      case EdgeKind::Continuation:
        text = tr("%1  go on to %2").arg(k + 1).arg(edge.targetFrame + 1);
        break;
      case EdgeKind::Transition:
        text = tr("%1  %2 @ %3").arg(k + 1).arg(target).arg(edge.targetFrame + 1);
        break;
    }
    if (edge.kind != EdgeKind::Continuation) text += tr("  (%1)").arg(edge.cost, 0, 'f', 2);
    if (e == branch->defaultEdge && !player_.pickedEdge()) text += tr(", default");
    button->setText(text);
    button->setToolTip(describeEdge(e));
    button->setIcon(swatch(colour));
    button->setChecked(e == taken);
    button->show();
    ghosts.push_back({.clip = edge.targetClip,
                      .frame = edge.targetFrame + 1,
                      .colour = colour,
                      .picked = e == taken});
  }
  playerView_->setGhosts(std::move(ghosts));

  if (graph == nullptr || at.node < 0) {
    playerStatus_->setText(tr("no graph to play"));
    return;
  }
  const MotionGraphClip& clip = graph->clips()[static_cast<std::size_t>(at.clip)];
  QString status = tr("<b>%1</b> frame %2 (node %3)")
                       .arg(QString::fromStdString(clip.name).toHtmlEscaped())
                       .arg(at.frame)
                       .arg(at.node);
  if (branch) {
    status += tr("<br>branch in %1 s: pick 1-%2")
                  .arg(static_cast<double>(branch->framesAway) / clip.fps, 0, 'f', 1)
                  .arg(shownCandidates_.size());
  }
  if (playerView_->shows() == PlayerShows::CloudCamera && playerView_->cloudPointCount() > 0 &&
      !playerView_->cloudInCameraColour()) {
    status += tr("<br>no colour registered to this capture's depth: coloured by depth");
  }
  playerStatus_->setText(status);
}

bool MotionGraphPanel::event(QEvent* event) {
  // Space and the number keys are window shortcuts elsewhere (the timeline, the transition
  // preview); while this panel has focus they drive the graph player instead.
  if (event->type() == QEvent::ShortcutOverride && isPanelKey(*static_cast<QKeyEvent*>(event))) {
    event->accept();
    return true;
  }
  return QWidget::event(event);
}

void MotionGraphPanel::keyPressEvent(QKeyEvent* event) {
  if (!isPanelKey(*event)) {
    QWidget::keyPressEvent(event);
    return;
  }
  switch (event->key()) {
    case Qt::Key_Space:
      player_.togglePlay();
      break;
    case Qt::Key_Escape:
      player_.clearPick();
      break;
    case Qt::Key_Right:
      if (player_.playing()) break;
      if (player_.step() && followBox_->isChecked()) {
        session_.setPrimary(
            {.capture = player_.position().clip, .frame = player_.position().frame});
      }
      break;
    default:
      player_.pickCandidate(event->key() - Qt::Key_0);
      break;
  }
  event->accept();
}

bool MotionGraphPanel::exportTo(const QString& file, QString* error) {
  const MotionGraph* graph = view_->graph();
  if (graph == nullptr) {
    if (error != nullptr) *error = tr("no motion graph to export");
    return false;
  }
  const std::filesystem::path path = file.toStdString();
  Status written;
  if (file.endsWith(QStringLiteral(".bvh"), Qt::CaseInsensitive) ||
      file.endsWith(QStringLiteral(".csv"), Qt::CaseInsensitive)) {
    written = exportWalk(path);
  } else if (file.endsWith(QStringLiteral(".ply"), Qt::CaseInsensitive)) {
    written = exportWalkClouds(path);
  } else if (file.endsWith(QStringLiteral(".ogv"), Qt::CaseInsensitive) ||
             file.endsWith(QStringLiteral(".mp4"), Qt::CaseInsensitive)) {
    written = exportWalkVideo(path);
  } else if (file.endsWith(QStringLiteral(".graphml"), Qt::CaseInsensitive)) {
    written = writeMotionGraphGraphML(*graph, path);
  } else if (file.endsWith(QStringLiteral(".dot"), Qt::CaseInsensitive) ||
             file.endsWith(QStringLiteral(".gv"), Qt::CaseInsensitive)) {
    written = writeMotionGraphDot(*graph, path);
  } else if (file.endsWith(QStringLiteral(".json"), Qt::CaseInsensitive)) {
    written = writeMotionGraphJson(*graph, path);
  } else if (file.endsWith(QStringLiteral(".npz"), Qt::CaseInsensitive)) {
    written = writeMotionGraphArchive(*graph, path);
  } else {
    written = Status(
        StatusCode::Unsupported,
        "motion graphs are written as .json, .graphml, .dot or .npz, the played walk as .bvh "
        "or .csv, its person clouds as .ply, or as a video (.ogv, .mp4)",
        {.file = path.string()});
  }
  if (!written && error != nullptr) *error = QString::fromStdString(written.describe());
  return written.isOk();
}

Status MotionGraphPanel::exportWalkClouds(const std::filesystem::path& file) {
  const Location here{.file = file.string()};
  const GraphWalk walk = player_.walk();
  if (!result_ || walk.segments.empty() || walk.frameCount() < 2) {
    return Status(StatusCode::InvalidArgument,
                  "no walk played yet: play through the graph (Space) before exporting it", here);
  }
  std::vector<std::shared_ptr<const Capture>> captures;
  for (int k = 0; k < session_.captureCount(); ++k) {
    auto capture = session_.capture(k);
    if (!capture) return Status(StatusCode::InvalidArgument, "the session is still opening", here);
    captures.push_back(std::move(capture));
  }
  const int smoothFrames = parameters_.intValue(QString::fromLatin1(parameter_keys::kSmoothFrames));
  std::vector<std::string> names;
  for (const MotionGraphClip& clip : result_->graph.clips())
    names.push_back(clip.name);
  const std::filesystem::path recipe = render::recipeBeside(session_.session().filePath());
  cloudExportJob_.start([this, result = result_, clouds = clouds_, captures = std::move(captures),
                         walk, smoothFrames, names, file,
                         recipe](const ProgressReporter& progress) -> std::function<void()> {
    std::vector<PlayerCloudClip> clips = clouds;
    if (clips.empty()) {
      PlayerClouds loaded =
          loadPlayerClouds(captures, result->tracks, recipe, progress.stage(0.0, 0.3));
      if (!loaded.status) {
        const QString message = QString::fromStdString(loaded.status.describe());
        return [this, message] { emit walkCloudsExported(false, message); };
      }
      clips = std::move(loaded.clips);
    }
    const auto written = writeWalkClouds(walk, result->graph, clips, names, smoothFrames, file,
                                         recipe, progress.stage(clouds.empty() ? 0.3 : 0.0, 1.0));
    const QString message = written ? describeWalkExport(*written, file)
                                    : QString::fromStdString(written.status().describe());
    const bool ok = written.isOk();
    return [this, ok, message] {
      playerStatus_->setText(message);
      emit walkCloudsExported(ok, message);
    };
  });
  return Status::ok();
}

Status MotionGraphPanel::exportWalkVideo(const std::filesystem::path& file) {
  const Location here{.file = file.string()};
  const GraphWalk walk = player_.walk();
  if (!result_ || walk.segments.empty() || walk.frameCount() < 2) {
    return Status(StatusCode::InvalidArgument,
                  "no walk played yet: play through the graph (Space) before exporting it", here);
  }
  if (walkVideo_.running() || pendingVideo_) {
    return Status(StatusCode::InvalidArgument, "a video of the walk is being written", here);
  }
  pendingVideo_ = PendingVideo{walk, file};
  if (clouds_.empty()) {
    // The clouds load first; the video starts once they are in (setClouds).
    if (!cloudJob_.running()) loadClouds();
    return Status::ok();
  }
  startPendingVideo();
  return Status::ok();
}

void MotionGraphPanel::startPendingVideo() {
  if (!pendingVideo_ || clouds_.empty() || !result_) return;
  const PendingVideo pending = std::move(*pendingVideo_);
  pendingVideo_.reset();
  const auto failed = [this](const Status& status) {
    const QString message = QString::fromStdString(status.describe());
    playerStatus_->setText(message);
    emit walkCloudsExported(false, message);
  };
  std::vector<std::string> names;
  for (const MotionGraphClip& clip : result_->graph.clips())
    names.push_back(clip.name);
  auto animation = walkCloudAnimation(
      pending.walk, result_->graph, clouds_, names,
      parameters_.intValue(QString::fromLatin1(parameter_keys::kSmoothFrames)), true, pending.file);
  if (!animation) return failed(animation.status());
  auto frames = render::walkCloudRenderer(
      *animation, 90.0, std::shared_ptr<render::WalkPointColours>(cameraColoursOf(clouds_)));
  if (!frames) return failed(frames.status());
  const double fps =
      result_->graph.clips()[static_cast<std::size_t>(pending.walk.segments.front().clip)].fps;
  QString error;
  if (!walkVideo_.startVideoOf(std::move(*frames), QString::fromStdString(pending.file.string()),
                               fps, &error)) {
    playerStatus_->setText(error);
    emit walkCloudsExported(false, error);
    return;
  }
  playerStatus_->setText(
      tr("writing the walk's video (%1 frames)...").arg(pending.walk.frameCount()));
}

Status MotionGraphPanel::exportWalk(const std::filesystem::path& path) const {
  const Location here{.file = path.string()};
  const GraphWalk& walk = player_.walk();
  if (!result_ || walk.segments.empty() || walk.frameCount() < 2) {
    return Status(StatusCode::InvalidArgument,
                  "no walk played yet: play through the graph (Space) before exporting it", here);
  }
  std::vector<const SkeletonTrack*> tracks;
  for (const auto& track : result_->tracks)
    tracks.push_back(track.get());
  const int smoothFrames = parameters_.intValue(QString::fromLatin1(parameter_keys::kSmoothFrames));
  auto stitched = stitchGraphWalk(walk, result_->graph, tracks,
                                  StitchOptions{.smoothing = {.replacedFrames = smoothFrames}});
  if (!stitched) {
    Status failed = stitched.status();
    return failed.within(here);
  }
  if (path.extension() == ".csv") return exportTrackCsv(stitched->smoothed, path);
  const auto capture = session_.capture(walk.segments.front().clip);
  const double fps = capture ? capture->fps() : 30.0;
  return writeTrackBvh(path, stitched->smoothed, fps);
}

void MotionGraphPanel::chooseExport() {
  const QString file = QFileDialog::getSaveFileName(
      this, tr("Export motion graph or the played walk"), QStringLiteral("motion-graph.json"),
      tr("Motion graph JSON (*.json);;GraphML (*.graphml);;Graphviz DOT (*.dot);;"
         "NumPy arrays (*.npz);;"
         "Played walk, smoothed, as BVH (*.bvh);;Played walk, smoothed, as track CSV (*.csv);;"
         "Played walk as the person's clouds, a PLY per frame, and a report (*.ply);;"
         "Played walk as a video of the person's clouds (*.ogv *.mp4)"));
  if (file.isEmpty()) return;
  QString error;
  if (!exportTo(file, &error)) QMessageBox::warning(this, tr("Export failed"), error);
}

}  // namespace segue::app
