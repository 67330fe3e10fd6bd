#include "response/ResponsePanel.h"

#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QKeyEvent>
#include <QLabel>
#include <QListWidget>
#include <QSplitter>
#include <QTableWidget>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderer.h>

#include "capture/ReestimationController.h"
#include "response/ResponseStrip.h"
#include "runtime/OpenGlProbe.h"
#include "segue/capture/DepthFrame.h"
#include "segue/render/CaptureScene.h"
#include "segue/render/Palette.h"
#include "segue/render/ScenePolyData.h"
#include "session/RecordDialog.h"

namespace segue::app {

namespace {

constexpr int kFrameIntervalMs = 33;
constexpr float kCloudReachMetres = 0.25F;  // beyond the skeleton's box: hands, hair, clothes
constexpr int kLiveEntry = -1;              // the person box's data for the live source
constexpr float kLiveRoomMetres = 0.8F;     // room around a live person's first pose, framed

// Every `step`-th pose of a track, for framing the camera on where the person goes.
std::vector<Eigen::Vector3f> sampledPositions(const SkeletonTrack& track, std::int64_t step) {
  std::vector<Eigen::Vector3f> out;
  for (std::int64_t f = 0; f < track.frameCount(); f += step) {
    if (!track.hasSkeleton(f)) continue;
    const auto positions = track.positions(f);
    out.insert(out.end(), positions.begin(), positions.end());
  }
  return out;
}

QString describeDecision(const TransitionDecision& decision, const ClipLibrary& clips) {
  const QString target = QString::fromStdString(clips.clip(decision.targetClip).name());
  switch (decision.applied) {
    case AppliedTransition::Start:
      return QObject::tr("starts %1").arg(target);
    case AppliedTransition::CrossFade:
      return QObject::tr("cross-fade to %1 (s %2, fade %3 s)")
          .arg(target)
          .arg(decision.normalizedTime, 0, 'f', 2)
          .arg(decision.fadeLength, 0, 'f', 2);
    case AppliedTransition::Blend:
      return QObject::tr("blend into %1 (s %2, weight %3, fade %4 s)")
          .arg(target)
          .arg(decision.normalizedTime, 0, 'f', 2)
          .arg(decision.targetWeight, 0, 'f', 2)
          .arg(decision.fadeLength, 0, 'f', 2);
    default:
      return QObject::tr("%1 to %2").arg(QString::fromLatin1(toString(decision.applied)), target);
  }
}

}  // namespace

ResponsePanel::ResponsePanel(SessionController& session, ReestimationController& reestimation,
                             QWidget* parent)
    : QWidget(parent),
      session_(session),
      reestimation_(reestimation),
      jobs_(session, reestimation) {
  setFocusPolicy(Qt::StrongFocus);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(2);
  layout->addWidget(buildControls());
  layout->addWidget(buildExampleControls());
  status_ = new QLabel(this);
  status_->setObjectName(QStringLiteral("responseStatus"));
  status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  layout->addWidget(status_);
  auto* splitter = new QSplitter(Qt::Vertical, this);
  splitter->setChildrenCollapsible(false);
  splitter->addWidget(buildViews());
  strip_ = new ResponseStrip(splitter);
  strip_->setObjectName(QStringLiteral("responseStrip"));
  splitter->addWidget(strip_);
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 1);
  splitter->setSizes({200, 150});  // the strip must stay readable in a low dock
  layout->addWidget(splitter, 1);

  timer_.setInterval(kFrameIntervalMs);
  connect(&timer_, &QTimer::timeout, this, &ResponsePanel::tick);
  connect(&jobs_, &PreviewJobs::libraryReady, this, &ResponsePanel::adoptLibrary);
  connect(&session_, &SessionController::sessionChanged, this, [this] {
    marked_.clear();
    fillPeople();
    jobs_.scheduleLibrary(ClipFrames::Repetition);
  });
  connect(&reestimation_, &ReestimationController::updated, this,
          [this] { jobs_.scheduleLibrary(ClipFrames::Repetition); });
  connect(&feed_, &LivePersonFeed::failed, this, [this](const QString& message) {
    drainLive();  // what came before the failure still counts
    setPlaying(false);
    setStatus(tr("Live person stopped: %1").arg(message));
  });
  for (QWidget* child : std::initializer_list<QWidget*>{personBox_, playButton_, mapping_, log_,
                                                        personWidget_, characterWidget_})
    child->installEventFilter(this);
  setStatus(
      tr("Open a vocabulary (segue recognize --build) or learn one from the session's "
         "markers, then play a capture as the person."));
}

