#include "transition/TransitionPreviewPanel.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QSignalBlocker>
#include <QSlider>
#include <QSplitter>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "capture/ReestimationController.h"
#include "runtime/OpenGlProbe.h"
#include "segue/render/CaptureScene.h"
#include "segue/render/Palette.h"
#include "segue/render/ScenePolyData.h"
#include "transition/PreviewExport.h"
#include "transition/PreviewJobs.h"
#include "transition/TransitionCurves.h"

namespace segue::app {
namespace {

constexpr int kSliderSteps = 1000;

constexpr std::array<TransitionMethod, 6> kMethods = {
    TransitionMethod::Policy, TransitionMethod::CrossFade,       TransitionMethod::Blend,
    TransitionMethod::Spline, TransitionMethod::Inertialization, TransitionMethod::Immediate};

// Keys 1-9 (top row or keypad) as a 0-based clip index, or -1.
int clipKey(const QKeyEvent& event) {
  if (event.modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) return -1;
  if (event.key() >= Qt::Key_1 && event.key() <= Qt::Key_9) return event.key() - Qt::Key_1;
  return -1;
}

bool isPanelKey(const QKeyEvent& event) {
  return clipKey(event) >= 0 ||
         (event.key() == Qt::Key_Space && (event.modifiers() & ~Qt::KeypadModifier) == 0);
}

QString describeDecision(const TransitionDecision& d, const ClipLibrary& clips,
                         const TransitionParameters& p) {
  const QString source =
      d.sourceClip >= 0 ? QString::fromStdString(clips.clip(d.sourceClip).name()) : QString();
  const QString target = QString::fromStdString(clips.clip(d.targetClip).name());
  QString text = QStringLiteral("%1 → %2 at %3 s (s = %4): <b>%5</b>")
                     .arg(source, target, QString::number(d.time, 'f', 2),
                          QString::number(d.normalizedTime, 'f', 2), toString(d.applied));
  if (d.method == TransitionMethod::Policy && d.applied != AppliedTransition::Start) {
    text += d.applied == AppliedTransition::CrossFade
                ? QStringLiteral(" (s > T = %1)").arg(p.threshold, 0, 'f', 2)
                : QStringLiteral(" (s ≤ T = %1)").arg(p.threshold, 0, 'f', 2);
  }
  text += QStringLiteral("<br>");  // two short lines rather than one cut off
  if (d.applied == AppliedTransition::CrossFade || d.applied == AppliedTransition::Blend)
    text += QStringLiteral("fade %1 s").arg(d.fadeLength, 0, 'f', 2);
  if (d.applied == AppliedTransition::Blend) {
    text += QStringLiteral(", weight %1 (cos %2)")
                .arg(d.targetWeight, 0, 'f', 2)
                .arg(d.similarity, 0, 'f', 2);
  }
  if (d.targetClipTime > 0.0)
    text += QStringLiteral("; target entered at %1 s").arg(d.targetClipTime, 0, 'f', 2);
  return text;
}

}  // namespace

TransitionPreviewPanel::TransitionPreviewPanel(SessionController& session,
                                               ReestimationController& reestimation,
                                               QWidget* parent)
    : QWidget(parent),
      session_(session),
      reestimation_(reestimation),
      jobs_(session, reestimation) {
  setFocusPolicy(Qt::StrongFocus);
  // Below this the curves and the character stop being readable.
  setMinimumWidth(430);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(2);
  layout->addLayout(buildChoices());
  layout->addLayout(buildTransport());
  caption_ = new QLabel(this);
  caption_->setObjectName(QStringLiteral("transitionCaption"));
  caption_->setTextFormat(Qt::RichText);
  caption_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  layout->addWidget(caption_);
  readout_ = new QLabel(this);
  readout_->setObjectName(QStringLiteral("transitionMetrics"));
  readout_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  readout_->setToolTip(
      tr("The engine's artifact metrics of the transition shown, over its window (shaded): "
         "bounce = largest change of a joint's velocity between frames; jerk = jerk energy; "
         "bone error = largest bone-length deviation; foot sliding while a foot should stay "
         "planted; natural = distance to the nearest captured pose (docs/transition-lab.md)"));
  layout->addWidget(readout_);

  layout->addWidget(buildView(), 1);
  connectControls();
  updateReadout();
}

// Source, target, method and clip frames.
QHBoxLayout* TransitionPreviewPanel::buildChoices() {
  auto* choices = new QHBoxLayout;
  sourceBox_ = new QComboBox(this);
  sourceBox_->setToolTip(tr("Source clip: plays from its start"));
  targetBox_ = new QComboBox(this);
  targetBox_->setToolTip(tr("Target clip: triggered at s (keys 1-9 trigger clip k)"));
  methodBox_ = new QComboBox(this);
  for (TransitionMethod method : kMethods)
    methodBox_->addItem(QString::fromLatin1(toString(method)), static_cast<int>(method));
  methodBox_->setToolTip(
      tr("policy: the paper's (cross-fade when s > T, else blend); or one method always"));
  thresholdBox_ = new QDoubleSpinBox(this);
  thresholdBox_->setObjectName(QStringLiteral("policyThreshold"));
  thresholdBox_->setRange(0.0, 1.0);
  thresholdBox_->setSingleStep(0.05);
  thresholdBox_->setDecimals(2);
  thresholdBox_->setValue(TransitionParameters{}.threshold);
  thresholdBox_->setPrefix(QStringLiteral("T "));
  thresholdBox_->setToolTip(tr("Threshold T of the policy: cross-fade when s > T"));
  framesBox_ = new QComboBox(this);
  framesBox_->addItem(tr("one rep."), static_cast<int>(ClipFrames::Repetition));
  framesBox_->addItem(tr("whole"), static_cast<int>(ClipFrames::Whole));
  framesBox_->setToolTip(
      tr("A clip is one repetition of its capture (the transition paper's gestures) or all of it"));
  // Long clip names must not widen the window: the boxes give way first.
  for (QComboBox* box : {sourceBox_, targetBox_, methodBox_, framesBox_}) {
    box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    box->setMinimumContentsLength(3);
  }
  choices->addWidget(sourceBox_, 2);
  choices->addWidget(new QLabel(QStringLiteral("→"), this));
  choices->addWidget(targetBox_, 2);
  choices->addWidget(methodBox_, 2);
  choices->addWidget(framesBox_, 1);

  return choices;
}

// Play, the trigger time, T and the export menu.
QHBoxLayout* TransitionPreviewPanel::buildTransport() {
  auto* transport = new QHBoxLayout;
  playButton_ = new QToolButton(this);
  playButton_->setText(tr("Play"));
  playButton_->setToolTip(tr("Play / pause (space)"));
  triggerSlider_ = new QSlider(Qt::Horizontal, this);
  triggerSlider_->setRange(0, kSliderSteps);
  triggerSlider_->setValue(kSliderSteps * 2 / 5);
  triggerSlider_->setPageStep(kSliderSteps / 20);
  triggerSlider_->setToolTip(tr("Trigger time: the source's normalised play time s"));
  triggerLabel_ = new QLabel(this);
  triggerLabel_->setMinimumWidth(60);
  exportButton_ = new QToolButton(this);
  exportButton_->setText(tr("Export"));
  exportButton_->setPopupMode(QToolButton::InstantPopup);
  auto* exportMenu = new QMenu(exportButton_);
  exportMenu->addAction(tr("PNG sequence..."), this,
                        [this] { chooseExport(ExportKind::PngSequence); });
  exportMenu->addAction(tr("Video (.mp4, .ogv)..."), this,
                        [this] { chooseExport(ExportKind::Video); });
  exportMenu->addAction(tr("BVH animation..."), this, [this] { chooseExport(ExportKind::Bvh); });
  exportMenu->addAction(tr("glTF animation (.glb)..."), this,
                        [this] { chooseExport(ExportKind::Gltf); });
  exportButton_->setMenu(exportMenu);
  transport->addWidget(playButton_);
  transport->addWidget(triggerSlider_, 1);
  transport->addWidget(triggerLabel_);
  cloudBox_ = new QCheckBox(tr("Cloud"), this);
  cloudBox_->setObjectName(QStringLiteral("previewCloudBox"));
  cloudBox_->setToolTip(
      tr("Show the captured person's cloud instead of the synthetic body: the frame the "
         "dominant clip plays, posed onto the pose shown, in the camera's colours where the "
         "capture has them registered (else by depth)"));
  connect(cloudBox_, &QCheckBox::toggled, this, [this](bool on) {
    if (on && clouds_.empty()) loadClouds();
    showAt(time_);
  });
  transport->addWidget(thresholdBox_);
  transport->addWidget(cloudBox_);
  transport->addWidget(exportButton_);

  return transport;
}

// The 3D view and the curves side by side: the panel usually lives in a wide, low dock.
QSplitter* TransitionPreviewPanel::buildView() {
  vtkWidget_ = makeLiveSceneWidget(this, *window_, *renderer_, QSize(130, 120));
  render::attachOverlay(*renderer_, *overlay_);
  scene_ = std::make_unique<render::CharacterScene>(renderer_, overlay_);
  scene_->setSkeletonColour(render::trackColour(TrackRole::Reestimated));
  cloud_ = render::makeCloudActor(3.0F);
  renderer_->AddActor(cloud_);
  auto* splitter = new QSplitter(Qt::Horizontal, this);
  splitter->setChildrenCollapsible(false);
  splitter->addWidget(vtkWidget_);
  auto* metrics = new QWidget(splitter);
  auto* metricsLayout = new QVBoxLayout(metrics);
  metricsLayout->setContentsMargins(0, 0, 0, 0);
  metricsLayout->setSpacing(2);
  curves_ = new TransitionCurves(metrics);
  metricsLayout->addWidget(curves_, 1);
  splitter->addWidget(metrics);
  splitter->setStretchFactor(0, 2);
  splitter->setStretchFactor(1, 3);

  return splitter;
}

void TransitionPreviewPanel::connectControls() {
  // Keys 1-9 and space belong to the panel wherever its focus is, except while typing T.
  for (QWidget* child :
       std::initializer_list<QWidget*>{sourceBox_, targetBox_, methodBox_, framesBox_,
                                       triggerSlider_, playButton_, exportButton_, vtkWidget_})
    child->installEventFilter(this);

  connect(sourceBox_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this] { rebuildFromControls(); });
  connect(targetBox_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this] { rebuildFromControls(); });
  connect(methodBox_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this] { rebuildFromControls(); });
  connect(thresholdBox_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double threshold) {
            rebuildFromControls();
            emit thresholdEdited(threshold);
          });
  connect(triggerSlider_, &QSlider::valueChanged, this, [this] { rebuildFromControls(); });
  connect(framesBox_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this] { scheduleLibrary(); });
  connect(playButton_, &QToolButton::clicked, this, [this] { togglePlay(); });
  connect(curves_, &TransitionCurves::seekRequested, this, [this](double t) { seek(t); });
  connect(this, &TransitionPreviewPanel::exportFinished, this,
          [this](bool, const QString& message) { caption_->setText(message.toHtmlEscaped()); });

  timer_.setInterval(16);
  connect(&timer_, &QTimer::timeout, this, &TransitionPreviewPanel::tick);
  connect(&export_, &PreviewExport::finished, this, &TransitionPreviewPanel::exportFinished);
  connect(&jobs_, &PreviewJobs::libraryReady, this, &TransitionPreviewPanel::adoptLibrary);
  connect(&jobs_, &PreviewJobs::previewReady, this,
          [this](std::shared_ptr<Result<PlayedPreview>> played, int target) {
            adoptPreview(std::move(*played), target);
          });
  connect(&jobs_, &PreviewJobs::sweepReady, this, [this] {
    curves_->setSweep(sweepTitle(), jobs_.sweepFractions(), sweepValues(), triggerFraction(),
                      threshold(), false);
  });
  connect(&session_, &SessionController::sessionChanged, this, [this] {
    forgetClips();  // nothing of the previous session's clips stays on show meanwhile
    scheduleLibrary();
  });
  connect(&reestimation_, &ReestimationController::updated, this,
          &TransitionPreviewPanel::scheduleLibrary);
}

TransitionPreviewPanel::~TransitionPreviewPanel() = default;

// --- the clips

void TransitionPreviewPanel::forgetClips() {
  // The pair chosen is taken up again by the new clips where it exists (a capture was added).
  if (sourceClip() >= 0) keptPair_ = {sourceClip(), targetClip()};
  jobs_.dropLibrary();
  cloudJob_.cancel();
  clouds_.clear();
  preview_.reset();
  requestedTriggers_.clear();
  shownTransition_ = -1;
  fillClipBoxes();  // empty without clips
  scene_->clear();
  curves_->setAnimation({}, {}, {}, {});
  updateReadout();
  window_->Render();
}

void TransitionPreviewPanel::scheduleLibrary() {
  jobs_.scheduleLibrary(static_cast<ClipFrames>(framesBox_->currentData().toInt()));
}

void TransitionPreviewPanel::adoptLibrary() {
  // The old preview played the old clips: nothing may index the new ones with it.
  preview_.reset();
  // The clouds are bound to the clips' tracks, which may have changed.
  cloudJob_.cancel();
  clouds_.clear();
  if (cloudBox_->isChecked()) loadClouds();
  requestedTriggers_.clear();
  shownTransition_ = -1;
  const int source = sourceClip() >= 0 ? sourceClip() : keptPair_.first;
  const int target = targetClip() >= 0 ? targetClip() : keptPair_.second;
  fillClipBoxes();
  const int count = library()->library ? library()->library->size() : 0;
  {
    const QSignalBlocker blockSource(sourceBox_);
    const QSignalBlocker blockTarget(targetBox_);
    sourceBox_->setCurrentIndex(source >= 0 && source < count ? source : 0);
    targetBox_->setCurrentIndex(target >= 0 && target < count ? target : std::min(1, count - 1));
  }
  framedPair_ = {-1, -1};
  entryPair_ = {-1, -1};
  if (pendingConnection_) {
    applyPendingConnection();
    return;
  }
  rebuildFromControls();
}