ResponsePanel::~ResponsePanel() = default;

QWidget* ResponsePanel::buildControls() {
  // Two short rows (the person and the transport; the vocabulary) keep the panel narrow enough
  // to share the bottom of a laptop's screen.
  auto* row = new QWidget(this);
  auto* rows = new QVBoxLayout(row);
  rows->setContentsMargins(0, 0, 0, 0);
  rows->setSpacing(2);
  auto* layout = new QHBoxLayout;
  auto* vocabularyRow = new QHBoxLayout;
  rows->addLayout(layout);
  rows->addLayout(vocabularyRow);
  layout->addWidget(new QLabel(tr("Person:"), row));
  personBox_ = new QComboBox(row);
  personBox_->setObjectName(QStringLiteral("responsePerson"));
  personBox_->setToolTip(tr("The capture played as the person the character answers"));
  // Long capture names must not widen the window: the box gives way (the name is its tooltip).
  personBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  personBox_->setMinimumContentsLength(8);
  layout->addWidget(personBox_, 1);
  auto* device = new QToolButton(row);
  device->setObjectName(QStringLiteral("responseDevice"));
  device->setText(tr("Device..."));
  device->setToolTip(
      tr("A live depth camera plays the person: its skeleton, or one fitted to its depth as "
         "each frame arrives"));
  layout->addWidget(device);
  connect(device, &QToolButton::clicked, this, &ResponsePanel::chooseLiveSource);
  vocabularyRow->addWidget(new QLabel(tr("Vocabulary:"), row));
  auto* open = new QToolButton(row);
  open->setText(tr("Open..."));
  open->setToolTip(tr("A gesture vocabulary written by `segue recognize --build`"));
  vocabularyRow->addWidget(open);
  auto* learn = new QToolButton(row);
  learn->setText(tr("Learn from session"));
  learn->setToolTip(tr("Gestures from the markers of every other capture of the session"));
  vocabularyRow->addWidget(learn);
  saveVocabulary_ = new QToolButton(row);
  saveVocabulary_->setText(tr("Save..."));
  saveVocabulary_->setToolTip(
      tr("Write the vocabulary in use, for `segue recognize --vocabulary`"));
  vocabularyRow->addWidget(saveVocabulary_);
  vocabularyRow->addStretch(1);
  playButton_ = new QToolButton(row);
  playButton_->setObjectName(QStringLiteral("responsePlay"));
  playButton_->setText(tr("Play"));
  playButton_->setToolTip(tr("Play the person in real time (space); the character answers"));
  layout->addWidget(playButton_);
  auto* restartButton = new QToolButton(row);
  restartButton->setText(tr("Restart"));
  layout->addWidget(restartButton);
  cloudButton_ = new QToolButton(row);
  cloudButton_->setObjectName(QStringLiteral("responseCloud"));
  cloudButton_->setText(tr("Cloud"));
  cloudButton_->setCheckable(true);
  cloudButton_->setChecked(true);
  cloudButton_->setToolTip(
      tr("The person's depth points around their skeleton, coloured by "
         "depth (captures with depth)"));
  layout->addWidget(cloudButton_);
  connect(cloudButton_, &QToolButton::toggled, this, &ResponsePanel::setCloudShown);

  connect(personBox_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int) { rebuildSession(); });
  connect(open, &QToolButton::clicked, this, [this] {
    const QString file = QFileDialog::getOpenFileName(this, tr("Open gesture vocabulary"), {},
                                                      tr("Gesture vocabularies (*.json)"));
    QString error;
    if (!file.isEmpty() && !loadVocabulary(file, &error)) setStatus(error);
  });
  connect(learn, &QToolButton::clicked, this, [this] {
    QString error;
    if (!buildVocabularyFromSession(&error)) setStatus(error);
  });
  connect(playButton_, &QToolButton::clicked, this, &ResponsePanel::togglePlay);
  connect(restartButton, &QToolButton::clicked, this, &ResponsePanel::restart);
  return row;
}