void TransitionPreviewPanel::fillClipBoxes() {
  const QSignalBlocker blockSource(sourceBox_);
  const QSignalBlocker blockTarget(targetBox_);
  sourceBox_->clear();
  targetBox_->clear();
  if (!library() || !library()->library) return;
  const ClipLibrary& clips = *library()->library;
  for (int c = 0; c < clips.size(); ++c) {
    const Clip& clip = clips.clip(c);
    // The number is the key that triggers the clip.
    const QString label =
        QStringLiteral("%1 · %2 (%3 s, %4)")
            .arg(c + 1)
            .arg(QString::fromStdString(clip.name()))
            .arg(clip.length(), 0, 'f', 1)
            .arg(QString::fromStdString(library()->trackOfClip[static_cast<std::size_t>(c)]));
    sourceBox_->addItem(label);
    targetBox_->addItem(label);
  }
}

void TransitionPreviewPanel::setClipFrames(ClipFrames frames) {
  const int index = framesBox_->findData(static_cast<int>(frames));
  if (index == framesBox_->currentIndex()) return;
  framesBox_->setCurrentIndex(index);  // schedules the new clips
}

// --- choices

int TransitionPreviewPanel::sourceClip() const {
  return sourceBox_->currentIndex();
}
int TransitionPreviewPanel::targetClip() const {
  return targetBox_->currentIndex();
}
double TransitionPreviewPanel::triggerFraction() const {
  return static_cast<double>(triggerSlider_->value()) / kSliderSteps;
}
double TransitionPreviewPanel::threshold() const {
  return thresholdBox_->value();
}
TransitionMethod TransitionPreviewPanel::method() const {
  return static_cast<TransitionMethod>(methodBox_->currentData().toInt());
}