// Examples by hand: a gesture name and the main view's frame (where the timeline stands) as its
// action point; the vocabulary learnt from them can be saved for `segue recognize`.
QWidget* ResponsePanel::buildExampleControls() {
  auto* row = new QWidget(this);
  auto* layout = new QHBoxLayout(row);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(new QLabel(tr("Gesture:"), row));
  gestureName_ = new QComboBox(row);
  gestureName_->setObjectName(QStringLiteral("responseGestureName"));
  gestureName_->setEditable(true);
  gestureName_->setInsertPolicy(QComboBox::InsertAtBottom);
  gestureName_->setToolTip(tr("Name of the gesture whose action point 'Add example' marks"));
  gestureName_->setMinimumWidth(90);
  layout->addWidget(gestureName_, 1);
  auto* add = new QToolButton(row);
  add->setText(tr("Add example at frame"));
  add->setToolTip(
      tr("The main view's capture and frame (move there with the timeline) is an action point of "
         "the gesture; 'Learn from session' uses it"));
  layout->addWidget(add);
  QToolButton* save = saveVocabulary_;
  connect(add, &QToolButton::clicked, this, [this] {
    QString error;
    if (!addExample(gestureName_->currentText(), &error)) setStatus(error);
  });
  connect(save, &QToolButton::clicked, this, [this] {
    const QString file = QFileDialog::getSaveFileName(this, tr("Save gesture vocabulary"), {},
                                                      tr("Gesture vocabularies (*.json)"));
    QString error;
    if (file.isEmpty()) return;
    if (saveVocabulary(file, &error)) {
      setStatus(tr("Saved %1").arg(file));
    } else {
      setStatus(error);
    }
  });
  return row;
}

bool ResponsePanel::addExample(const QString& gesture, QString* error) {
  const QString name = gesture.trimmed();
  const FrameRef at = session_.primary();
  QString problem;
  if (name.isEmpty()) {
    problem = tr("Type the gesture's name first");
  } else if (at.capture < 0) {
    problem = tr("No capture in the main view to mark an action in");
  } else if (at.capture == person()) {
    problem =
        tr("The person's own capture is left out of the vocabulary: mark examples in "
           "another capture");
  }
  if (!problem.isEmpty()) {
    if (error != nullptr) *error = problem;
    return false;
  }
  marked_.push_back({at.capture, at.frame, name.toStdString()});
  if (gestureName_->findText(name) < 0) gestureName_->addItem(name);
  const auto count = std::count_if(marked_.begin(), marked_.end(), [&](const auto& action) {
    return action.gesture == name.toStdString();
  });
  setStatus(tr("%1: example %2 at %3, frame %4 (%5 marked in all); 'Learn from session' uses them")
                .arg(name)
                .arg(count)
                .arg(session_.captureName(at.capture))
                .arg(at.frame)
                .arg(marked_.size()));
  return true;
}

bool ResponsePanel::saveVocabulary(const QString& file, QString* error) const {
  if (!vocabulary_) {
    if (error != nullptr) *error = tr("No vocabulary to save: open or learn one first");
    return false;
  }
  if (Status written = vocabulary_->write(file.toStdString()); !written) {
    if (error != nullptr) *error = QString::fromStdString(written.describe());
    return false;
  }
  return true;
}