void TransitionPreviewPanel::setClips(int sourceClip, int targetClip) {
  {
    const QSignalBlocker blockSource(sourceBox_);
    const QSignalBlocker blockTarget(targetBox_);
    sourceBox_->setCurrentIndex(sourceClip);
    targetBox_->setCurrentIndex(targetClip);
  }
  rebuildFromControls();
}

void TransitionPreviewPanel::setTriggerFraction(double s) {
  triggerSlider_->setValue(static_cast<int>(std::lround(std::clamp(s, 0.0, 1.0) * kSliderSteps)));
}

void TransitionPreviewPanel::setThreshold(double threshold) {
  if (thresholdBox_->value() == threshold) return;
  {
    const QSignalBlocker block(thresholdBox_);
    thresholdBox_->setValue(threshold);
  }
  rebuildFromControls();
}

void TransitionPreviewPanel::setMethod(TransitionMethod method) {
  methodBox_->setCurrentIndex(methodBox_->findData(static_cast<int>(method)));
}

void TransitionPreviewPanel::rebuildFromControls() {
  triggerLabel_->setText(QStringLiteral("s %1").arg(triggerFraction(), 0, 'f', 2));
  if (!library() || !library()->library || sourceClip() < 0 || targetClip() < 0) {
    updateReadout();
    return;
  }
  const ClipLibrary& clips = *library()->library;
  const double triggerTime = triggerFraction() * clips.clip(sourceClip()).length();
  triggerLabel_->setText(
      QStringLiteral("s %1 · %2 s").arg(triggerFraction(), 0, 'f', 2).arg(triggerTime, 0, 'f', 2));
  // A motion-graph edge's entry frame holds while only the method, T or s change.
  if (entryPair_ != std::pair<int, int>{sourceClip(), targetClip()}) entryClipTime_ = 0.0;
  rebuild({{triggerTime, clips.clip(targetClip()).name(), entryClipTime_}});
  scheduleSweep();
}

void TransitionPreviewPanel::rebuild(std::vector<TriggerEvent> triggers) {
  if (!library() || !library()->library) return;
  PreviewRequest request;
  request.sourceClip = sourceClip();
  request.triggers = std::move(triggers);
  request.method = method();
  request.transition.threshold = threshold();
  requestedTriggers_ = request.triggers;
  jobs_.requestPreview(std::move(request), targetClip());
}

void TransitionPreviewPanel::adoptPreview(Result<PlayedPreview> played, int targetClip) {
  if (!played) {
    preview_.reset();
    caption_->setText(QString::fromStdString(played.status().describe()).toHtmlEscaped());
    scene_->clear();
    curves_->setAnimation({}, {}, {}, {});
    window_->Render();
    return;
  }
  preview_ = std::move(played).value();
  scratch_ = preview_->animator->makeScratch();
  shownPose_.assign(static_cast<std::size_t>(preview_->animator->rig().jointCount()),
                    Eigen::Vector3f::Zero());
  const std::pair<int, int> pair{preview_->request.sourceClip, targetClip};
  if (pair != framedPair_) {
    // The camera frames the whole animation once per pair, so it stays put while playing.
    framedPair_ = pair;
    Eigen::Vector3f low;
    Eigen::Vector3f high;
    render::animationBounds(preview_->result.positions, 0.15F, low, high);
    scene_->frame(low, high);
    // Start just before the first trigger, to see the transition.
    if (!preview_->request.triggers.empty())
      time_ = std::max(0.0, preview_->request.triggers.front().time - 0.2);
  }
  updateCurves();
  showAt(std::clamp(time_, 0.0, preview_->duration()));
  emit previewChanged();
}

void TransitionPreviewPanel::triggerNow(int clip) {
  if (!preview_ || !library() || !library()->library || clip < 0 ||
      clip >= library()->library->size())
    return;
  // Triggers from before now are kept; a later one is overtaken by this one.
  std::vector<TriggerEvent> triggers;
  for (const TriggerEvent& event : requestedTriggers_) {
    if (event.time < time_) triggers.push_back(event);
  }
  triggers.push_back({time_, library()->library->clip(clip).name()});
  {
    const QSignalBlocker block(targetBox_);
    targetBox_->setCurrentIndex(clip);
  }
  framedPair_.second = clip;  // keep the camera where it is
  rebuild(std::move(triggers));
  scheduleSweep();
}

void TransitionPreviewPanel::previewConnection(int sourceCapture, qint64 sourceFrame,
                                               int targetCapture, qint64 targetFrame) {
  pendingConnection_ = Connection{sourceCapture, sourceFrame, targetCapture, targetFrame};
  if (library() && library()->frames == ClipFrames::Whole && !jobs_.libraryPending()) {
    applyPendingConnection();
    return;
  }
  if (framesBox_->currentData().toInt() != static_cast<int>(ClipFrames::Whole)) {
    setClipFrames(ClipFrames::Whole);
  } else if (!jobs_.libraryPending()) {
    scheduleLibrary();
  }
}