QWidget* ResponsePanel::buildViews() {
  auto* splitter = new QSplitter(Qt::Horizontal, this);
  splitter->setChildrenCollapsible(false);
  personWidget_ = makeLiveSceneWidget(splitter, *personWindow_, *personRenderer_, QSize(110, 80));
  personScene_ = std::make_unique<render::CharacterScene>(personRenderer_);
  personScene_->setBodyVisible(false);
  personScene_->setSkeletonColour(render::trackColour(TrackRole::Sensor));
  personCloud_ = render::makeCloudActor(2.0F);
  personRenderer_->AddActor(personCloud_);
  characterWidget_ =
      makeLiveSceneWidget(splitter, *characterWindow_, *characterRenderer_, QSize(110, 80));
  render::attachOverlay(*characterRenderer_, *characterOverlay_);
  character_ = std::make_unique<render::CharacterScene>(characterRenderer_, characterOverlay_);
  character_->setSkeletonColour(render::trackColour(TrackRole::Reestimated));
  splitter->addWidget(personWidget_);
  splitter->addWidget(characterWidget_);

  auto* side = new QWidget(splitter);
  auto* sideLayout = new QVBoxLayout(side);
  sideLayout->setContentsMargins(0, 0, 0, 0);
  sideLayout->setSpacing(2);
  mapping_ = new QTableWidget(0, 2, side);
  mapping_->setObjectName(QStringLiteral("responseMapping"));
  mapping_->setHorizontalHeaderLabels({tr("gesture"), tr("starts clip")});
  mapping_->horizontalHeader()->setStretchLastSection(true);
  mapping_->verticalHeader()->hide();
  mapping_->setToolTip(tr("The clip each recognised gesture starts"));
  mapping_->setMinimumHeight(40);
  sideLayout->addWidget(mapping_, 1);
  log_ = new QListWidget(side);
  log_->setObjectName(QStringLiteral("responseLog"));
  log_->setToolTip(tr("What each recognised gesture (or key) started"));
  log_->setMinimumHeight(40);
  sideLayout->addWidget(log_, 1);
  splitter->addWidget(side);
  splitter->setStretchFactor(0, 2);
  splitter->setStretchFactor(1, 2);
  splitter->setStretchFactor(2, 3);
  return splitter;
}

void ResponsePanel::fillPeople() {
  const QSignalBlocker block(personBox_);
  const int previous = personBox_->currentIndex();
  personBox_->clear();
  for (int k = 0; k < session_.captureCount(); ++k)
    personBox_->addItem(session_.captureName(k), k);
  if (!liveSource_.isEmpty()) personBox_->addItem(tr("live: %1").arg(liveSource_), kLiveEntry);
  personBox_->setCurrentIndex(previous >= 0 && previous < personBox_->count() ? previous : 0);
  rebuildSession();
}

void ResponsePanel::chooseLiveSource() {
  bool chosen = false;
  const QStringList offered = RecordDialog::offeredSources();
  const QString text =
      QInputDialog::getItem(this, tr("Live person"),
                            tr("Device (segue plugins --devices lists them; a URI can be typed):"),
                            offered, 0, true, &chosen);
  if (chosen && !text.trimmed().isEmpty()) setLiveSource(RecordDialog::sourceOf(text));
}

void ResponsePanel::setLiveSource(const QString& source) {
  liveSource_ = source.trimmed();
  const QSignalBlocker block(personBox_);
  const int existing = personBox_->findData(kLiveEntry);
  if (existing >= 0) personBox_->removeItem(existing);
  personBox_->addItem(tr("live: %1").arg(liveSource_), kLiveEntry);
  personBox_->setItemData(personBox_->count() - 1, liveSource_, Qt::ToolTipRole);
  personBox_->setCurrentIndex(personBox_->count() - 1);
  rebuildSession();
}

bool ResponsePanel::liveSelected() const {
  return personBox_->currentIndex() >= 0 && personBox_->currentData().toInt() == kLiveEntry;
}

void ResponsePanel::setPerson(int capture) {
  const int index = personBox_->findData(capture);
  if (index >= 0) personBox_->setCurrentIndex(index);
}

int ResponsePanel::person() const {
  return personBox_->currentIndex() < 0 ? -1 : std::max(-1, personBox_->currentData().toInt());
}