void TransitionPreviewPanel::applyPendingConnection() {
  const Connection connection = *pendingConnection_;
  pendingConnection_.reset();
  const auto source = library()->clipOfCapture(connection.sourceCapture);
  const auto target = library()->clipOfCapture(connection.targetCapture);
  if (!source || !target) {
    caption_->setText(tr("The edge's captures %1 and %2 have no clips")
                          .arg(connection.sourceCapture)
                          .arg(connection.targetCapture));
    return;
  }
  const ClipLibrary& clips = *library()->library;
  auto clipTime = [&](int clip, qint64 frame) {
    const Clip& c = clips.clip(clip);
    const auto first = library()->firstFrame[static_cast<std::size_t>(clip)];
    return std::clamp(static_cast<double>(frame - first) / c.fps(), 0.0, c.length());
  };
  const double triggerTime = clipTime(*source, connection.sourceFrame);
  const double entry = clipTime(*target, connection.targetFrame);
  {
    const QSignalBlocker blockSource(sourceBox_);
    const QSignalBlocker blockTarget(targetBox_);
    const QSignalBlocker blockSlider(triggerSlider_);
    sourceBox_->setCurrentIndex(*source);
    targetBox_->setCurrentIndex(*target);
    triggerSlider_->setValue(
        static_cast<int>(std::lround(triggerTime / clips.clip(*source).length() * kSliderSteps)));
  }
  triggerLabel_->setText(
      QStringLiteral("s %1 · %2 s").arg(triggerFraction(), 0, 'f', 2).arg(triggerTime, 0, 'f', 2));
  framedPair_ = {-1, -1};
  entryPair_ = {*source, *target};
  entryClipTime_ = entry;
  rebuild({{triggerTime, clips.clip(*target).name(), entry}});
  scheduleSweep();
}

// --- playback

void TransitionPreviewPanel::setPlaying(bool playing) {
  if (playing == this->playing()) return;
  if (playing) {
    if (preview_ && time_ >= preview_->duration()) time_ = 0.0;
    clockStart_ = time_;
    clock_.start();
    timer_.start();
  } else {
    timer_.stop();
  }
  playButton_->setText(playing ? tr("Pause") : tr("Play"));
}

void TransitionPreviewPanel::seek(double time) {
  if (!preview_) return;
  showAt(std::clamp(time, 0.0, preview_->duration()));
  clockStart_ = time_;
  clock_.restart();
}

void TransitionPreviewPanel::tick() {
  if (!preview_) return;
  double t = clockStart_ + static_cast<double>(clock_.elapsed()) / 1000.0;
  if (t > preview_->duration()) {
    // Loop: the preview starts again with the same triggers.
    t = 0.0;
    clockStart_ = 0.0;
    clock_.restart();
  }
  showAt(t);
}

void TransitionPreviewPanel::showAt(double time) {
  time_ = time;
  if (!preview_) return;
  preview_->animator->samplePositions(time, shownPose_, scratch_);
  scene_->setPose(shownPose_, preview_->animator->rig().jointSet());
  showCloud(time);
  window_->Render();
  vtkWidget_->update();
  curves_->setPlayhead(time);
  int shown = preview_->result.transitions.empty() ? -1 : 0;
  for (std::size_t k = 0; k < preview_->result.transitions.size(); ++k) {
    if (preview_->result.transitions[k].decision.time <= time) shown = static_cast<int>(k);
  }
  if (shown != shownTransition_) {
    shownTransition_ = shown;
    updateReadout();
  }
}

void TransitionPreviewPanel::updateCurves() {
  const PreviewCurves& c = preview_->curves;
  std::vector<TransitionCurves::Lane> lanes{
      {tr("speed jump"), QStringLiteral("m/s"), QColor(255, 170, 80), c.speedJump},
      {tr("jerk²"), QStringLiteral("m²/s⁶"), QColor(120, 200, 255), c.squaredJerk},
      {tr("bone error"), QStringLiteral("m"), QColor(140, 220, 120), c.boneError}};
  std::vector<TransitionCurves::Window> windows;
  std::vector<double> triggers;
  for (const ScriptTransition& t : preview_->result.transitions) {
    windows.push_back({t.metrics.windowStart, t.metrics.windowEnd});
    triggers.push_back(t.decision.time);
  }
  curves_->setAnimation(preview_->result.times, std::move(lanes), std::move(windows),
                        std::move(triggers));
  shownTransition_ = -2;  // the readout is refreshed by showAt
}

QString TransitionPreviewPanel::metricsText() const {
  if (!preview_ || shownTransition_ < 0) return {};
  const ArtifactMetrics& m =
      preview_->result.transitions[static_cast<std::size_t>(shownTransition_)].metrics;
  return tr("bounce %1 m/s · jerk %2 m²/s⁵ · bone error %3 m\n"
            "foot sliding %4 m · natural %5 m (max %6)")
      .arg(shortNumber(m.bounce), shortNumber(m.jerkEnergy), shortNumber(m.boneLengthError),
           shortNumber(m.footSliding), shortNumber(m.naturalnessMean),
           shortNumber(m.naturalnessMax));
}