bool ResponsePanel::loadVocabulary(const QString& file, QString* error) {
  Result<GestureVocabulary> read = GestureVocabulary::read(file.toStdString());
  if (!read) {
    if (error != nullptr) *error = QString::fromStdString(read.status().describe());
    return false;
  }
  adoptVocabulary(std::make_shared<const GestureVocabulary>(std::move(*read)), file);
  return true;
}

bool ResponsePanel::buildVocabularyFromSession(QString* error) {
  std::vector<std::shared_ptr<const Capture>> captures;
  for (int k = 0; k < session_.captureCount(); ++k)
    captures.push_back(session_.capture(k));
  // A live person is seen through a fitted skeleton (unless the device tracks one): examples
  // from fitted tracks where captures have them.
  auto built = ResponseSession::vocabularyFromCaptures(
      captures, person(), marked_, liveSelected() ? TrackRole::Fitted : TrackRole::Sensor);
  if (!built) {
    if (error != nullptr) *error = QString::fromStdString(built.status().describe());
    return false;
  }
  adoptVocabulary(std::move(*built),
                  marked_.empty()
                      ? tr("the session's markers")
                      : tr("the session's markers and %1 marked actions").arg(marked_.size()));
  return true;
}

void ResponsePanel::adoptVocabulary(std::shared_ptr<const GestureVocabulary> vocabulary,
                                    const QString& from) {
  vocabulary_ = std::move(vocabulary);
  vocabularySource_ = from;
  clipOfGesture_.assign(vocabulary_->gestures().size(), -1);
  fillMapping();
  rebuildSession();
}

void ResponsePanel::adoptLibrary() {
  fillMapping();
  rebuildSession();
}

// One row per gesture: a clip whose name is the gesture's, else the gestures in turn over the
// clips; the user may change any.
void ResponsePanel::fillMapping() {
  const QSignalBlocker block(mapping_);
  const PreviewLibrary* clips = library();
  const int gestures = vocabulary_ ? static_cast<int>(vocabulary_->gestures().size()) : 0;
  mapping_->setRowCount(gestures);
  if (!clips || !clips->library || gestures == 0) return;
  const ClipLibrary& library = *clips->library;
  for (int g = 0; g < gestures; ++g) {
    const std::string& name = vocabulary_->gestures()[static_cast<std::size_t>(g)].name;
    int& clip = clipOfGesture_[static_cast<std::size_t>(g)];
    if (clip < 0 || clip >= library.size()) clip = library.find(name).value_or(g % library.size());
    auto* item = new QTableWidgetItem(QString::fromStdString(name));
    item->setFlags(Qt::ItemIsEnabled);
    mapping_->setItem(g, 0, item);
    auto* box = new QComboBox(mapping_);
    box->addItem(tr("(nothing)"), -1);
    for (int c = 0; c < library.size(); ++c)
      box->addItem(QString::fromStdString(library.clip(c).name()), c);
    box->setCurrentIndex(box->findData(clip));
    connect(box, qOverload<int>(&QComboBox::currentIndexChanged), this,
            [this, g, box](int) { setClipOfGesture(g, box->currentData().toInt()); });
    mapping_->setCellWidget(g, 1, box);
  }
  mapping_->resizeColumnToContents(0);
}

void ResponsePanel::setClipOfGesture(int gesture, int clip) {
  if (gesture < 0 || gesture >= static_cast<int>(clipOfGesture_.size())) return;
  clipOfGesture_[static_cast<std::size_t>(gesture)] = clip;
  if (auto* box = qobject_cast<QComboBox*>(mapping_->cellWidget(gesture, 1))) {
    const QSignalBlocker block(box);
    box->setCurrentIndex(box->findData(clip));
  }
  rebuildSession();
}

int ResponsePanel::clipOfGesture(int gesture) const {
  return gesture >= 0 && gesture < static_cast<int>(clipOfGesture_.size())
             ? clipOfGesture_[static_cast<std::size_t>(gesture)]
             : -1;
}

// A fresh person, recogniser and character from the current choices.
void ResponsePanel::rebuildSession() {
  setPlaying(false);
  feed_.take();  // frames of the last stream belong to no one now
  feed_.takeCloud();
  cloudPoints_.clear();
  response_.reset();
  log_->clear();
  framed_ = false;
  cloudFrame_ = -1;  // another person: their own points
  const int capture = person();
  const bool live = liveSelected();
  if (!vocabulary_ || (capture < 0 && !live) || !jobs_.library() || !jobs_.library()->library) {
    strip_->setData(nullptr, nullptr, {}, {}, 0.0);
    return;
  }
  auto created =
      live ? ResponseSession::createLive(jobs_.library(), vocabulary_, liveSource_.toStdString(),
                                         clipOfGesture_, TransitionParameters{})
           : ResponseSession::create(jobs_.library(), vocabulary_, session_.capture(capture),
                                     clipOfGesture_, TransitionParameters{});
  if (!created) {
    setStatus(QString::fromStdString(created.status().describe()));
    strip_->setData(nullptr, nullptr, {}, {}, 0.0);
    return;
  }
  response_.emplace(std::move(*created));
  // The person in their skeleton's colour: a live one is fitted (devices here have no tracker).
  personScene_->setSkeletonColour(
      render::trackColour(live ? TrackRole::Fitted : response_->personTrack()->role()));
  std::vector<QString> names;
  for (const GestureClass& gesture : vocabulary_->gestures())
    names.push_back(QString::fromStdString(gesture.name));
  strip_->setGestures(std::move(names), 1.0 - response_->margin());
  if (live) {
    setStatus(tr("%1 gestures from %2; the person is live from %3: Play (space) streams it")
                  .arg(vocabulary_->gestures().size())
                  .arg(vocabularySource_)
                  .arg(liveSource_));
  } else {
    setStatus(tr("%1 gestures from %2; %3 plays the person (%4 s)")
                  .arg(vocabulary_->gestures().size())
                  .arg(vocabularySource_)
                  .arg(session_.captureName(capture))
                  .arg(response_->duration(), 0, 'f', 1));
  }
  showNow();
}

void ResponsePanel::restart() {
  rebuildSession();
}

void ResponsePanel::setPlaying(bool playing) {
  if (playing == this->playing()) return;
  if (playing && response_ && response_->live()) {
    // Its clock goes on from where the last stream stopped.
    liveOffset_ =
        response_->frameTimes().empty() ? 0.0 : response_->time() + kFrameIntervalMs * 1e-3;
    feed_.start(liveSource_, true);
    liveStatusClock_.invalidate();
    setStatus(tr("Opening %1 ...").arg(liveSource_));
    timer_.start();
  } else if (playing && response_) {
    if (response_->time() >= response_->duration()) rebuildSession();
    if (!response_) return;
    clockStart_ = response_->time();
    clock_.start();
    timer_.start();
  } else {
    timer_.stop();
    feed_.stop();  // a live person's device is released; nothing when none streams
    drainLive();
  }
  playButton_->setText(this->playing() ? tr("Pause") : tr("Play"));
}

void ResponsePanel::tick() {
  if (!response_) {
    setPlaying(false);
    return;
  }
  if (response_->live()) {
    drainLive();
    return;
  }
  const double now = clockStart_ + static_cast<double>(clock_.elapsed()) / 1000.0;
  advanceTo(std::min(now, response_->duration()));
  if (now >= response_->duration()) setPlaying(false);
}

void ResponsePanel::advanceTo(double time) {
  if (!response_) return;
  const std::size_t before = response_->log().size();
  response_->advanceTo(time);
  for (std::size_t k = before; k < response_->log().size(); ++k)
    appendLog(response_->log()[k]);
  showNow();
}