void TransitionPreviewPanel::updateReadout() {
  if (!library()) {
    caption_->setText(tr("Waiting for the session's clips..."));
    readout_->clear();
    return;
  }
  if (!library()->library) {
    caption_->setText(QString::fromStdString(library()->status.describe()).toHtmlEscaped());
    readout_->clear();
    return;
  }
  if (!preview_ || shownTransition_ < 0) {
    readout_->clear();
    return;
  }
  const ScriptTransition& t =
      preview_->result.transitions[static_cast<std::size_t>(shownTransition_)];
  caption_->setText(
      describeDecision(t.decision, *library()->library, preview_->request.transition));
  readout_->setText(metricsText());
}

// --- the sweep of the metric over trigger times

void TransitionPreviewPanel::scheduleSweep() {
  if (!library() || !library()->library || sourceClip() < 0 || targetClip() < 0) return;
  if (jobs_.requestSweep({sourceClip(), targetClip(), method(), threshold()})) {
    curves_->setSweep(sweepTitle(), {}, {}, triggerFraction(), threshold(), true);
  } else {
    curves_->setSweep(sweepTitle(), jobs_.sweepFractions(), sweepValues(), triggerFraction(),
                      threshold(), jobs_.sweepJob().running());
  }
}

QString TransitionPreviewPanel::sweepTitle() const {
  return tr("bounce vs s");
}

std::vector<double> TransitionPreviewPanel::sweepValues() const {
  std::vector<double> values;
  for (const ArtifactMetrics& m : jobs_.sweep())
    values.push_back(m.bounce);
  return values;
}

bool TransitionPreviewPanel::settled() const {
  return jobs_.settled() && !exporting() && !cloudJob_.running();
}

void TransitionPreviewPanel::setShowCloud(bool show) {
  cloudBox_->setChecked(show);
}

void TransitionPreviewPanel::loadClouds() {
  const PreviewLibrary* clips = library();
  if (clips == nullptr || !clips->library) return;
  std::vector<std::shared_ptr<const Capture>> captures;
  for (int k = 0; k < session_.captureCount(); ++k) {
    auto capture = session_.capture(k);
    if (!capture) return;
    captures.push_back(std::move(capture));
  }
  // Each capture's clouds are bound to the track its clip plays.
  std::vector<std::shared_ptr<const SkeletonTrack>> tracks(captures.size());
  for (std::size_t c = 0; c < clips->captureOfClip.size() && c < clips->trackPtrOfClip.size();
       ++c) {
    const auto capture = static_cast<std::size_t>(clips->captureOfClip[c]);
    if (capture < tracks.size()) tracks[capture] = clips->trackPtrOfClip[c];
  }
  caption_->setText(tr("loading the person's clouds..."));
  cloudJob_.start([this, captures = std::move(captures), tracks = std::move(tracks)](
                      const ProgressReporter& progress) -> std::function<void()> {
    auto loaded = std::make_shared<PlayerClouds>(loadPlayerClouds(captures, tracks, {}, progress));
    return [this, loaded] {
      if (!loaded->status) {
        caption_->setText(tr("no person clouds: %1")
                              .arg(QString::fromStdString(loaded->status.describe()))
                              .toHtmlEscaped());
        return;
      }
      clouds_ = loaded->clips;
      cameraColours_ = cameraColoursOf(clouds_);
      updateReadout();
      showAt(time_);
    };
  });
}

void TransitionPreviewPanel::showCloud(double time) {
  cloudPoints_.clear();
  const PreviewLibrary* clips = library();
  std::optional<LayerState> layer;
  if (cloudBox_->isChecked() && preview_ && clips != nullptr) {
    layer = preview_->animator->dominantLayer(time);
  }
  const PlayerCloudClip* source = nullptr;
  int sourceCapture = -1;
  std::int64_t frame = -1;
  if (layer && layer->clip >= 0 && layer->clip < static_cast<int>(clips->captureOfClip.size())) {
    const auto clip = static_cast<std::size_t>(layer->clip);
    const auto capture = static_cast<std::size_t>(clips->captureOfClip[clip]);
    const double fps = clips->library->clip(layer->clip).fps();
    frame = clips->firstFrame[clip] + std::llround(layer->clipTime * fps);
    if (capture < clouds_.size()) {
      source = &clouds_[capture];
      sourceCapture = static_cast<int>(capture);
    }
  }
  // Only posed: a cloud left where its clip was captured would stand apart from the figure.
  if (source != nullptr &&
      shownPose_.size() == static_cast<std::size_t>(source->poseTrack->jointCount())) {
    frameCloud(*source, frame, shownPose_, cloudPoints_);
  }
  const bool shown = !cloudPoints_.empty();
  cloudInCameraColour_ = false;
  if (shown) {
    // The camera's colours where the capture has them registered, else depth.
    std::vector<render::Rgb> colours;
    if (cameraColours_)
      colours = frameCameraColours(clouds_, sourceCapture, frame, *cameraColours_);
    cloudInCameraColour_ = !colours.empty() && colours.size() == cloudPoints_.size();
    if (!cloudInCameraColour_)
      colours = render::colourByDepth(cloudPoints_, render::depthRange(cloudPoints_));
    vtkPolyDataMapper::SafeDownCast(cloud_->GetMapper())
        ->SetInputData(render::makeCloudPolyData(cloudPoints_, colours));
  }
  cloud_->SetVisibility(shown);
  // The cloud is the person: the synthetic body would hide it.
  scene_->setBodyVisible(!shown);
}