void ResponsePanel::drainLive() {
  if (!response_ || !response_->live()) return;
  const std::vector<LivePersonFeed::Frame> frames = feed_.take();
  const std::size_t before = response_->log().size();
  for (const LivePersonFeed::Frame& frame : frames)
    response_->pushLive(liveOffset_ + frame.time, frame.joints, frame.states);
  for (std::size_t k = before; k < response_->log().size(); ++k)
    appendLog(response_->log()[k]);
  if (std::optional<std::vector<Eigen::Vector3f>> cloud = feed_.takeCloud();
      cloud && cloudButton_->isChecked()) {
    cloudPoints_ = std::move(*cloud);
    showCloudPoints();
  }
  if (!frames.empty()) {
    updateLiveStatus(frames.back());
    showNow();
  }
}

// Twice a second: what the device gives and what the fit makes of it.
void ResponsePanel::updateLiveStatus(const LivePersonFeed::Frame& last) {
  if (liveStatusClock_.isValid() && liveStatusClock_.elapsed() < 500) return;
  liveStatusClock_.start();
  QString skeleton;
  if (last.source == LiveSkeletonSource::Device) {
    skeleton =
        last.joints.empty() ? tr("no skeleton from the device") : tr("the device's skeleton");
  } else if (last.fit && last.fit->calibrating) {
    skeleton = tr("measuring the person's build: stand in view");
  } else if (last.fit && last.fit->fit.status == FittedFrameStatus::NotTracked) {
    skeleton =
        last.fit->fit.reason == NotTrackedReason::None
            ? tr("learning the floor: stand in view")
            : tr("not tracked (%1)").arg(QString::fromLatin1(toString(last.fit->fit.reason)));
  } else {
    skeleton =
        tr("skeleton fitted to the depth, %1 ms a frame").arg(last.fitSeconds * 1e3, 0, 'f', 1);
  }
  const std::int64_t dropped = feed_.framesDropped();
  setStatus(
      tr("Live from %1: %2 s, %3 frames%4; %5")
          .arg(liveSource_)
          .arg(response_->time(), 0, 'f', 1)
          .arg(feed_.framesRead())
          .arg(dropped > 0 ? tr(" (%1 dropped: the fit fell behind)").arg(dropped) : QString())
          .arg(skeleton));
}

void ResponsePanel::triggerNow(int clip) {
  if (!response_ || !library() || clip < 0 || clip >= library()->library->size()) return;
  if (Status triggered = response_->trigger(clip); !triggered) {
    setStatus(QString::fromStdString(triggered.describe()));
    return;
  }
  appendLog(response_->log().back());
  showNow();
}

void ResponsePanel::appendLog(const ResponseLogEntry& entry) {
  const ClipLibrary& clips = *library()->library;
  QString text = QStringLiteral("%1 s  ").arg(entry.time, 6, 'f', 2);
  text += entry.gesture.isEmpty()
              ? tr("key")
              : tr("%1 (confidence %2)").arg(entry.gesture).arg(entry.confidence, 0, 'f', 2);
  text += QStringLiteral(": ");
  text += entry.decision ? describeDecision(*entry.decision, clips) : tr("starts nothing");
  log_->addItem(text);
  log_->item(log_->count() - 1)->setToolTip(text);
  log_->scrollToBottom();
}

int ResponsePanel::logRows() const {
  return log_->count();
}

QString ResponsePanel::logRow(int row) const {
  return row >= 0 && row < log_->count() ? log_->item(row)->text() : QString();
}

QString ResponsePanel::statusText() const {
  return status_->text();
}

void ResponsePanel::setStatus(const QString& text) {
  status_->setText(text);
  status_->setToolTip(text);
}