// --- keyboard

bool TransitionPreviewPanel::handleKey(QEvent* event) {
  if (event->type() != QEvent::ShortcutOverride && event->type() != QEvent::KeyPress) return false;
  auto* key = static_cast<QKeyEvent*>(event);
  if (!isPanelKey(*key)) return false;
  // Taken before the window's shortcuts (space also plays the timeline) see it.
  event->accept();
  if (event->type() == QEvent::KeyPress) {
    if (key->key() == Qt::Key_Space) {
      togglePlay();
    } else {
      triggerNow(clipKey(*key));
    }
  }
  return true;
}

bool TransitionPreviewPanel::event(QEvent* event) {
  if (handleKey(event)) return true;
  return QWidget::event(event);
}

bool TransitionPreviewPanel::eventFilter(QObject* watched, QEvent* event) {
  if (handleKey(event)) return true;
  return QWidget::eventFilter(watched, event);
}

// --- export

bool TransitionPreviewPanel::exportPngSequence(const QString& folder, int width, int height,
                                               QString* error) {
  return export_.startPngSequence(preview(), folder, width, height, error);
}

bool TransitionPreviewPanel::exportVideo(const QString& file, int width, int height,
                                         QString* error) {
  return export_.startVideo(preview(), file, width, height, error);
}

bool TransitionPreviewPanel::exportBvh(const QString& file, QString* error) const {
  return PreviewExport::writeBvh(preview(), file, error);
}

bool TransitionPreviewPanel::exportGltf(const QString& file, QString* error) const {
  return PreviewExport::writeGltf(preview(), file, error);
}

void TransitionPreviewPanel::chooseExport(ExportKind kind) {
  QString error;
  bool started = false;
  const QSize size = vtkWidget_->size() / 2 * 2;  // even sizes, as video codecs need
  if (kind == ExportKind::PngSequence) {
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Export PNG sequence into"));
    if (folder.isEmpty()) return;
    started =
        exportPngSequence(folder, std::max(16, size.width()), std::max(16, size.height()), &error);
  } else if (kind == ExportKind::Video) {
    const QString file =
        QFileDialog::getSaveFileName(this, tr("Export video"), QStringLiteral("transition.mp4"),
                                     tr("H.264 video (*.mp4);;Ogg Theora video (*.ogv)"));
    if (file.isEmpty()) return;
    started = exportVideo(file, std::max(16, size.width()), std::max(16, size.height()), &error);
  } else if (kind == ExportKind::Gltf) {
    const QString file = QFileDialog::getSaveFileName(
        this, tr("Export glTF"), QStringLiteral("transition.glb"), tr("glTF 2.0 binary (*.glb)"));
    if (file.isEmpty()) return;
    if (exportGltf(file, &error)) {
      caption_->setText(tr("glTF written to %1").arg(file.toHtmlEscaped()));
      return;
    }
  } else {
    const QString file = QFileDialog::getSaveFileName(this, tr("Export BVH"), QString(),
                                                      tr("BVH animation (*.bvh)"));
    if (file.isEmpty()) return;
    if (exportBvh(file, &error)) {
      caption_->setText(tr("BVH written to %1").arg(file.toHtmlEscaped()));
      return;
    }
  }
  if (!started && !error.isEmpty()) QMessageBox::warning(this, tr("Export failed"), error);
}

}  // namespace segue::app