void ResponsePanel::showNow() {
  if (!response_) return;
  const std::span<const Eigen::Vector3f> pose = response_->personPose();
  // A live person is framed on their first pose, with room to move.
  if (!framed_ && (!response_->live() || !pose.empty())) {
    // Each camera frames where its figure goes over the whole recording, once, so that it stays
    // put while playing.
    framed_ = true;
    Eigen::Vector3f low;
    Eigen::Vector3f high;
    const std::vector<Eigen::Vector3f> person =
        response_->personTrack() ? sampledPositions(*response_->personTrack(), 10)
                                 : std::vector<Eigen::Vector3f>(pose.begin(), pose.end());
    if (!person.empty()) {
      render::animationBounds(person, response_->live() ? kLiveRoomMetres : 0.15F, low, high);
      personScene_->frame(low, high);
    }
    const ClipLibrary& clips = *response_->library().library;
    std::vector<Eigen::Vector3f> character;
    for (int c = 0; c < clips.size(); ++c) {
      const Clip& clip = clips.clip(c);
      if (!clip.hasSourcePositions()) continue;
      for (std::int64_t f = 0; f < clip.frameCount(); f += 10) {
        const auto positions = clip.sourcePositions(f);
        character.insert(character.end(), positions.begin(), positions.end());
      }
    }
    if (!character.empty()) {
      render::animationBounds(character, 0.15F, low, high);
      character_->frame(low, high);
    }
  }
  if (pose.empty()) {
    personScene_->clear();
  } else {
    personScene_->setPose(pose, response_->personTrack() ? response_->personTrack()->jointSet()
                                                         : JointSet::kinectV1());
  }
  showPersonCloud();
  character_->setPose(response_->characterPose(), response_->characterRig().jointSet());
  personWindow_->Render();
  characterWindow_->Render();

  std::vector<ResponseStrip::Event> events;
  for (const ResponseLogEntry& entry : response_->log())
    events.push_back({entry.time, entry.gestureIndex});
  std::vector<std::pair<double, int>> tagged;
  for (const auto& [time, name] : response_->taggedActions())
    tagged.emplace_back(time, 0);
  strip_->setData(&response_->frameTimes(), &response_->leads(), std::move(events),
                  std::move(tagged), response_->time());
}

void ResponsePanel::setCloudShown(bool shown) {
  if (cloudButton_->isChecked() != shown) cloudButton_->setChecked(shown);  // comes back here
  if (response_ && response_->live()) {
    if (!shown) cloudPoints_.clear();  // the next frame brings one again
    showCloudPoints();
    return;
  }
  cloudFrame_ = -1;
  if (response_) showNow();
}

void ResponsePanel::showPersonCloud() {
  if (response_ && response_->live()) return;  // the feed's clouds come in drainLive()
  const std::int64_t frame = response_ ? response_->personFrame() : -1;
  const bool wanted = cloudButton_->isChecked() && frame >= 0 && response_->person()->hasDepth();
  if (!wanted) {
    cloudPoints_.clear();
    cloudFrame_ = -1;
    personCloud_->VisibilityOff();
    return;
  }
  if (frame == cloudFrame_) return;
  cloudFrame_ = frame;
  cloudPoints_.clear();
  // Every second pixel keeps it light at 30 frames/s.
  if (auto depth = response_->person()->depthFrame(frame))
    cloudPoints_ = pointsAroundSkeleton(**depth, response_->personPose(), kCloudReachMetres, 2);
  showCloudPoints();
}

void ResponsePanel::showCloudPoints() {
  if (cloudPoints_.empty() || !cloudButton_->isChecked()) {
    personCloud_->VisibilityOff();
    return;
  }
  vtkPolyDataMapper::SafeDownCast(personCloud_->GetMapper())
      ->SetInputData(render::makeCloudPolyData(
          cloudPoints_, render::colourByDepth(cloudPoints_, render::depthRange(cloudPoints_))));
  personCloud_->VisibilityOn();
}

void ResponsePanel::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Space) {
    togglePlay();
    return;
  }
  if (event->key() >= Qt::Key_1 && event->key() <= Qt::Key_9) {
    triggerNow(event->key() - Qt::Key_1);
    return;
  }
  QWidget::keyPressEvent(event);
}

bool ResponsePanel::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::KeyPress) {
    const int key = static_cast<QKeyEvent*>(event)->key();
    if (key == Qt::Key_Space || (key >= Qt::Key_1 && key <= Qt::Key_9)) {
      keyPressEvent(static_cast<QKeyEvent*>(event));
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace segue::app
