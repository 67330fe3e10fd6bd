#include "capture/CaptureView.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QPixmap>
#include <QStandardItemModel>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <cstring>
#include <span>
#include <utility>

#include "ScreenshotRunner.h"
#include "capture/ColourLegend.h"
#include "runtime/GuiTaskQueue.h"
#include "runtime/OpenGlProbe.h"
#include "segue/capture/DepthFrame.h"
#include "segue/cloud/CaptureSegmentation.h"
#include "segue/cloud/PersonSegmenter.h"
#include "segue/render/Palette.h"

namespace segue::app {

// The person of one frame, as the cloud's colouring and the camera need them.
struct FramePerson {
  std::vector<Eigen::Vector3f> points;  // segmented, downsampled; empty when none was found
  QString problem;                      // why there are none
  bool fromCapture = false;             // the capture's segmentation, which fit accuracy used
};

// What a worker hands back for one frame: plain data, no VTK.
struct CloudContent {
  std::vector<Eigen::Vector3f> points;
  std::vector<render::Rgb> colours;
  render::ValueRange range;
  Status status;
  QImage colourImage;  // null when the capture has none or it could not be read
  Status colourStatus;
  bool personSought = false;
  FramePerson person;
  std::int64_t personPointsShown = 0;
  Eigen::AlignedBox3f personBox;  // of the person's points; empty when none
  std::optional<Eigen::Vector3f> personCentre;
  render::ValueRange personRange;
  TrackRole distanceTrack = TrackRole::Sensor;  // whose bones DistanceToSkeleton measured
  bool distanceMeasured = false;
};

namespace {

// Distances drawn with the colour map, 0 to this (metres); beyond it, the top colour.
constexpr float kLegendMaxDistance = 0.2F;

QIcon swatch(render::Rgb colour) {
  QPixmap pixmap(12, 12);
  pixmap.fill(QColor(colour.r, colour.g, colour.b));
  return QIcon(pixmap);
}

const SkeletonTrack* trackFor(const Capture& capture, TrackRole role,
                              const std::shared_ptr<const SkeletonTrack>& reestimated) {
  if (role == TrackRole::Reestimated && reestimated) return reestimated.get();
  return capture.track(role);
}

// The first of `roles` with a skeleton at `frame`.
const SkeletonTrack* skeletonAt(const Capture& capture, std::int64_t frame,
                                const std::shared_ptr<const SkeletonTrack>& reestimated,
                                std::initializer_list<TrackRole> roles) {
  for (const TrackRole role : roles) {
    const SkeletonTrack* track = trackFor(capture, role, reestimated);
    if (track != nullptr && frame < track->frameCount() && track->hasSkeleton(frame)) return track;
  }
  return nullptr;
}

QString segmentationProblem(FrameSegmentation outcome) {
  switch (outcome) {
    case FrameSegmentation::Ok:
      return {};
    case FrameSegmentation::NoSeed:
      return QObject::tr("no skeleton yet to find the person by");
    case FrameSegmentation::NoPerson:
      return QObject::tr("no cluster of points near the skeleton");
    case FrameSegmentation::NoDepth:
      return QObject::tr("the depth frame could not be read");
    case FrameSegmentation::Implausible:
      return QObject::tr("implausible segment (its size jumps from the frames around it), dropped");
  }
  return {};
}

// The frame's person: from the capture's segmentation where it has been done (so that the
// colours show the points fit accuracy measured), else segmented here, seeded as the capture's
// segmentation seeds (the sensor skeleton first).
FramePerson findPerson(const Capture& capture, std::int64_t frame, const DepthFrame& depth,
                       const PersonCloudSequence* clouds,
                       const std::shared_ptr<const SkeletonTrack>& reestimated) {
  FramePerson person;
  if (clouds != nullptr && frame < clouds->frameCount()) {
    person.fromCapture = true;
    if (clouds->outcome(frame) == FrameSegmentation::Ok) {
      person.points = clouds->points(frame);
    } else {
      person.problem = segmentationProblem(clouds->outcome(frame));
    }
    return person;
  }
  const SkeletonTrack* seedTrack = skeletonAt(
      capture, frame, reestimated,
      {TrackRole::Sensor, TrackRole::GroundTruth, TrackRole::Fitted, TrackRole::Reestimated});
  if (seedTrack == nullptr) {
    person.problem = QObject::tr("no skeleton in this frame to find the person by");
    return person;
  }
  const std::vector<Eigen::Vector3f> seeds = segmentationSeeds(*seedTrack, frame);
  // Every second pixel: half the time, the same points at the 2 cm leaf (docs/benchmarks.md).
  PersonSegmenterOptions options;
  options.pixelStride = 2;
  auto segmented = PersonSegmenter(options).run(depth, seeds);
  if (!segmented) {
    person.problem = QString::fromStdString(segmented.status().message());
  } else if (segmented->points.empty()) {
    person.problem = segmentationProblem(FrameSegmentation::NoPerson);
  } else {
    person.points = std::move(segmented->points);
  }
  return person;
}

float median(std::vector<float> values) {
  if (values.empty()) return 0.0F;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// Where a person's points (or joints) are: their bounds and centre (per-axis medians, which
// moving arms barely shift). Empty bounds and no centre for no points.
struct PointsPlace {
  Eigen::AlignedBox3f box;
  std::optional<Eigen::Vector3f> centre;
};

PointsPlace placeOf(std::span<const Eigen::Vector3f> points) {
  PointsPlace place;
  if (points.empty()) return place;
  std::vector<float> xs, ys, zs;
  xs.reserve(points.size());
  ys.reserve(points.size());
  zs.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    place.box.extend(p);
    xs.push_back(p.x());
    ys.push_back(p.y());
    zs.push_back(p.z());
  }
  place.centre =
      Eigen::Vector3f(median(std::move(xs)), median(std::move(ys)), median(std::move(zs)));
  return place;
}

// Measures the person: bounds, centre and depth range.
void measurePerson(CloudContent& content) {
  const std::vector<Eigen::Vector3f>& person = content.person.points;
  if (person.empty()) return;
  const PointsPlace place = placeOf(person);
  content.personBox = place.box;
  content.personCentre = place.centre;
  content.personRange = render::depthRange(person);
}

std::vector<QColor> rampOf(render::ColorMapKind kind) {
  const render::ColorMap map = render::ColorMap::of(kind);
  std::vector<QColor> ramp;
  for (int k = 0; k <= 8; ++k) {
    const render::Rgb c = map.at(k / 8.0);
    ramp.emplace_back(c.r, c.g, c.b);
  }
  return ramp;
}

QColor qColour(render::Rgb c) {
  return {c.r, c.g, c.b};
}

QString metresText(double value) {
  return QStringLiteral("%1 m").arg(value, 0, 'f', 2);
}

// The frame's colour image (empty with the reason when it cannot be read).
ColourFrame readColourFrame(const Capture& capture, std::int64_t frame, Status& status) {
  if (!capture.hasColour() || frame >= capture.colourSource()->frameCount()) return {};
  auto colour = capture.colourFrame(frame);
  if (!colour) {
    status = colour.status();
    return {};
  }
  return std::move(colour).value();
}

QImage toImage(const ColourFrame& colour) {
  if (colour.empty()) return {};
  QImage image(colour.width(), colour.height(), QImage::Format_RGB888);
  const std::size_t rowBytes = static_cast<std::size_t>(colour.width()) * 3U;
  for (int v = 0; v < colour.height(); ++v) {
    std::memcpy(image.scanLine(v), colour.pixel(0, v), rowBytes);
  }
  return image;
}

// The inset takes at most this share of the 3D view's width and half its height.
constexpr double kColourInsetShare = 0.32;

constexpr std::array<TrackRole, 4> kToggledRoles = {TrackRole::Sensor, TrackRole::Reestimated,
                                                    TrackRole::GroundTruth, TrackRole::Fitted};

}  // namespace

CaptureView::CaptureView(QString title, QWidget* parent)
    : QWidget(parent), title_(std::move(title)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(2);
  auto* captionRow = new QHBoxLayout;
  auto* header = new QHBoxLayout;
  caption_ = new QLabel(this);
  caption_->setObjectName(QStringLiteral("caption"));
  // Long capture names must not widen the window: the caption gives way first.
  caption_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  caption_->setMinimumWidth(60);
  note_ = new QLabel(this);
  note_->setObjectName(QStringLiteral("frameNote"));
  // The frame's status follows the caption; both give way when space is short.
  note_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  note_->setMinimumWidth(20);
  note_->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
  captionRow->addWidget(caption_, 3);
  captionRow->addWidget(note_, 2);
  header->addStretch(1);

  cloudButton_ = new QToolButton(this);
  cloudButton_->setText(tr("Cloud"));
  cloudButton_->setCheckable(true);
  cloudButton_->setChecked(true);
  cloudButton_->setToolTip(tr("Show the depth frame's point cloud"));
  header->addWidget(cloudButton_);
  connect(cloudButton_, &QToolButton::toggled, this, &CaptureView::setCloudVisible);
  colourButton_ = new QToolButton(this);
  colourButton_->setText(tr("Colour"));
  colourButton_->setCheckable(true);
  colourButton_->setChecked(true);
  colourButton_->setVisible(false);  // shown for captures with a colour stream
  colourButton_->setToolTip(
      tr("Show the colour camera's image of this frame (captures with a "
         "colour stream)"));
  header->addWidget(colourButton_);
  connect(colourButton_, &QToolButton::toggled, this, &CaptureView::setColourVisible);
  const std::array<QString, 4> names = {tr("Sensor"), tr("Re-est."), tr("Truth"), tr("Fitted")};
  const std::array<QString, 4> tips = {
      tr("The sensor's skeleton"), tr("The re-estimated skeleton (exemplar re-estimation)"),
      tr("The ground-truth skeleton (synthetic captures)"),
      tr("The skeleton of a body fitted to the person's points (segue fit)")};
  for (std::size_t k = 0; k < kToggledRoles.size(); ++k) {
    const TrackRole role = kToggledRoles[k];
    auto* button = new QToolButton(this);
    button->setText(names[k]);
    button->setIcon(swatch(render::trackColour(role)));
    button->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    button->setCheckable(true);
    button->setChecked(true);
    button->setToolTip(tips[k]);
    button->setVisible(role != TrackRole::Fitted);
    header->addWidget(button);
    trackButtons_[static_cast<std::size_t>(role)] = button;
    connect(button, &QToolButton::toggled, this,
            [this, role](bool visible) { setTrackVisible(role, visible); });
  }
  colouringBox_ = new QComboBox(this);
  colouringBox_->setObjectName(QStringLiteral("cloudColouring"));
  colouringBox_->addItem(tr("Person"), static_cast<int>(render::CloudColouring::Person));
  colouringBox_->addItem(tr("Depth"), static_cast<int>(render::CloudColouring::Depth));
  colouringBox_->addItem(tr("Distance"),
                         static_cast<int>(render::CloudColouring::DistanceToSkeleton));
  colouringBox_->addItem(tr("Uniform"), static_cast<int>(render::CloudColouring::Uniform));
  colouringBox_->addItem(tr("Camera"), static_cast<int>(render::CloudColouring::CameraImage));
  colouringBox_->setToolTip(
      tr("Colour of the cloud's points: the segmented person light and shaded by depth over a "
         "dim background, by depth, by distance to the skeleton (0 to 0.2 m), uniform, or the "
         "colour camera's (captures whose colour is registered to the depth)"));
  header->addWidget(colouringBox_);
  connect(colouringBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int) {
    setColouring(static_cast<render::CloudColouring>(colouringBox_->currentData().toInt()));
  });
  layout->addLayout(captionRow);
  layout->addLayout(header);

  vtkWidget_ = makeLiveSceneWidget(this, *window_, *renderer_, QSize(160, 100));
  render::attachOverlay(*renderer_, *overlay_);
  scene_ = std::make_unique<render::CaptureScene>(renderer_, overlay_);
  layout->addWidget(vtkWidget_, 1);
  colourInset_ = new QLabel(this);
  colourInset_->setObjectName(QStringLiteral("colourInset"));
  colourInset_->setProperty(kOverOpenGlProperty, true);
  colourInset_->setStyleSheet(QStringLiteral("border: 1px solid #888; background: black;"));
  colourInset_->hide();
  emptyNote_ = new QLabel(this);
  emptyNote_->setObjectName(QStringLiteral("emptyNote"));
  emptyNote_->setProperty(kOverOpenGlProperty, true);
  emptyNote_->setAlignment(Qt::AlignCenter);
  emptyNote_->setStyleSheet(
      QStringLiteral("background: rgba(255, 255, 255, 220); color: black; padding: 6px;"));
  emptyNote_->setTextInteractionFlags(Qt::LinksAccessibleByMouse | Qt::LinksAccessibleByKeyboard);
  emptyNote_->hide();
  connect(emptyNote_, &QLabel::linkActivated, this,
          [this](const QString& link) { emit frameRequested(link.toLongLong()); });
  legend_ = new ColourLegend(this);
  legend_->setObjectName(QStringLiteral("colourLegend"));
  legend_->setProperty(kOverOpenGlProperty, true);

  connect(&cloudJob_, &JobSlot::finished, this, [this] {
    if (pending_) requestCloud();
  });
  connect(&cloudJob_, &JobSlot::cancelled, this, [this] {
    if (pending_) requestCloud();
  });
  updateCameraColouringItem();
  updateCaption();
}

CaptureView::~CaptureView() = default;

void CaptureView::showFrame(std::shared_ptr<const Capture> capture, std::int64_t frame) {
  if (capture != capture_) {
    capture_ = std::move(capture);
    reestimated_.reset();
    personClouds_.reset();
    depthRange_.reset();
    cameraPlaced_ = false;
    personBox_.setEmpty();
    personCentre_.reset();
    follow_.reset();
    shownFrame_ = -1;
    colourButton_->setVisible(capture_ && capture_->hasColour());
    if (!capture_ || !capture_->hasColour()) showColour({});
    updateCameraColouringItem();
  } else if (frame == requestedFrame_) {
    return;
  }
  requestedFrame_ = capture_ ? frame : -1;
  updateCaption();
  requestCloud();
}

void CaptureView::setReestimatedTrack(std::shared_ptr<const SkeletonTrack> track) {
  reestimated_ = std::move(track);
  if (shownFrame_ >= 0) {
    updateSkeletons();
    render();
  }
}

void CaptureView::setPersonClouds(std::shared_ptr<const PersonCloudSequence> clouds) {
  if (clouds == personClouds_) return;
  personClouds_ = std::move(clouds);
  if (colouring_ == render::CloudColouring::Person || backgroundHidden_) {
    shownFrame_ = -1;  // the same frame, with the capture's own segmentation
    requestCloud();
  }
}

void CaptureView::setBackgroundHidden(bool hidden) {
  if (hidden == backgroundHidden_) return;
  backgroundHidden_ = hidden;
  shownFrame_ = -1;
  requestCloud();
}

void CaptureView::setFollowPerson(bool follow) {
  if (follow == followPerson_) return;
  followPerson_ = follow;
  follow_.reset();
  cameraPlaced_ = false;  // framed again: on the person, or on everything
  render();
}

void CaptureView::setFrameNote(const QString& note, const QString& detail) {
  note_->setText(note);
  note_->setToolTip(detail);
}

void CaptureView::setColouring(render::CloudColouring colouring) {
  if (colouring == colouring_) return;
  colouring_ = colouring;
  const int index = colouringBox_->findData(static_cast<int>(colouring));
  if (index >= 0 && colouringBox_->currentIndex() != index) colouringBox_->setCurrentIndex(index);
  shownFrame_ = -1;  // same frame, new colours
  requestCloud();
}

void CaptureView::updateCameraColouringItem() {
  // A cloud takes the camera's colours only where the two cameras were registered; elsewhere
  // the item stays in the list, disabled, and says why (a chosen one falls back to depth).
  auto* model = qobject_cast<QStandardItemModel*>(colouringBox_->model());
  const int index = colouringBox_->findData(static_cast<int>(render::CloudColouring::CameraImage));
  if (model == nullptr || index < 0) return;
  QStandardItem* item = model->item(index);
  const bool registered = capture_ && capture_->colourRegisteredToDepth();
  item->setEnabled(registered);
  item->setToolTip(registered ? tr("Each point takes its pixel's colour in the camera image")
                   : capture_ && capture_->hasColour()
                       ? tr("This capture's colour stream is not registered to its depth, so "
                            "its pixels do not line up with the cloud's")
                       : tr("This capture has no colour stream"));
}

void CaptureView::setCloudVisible(bool visible) {
  if (cloudButton_->isChecked() != visible) cloudButton_->setChecked(visible);
  scene_->setCloudVisible(visible);
  render();
}

void CaptureView::setColourVisible(bool visible) {
  if (colourButton_->isChecked() != visible) colourButton_->setChecked(visible);
  if (visible == colourVisible_) return;
  colourVisible_ = visible;
  if (!visible) {
    showColour({});
    return;
  }
  shownFrame_ = -1;  // read the frame's colour image
  requestCloud();
}

void CaptureView::showColour(const QImage& image) {
  colourImage_ = image;
  if (image.isNull()) {
    colourInset_->hide();
    colourInset_->clear();
    return;
  }
  placeColourInset();
  colourInset_->show();
  colourInset_->raise();
}

void CaptureView::placeColourInset() {
  if (colourImage_.isNull()) return;
  const QRect view = vtkWidget_->geometry();
  const QSize bound(std::max(16, static_cast<int>(view.width() * kColourInsetShare)),
                    std::max(12, view.height() / 2));
  const QPixmap scaled =
      QPixmap::fromImage(colourImage_.scaled(bound, Qt::KeepAspectRatio, Qt::SmoothTransformation));
  colourInset_->setPixmap(scaled);
  colourInset_->setFixedSize(scaled.size() + QSize(2, 2));
  colourInset_->move(view.right() - colourInset_->width() - 4, view.top() + 4);
}

void CaptureView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  placeColourInset();
  placeEmptyNote();
  placeLegend();
}

void CaptureView::placeLegend() {
  const QRect view = vtkWidget_->geometry();
  // A small view keeps its space for the person: the key shows once there is room for both.
  const bool room =
      view.height() * 2 >= 5 * legend_->height() && view.width() * 5 >= 8 * legend_->width();
  legend_->setVisible(!legend_->key().ramp.empty() && room);
  legend_->move(view.left() + 4, view.bottom() - legend_->height() - 4);
  legend_->raise();
}

void CaptureView::updateEmptyNote() {
  const SkeletonTrack* track = nullptr;
  bool skeletonShown = false;
  for (const TrackRole role : kTrackRoles) {
    const SkeletonTrack* candidate = capture_ ? trackFor(*capture_, role, reestimated_) : nullptr;
    if (candidate == nullptr || shownFrame_ < 0 || shownFrame_ >= candidate->frameCount()) continue;
    if (track == nullptr) track = candidate;
    skeletonShown = skeletonShown || candidate->hasSkeleton(shownFrame_);
  }
  // A depth frame shows its cloud; only a frame with neither cloud nor skeleton is empty.
  if (!capture_ || capture_->hasDepth() || track == nullptr || skeletonShown) {
    emptyNote_->hide();
    return;
  }
  const std::int64_t next = track->nextFrameWithSkeleton(shownFrame_);
  emptyNote_->setText(
      next < 0 ? tr("No skeleton in any frame of this capture")
               : tr("No skeleton in this frame; %1: <a href=\"%2\">go to frame %2</a>")
                     .arg(next > shownFrame_ ? tr("next tracked frame") : tr("first tracked frame"))
                     .arg(next));
  emptyNote_->adjustSize();
  placeEmptyNote();
  emptyNote_->show();
  emptyNote_->raise();
}

void CaptureView::placeEmptyNote() {
  const QRect view = vtkWidget_->geometry();
  emptyNote_->move(view.center() - QPoint(emptyNote_->width() / 2, emptyNote_->height() / 2));
}

void CaptureView::setTrackVisible(TrackRole role, bool visible) {
  QToolButton* button = trackButtons_[static_cast<std::size_t>(role)];
  if (button != nullptr && button->isChecked() != visible) button->setChecked(visible);
  scene_->setSkeletonVisible(role, visible);
  render();
}

bool CaptureView::trackVisible(TrackRole role) const {
  return scene_->skeletonVisible(role);
}

void CaptureView::setStride(int stride) {
  stride_ = std::max(1, stride);
  shownFrame_ = -1;
  requestCloud();
}

void CaptureView::requestCloud() {
  if (!capture_ || requestedFrame_ < 0) {
    pending_ = false;
    scene_->clearCloud();
    for (const TrackRole role : kTrackRoles) {
      scene_->clearSkeleton(role);
    }
    shownFrame_ = -1;
    render();
    return;
  }
  if (!capture_->hasDepth()) {
    pending_ = false;
    scene_->clearCloud();
    if (colourVisible_) {  // a capture of colour alone: one small image, read here
      Status colourStatus;
      showColour(toImage(readColourFrame(*capture_, requestedFrame_, colourStatus)));
      if (!colourStatus) {
        note_->setText(tr("colour: %1").arg(QString::fromStdString(colourStatus.describe())));
      }
    }
    shownFrame_ = requestedFrame_;
    updateSkeletons();
    announcedFrame_ = shownFrame_;
    render();
    return;
  }
  // While a frame is being read, remember only that a newer one is wanted: scrubbing then
  // costs one read at a time and always ends on the last frame asked for.
  if (cloudJob_.running()) {
    pending_ = true;
    return;
  }
  pending_ = false;
  const std::int64_t frame = requestedFrame_;
  std::shared_ptr<const Capture> capture = capture_;
  std::shared_ptr<const SkeletonTrack> reestimated = reestimated_;
  std::shared_ptr<const PersonCloudSequence> clouds = personClouds_;
  const render::CloudColouring colouring = colouring_;
  const int stride = stride_;
  const std::optional<render::ValueRange> fixedRange = depthRange_;
  const bool withColour = colourVisible_ && capture->hasColour();
  const bool fromCamera =
      colouring == render::CloudColouring::CameraImage && capture->colourRegisteredToDepth();
  const bool hideBackground = backgroundHidden_;
  cloudJob_.start([this, frame, capture, reestimated, clouds, colouring, stride, fixedRange,
                   withColour, fromCamera,
                   hideBackground](const ProgressReporter&) -> std::function<void()> {
    auto content = std::make_shared<CloudContent>();
    ColourFrame colour;
    if (withColour || fromCamera) colour = readColourFrame(*capture, frame, content->colourStatus);
    if (withColour) content->colourImage = toImage(colour);
    auto depth = capture->depthFrame(frame);
    if (!depth) {
      content->status = depth.status();
    } else {
      depthToCloud(**depth, content->points, CloudOptions{.stride = stride});
      content->range = fixedRange.value_or(render::depthRange(content->points));
      std::vector<std::uint8_t> mask;
      if (colouring == render::CloudColouring::Person || hideBackground) {
        content->personSought = true;
        content->person = findPerson(*capture, frame, **depth, clouds.get(), reestimated);
        measurePerson(*content);
        mask = render::personMask(content->points, content->person.points,
                                  static_cast<float>(PersonSegmenterOptions{}.voxelLeafMetres));
      }
      switch (colouring) {
        case render::CloudColouring::Person:
          if (!content->person.points.empty()) {
            content->colours = render::colourByPerson(content->points, mask, content->personRange);
            break;
          }
          [[fallthrough]];  // no person found: depth colours, and the legend says why
        case render::CloudColouring::DistanceToSkeleton: {
          const SkeletonTrack* skeleton =
              skeletonAt(*capture, frame, reestimated,
                         {TrackRole::Reestimated, TrackRole::Sensor, TrackRole::GroundTruth});
          if (colouring == render::CloudColouring::DistanceToSkeleton && skeleton != nullptr) {
            content->colours = render::colourByDistance(
                render::distanceToBones(content->points, skeleton->positions(frame),
                                        skeleton->states(frame), skeleton->jointSet()),
                kLegendMaxDistance);
            content->distanceTrack = skeleton->role();
            content->distanceMeasured = true;
            break;
          }
          [[fallthrough]];  // no skeleton at this frame: depth colours say at least where
        }
        case render::CloudColouring::CameraImage:
          if (fromCamera && !colour.empty()) {
            content->colours =
                render::colourByImage(content->points, (*depth)->intrinsics(), colour);
            break;
          }
          [[fallthrough]];  // no registered colour image: depth colours
        case render::CloudColouring::Depth:
        case render::CloudColouring::SegmentLabel:
          content->colours = render::colourByDepth(content->points, content->range);
          break;
        case render::CloudColouring::Uniform:
          content->colours.assign(content->points.size(), render::Rgb{205, 205, 205});
          break;
      }
      content->personPointsShown = std::count(mask.begin(), mask.end(), std::uint8_t{1});
      if (hideBackground && content->personPointsShown > 0) {
        std::size_t kept = 0;
        for (std::size_t k = 0; k < mask.size(); ++k) {
          if (mask[k] == 0) continue;
          content->points[kept] = content->points[k];
          content->colours[kept] = content->colours[k];
          ++kept;
        }
        content->points.resize(kept);
        content->colours.resize(kept);
      }
    }
    return [this, content, frame, capture, withColour] {
      if (capture != capture_) return;
      if (withColour && colourVisible_) showColour(content->colourImage);
      if (!content->colourStatus) {
        note_->setText(
            tr("colour: %1").arg(QString::fromStdString(content->colourStatus.describe())));
      }
      if (!content->status) {
        scene_->clearCloud();
        note_->setText(tr("depth: %1").arg(QString::fromStdString(content->status.describe())));
      } else {
        scene_->setCloud(content->points, content->colours);
        if (!depthRange_ && content->range.valid()) depthRange_ = content->range;
      }
      shownFrame_ = frame;
      updateSkeletons();
      updatePerson(*content);
      updateLegend(*content);
      announcedFrame_ = frame;
      render();
    };
  });
}

void CaptureView::updatePerson(const CloudContent& content) {
  personPointsShown_ = content.personPointsShown;
  if (!content.personBox.isEmpty()) {
    personBox_ = content.personBox;
    personCentre_ = content.personCentre;
    return;
  }
  // No segmented person (not asked for, or not found): the skeleton says where they are.
  personBox_.setEmpty();
  personCentre_.reset();
  const SkeletonTrack* skeleton = capture_ ? skeletonAt(*capture_, shownFrame_, reestimated_,
                                                        {TrackRole::Sensor, TrackRole::GroundTruth,
                                                         TrackRole::Fitted, TrackRole::Reestimated})
                                           : nullptr;
  if (skeleton == nullptr) return;
  const PointsPlace place = placeOf(segmentationSeeds(*skeleton, shownFrame_));
  if (place.box.isEmpty()) return;
  // Joints lie inside the body: the body reaches about a hand's width beyond them.
  personBox_ = place.box;
  personBox_.min() -= Eigen::Vector3f::Constant(0.12F);
  personBox_.max() += Eigen::Vector3f::Constant(0.12F);
  personCentre_ = place.centre;
}

void CaptureView::updateLegend(const CloudContent& content) {
  ColourKey key;
  switch (colouring_) {
    case render::CloudColouring::Person:
      if (!content.person.points.empty()) {
        key.title = content.person.fromCapture ? tr("person (segmented), by depth")
                                               : tr("person (this frame's segment), by depth");
        key.ramp = {qColour(render::kPersonNear), qColour(render::kPersonFar)};
        key.low = metresText(content.personRange.low);
        key.high = metresText(content.personRange.high);
        if (!backgroundHidden_) {
          key.swatch = qColour(render::kBackgroundPoint);
          key.swatchLabel = tr("background");
        }
        const Eigen::Vector3f size = content.personBox.sizes();
        key.footer = tr("%1 points · %2 × %3 m")
                         .arg(content.person.points.size())
                         .arg(size.x(), 0, 'f', 2)
                         .arg(size.y(), 0, 'f', 2);
        break;
      }
      [[fallthrough]];  // no person: the depth colours are shown, with the reason
    case render::CloudColouring::Depth:
    case render::CloudColouring::SegmentLabel:
      if (!content.range.valid()) break;
      key.title = tr("depth");
      key.ramp = rampOf(render::ColorMapKind::Viridis);
      key.low = metresText(content.range.low);
      key.high = metresText(content.range.high);
      break;
    case render::CloudColouring::DistanceToSkeleton:
      if (!content.distanceMeasured) {
        if (!content.range.valid()) break;
        key.title = tr("depth (no skeleton in this frame)");
        key.ramp = rampOf(render::ColorMapKind::Viridis);
        key.low = metresText(content.range.low);
        key.high = metresText(content.range.high);
        break;
      }
      key.title =
          tr("distance to the %1 skeleton").arg(QString::fromUtf8(toString(content.distanceTrack)));
      key.ramp = rampOf(render::ColorMapKind::Viridis);
      key.low = metresText(0.0);
      key.high = tr("%1 or more").arg(metresText(kLegendMaxDistance));
      break;
    case render::CloudColouring::Uniform:
    case render::CloudColouring::CameraImage:
      break;
  }
  if (content.personSought && content.person.points.empty() && !key.ramp.empty()) {
    key.footer = tr("no person: %1").arg(content.person.problem);
  }
  legend_->setKey(std::move(key));
  placeLegend();
}

void CaptureView::updateSkeletons() {
  for (const TrackRole role : kTrackRoles) {
    const SkeletonTrack* track = capture_ ? trackFor(*capture_, role, reestimated_) : nullptr;
    if (track == nullptr || shownFrame_ < 0 || shownFrame_ >= track->frameCount()) {
      scene_->clearSkeleton(role);
      continue;
    }
    scene_->setSkeleton(role, track->positions(shownFrame_), track->states(shownFrame_),
                        track->jointSet());
  }
  updateEmptyNote();
  for (const TrackRole role : kToggledRoles) {
    const SkeletonTrack* track = capture_ ? trackFor(*capture_, role, reestimated_) : nullptr;
    QToolButton* button = trackButtons_[static_cast<std::size_t>(role)];
    // Most captures have no fitted track: its button appears only where there is one.
    if (role == TrackRole::Fitted) button->setVisible(track != nullptr);
    button->setEnabled(track != nullptr);
  }
}

void CaptureView::updateCaption() {
  if (!capture_) {
    caption_->setText(QStringLiteral("<b>%1</b>: %2").arg(title_, tr("no capture")));
    return;
  }
  const double seconds = static_cast<double>(requestedFrame_) / capture_->fps();
  caption_->setText(QStringLiteral("<b>%1</b>: %2 · frame %3 / %4 · %5 s")
                        .arg(title_, QString::fromStdString(capture_->name()))
                        .arg(requestedFrame_)
                        .arg(capture_->frameCount() - 1)
                        .arg(seconds, 0, 'f', 2));
}

void CaptureView::render() {
  if (renderQueued_) return;
  renderQueued_ = true;
  GuiTaskQueue::instance().enqueue(this, [this] {
    renderQueued_ = false;
    renderNow();
    if (announcedFrame_ >= 0) emit frameShown(std::exchange(announcedFrame_, -1));
  });
}

void CaptureView::setCameraView(CameraView view) {
  cameraView_ = view;
  cameraPlaced_ = false;  // placed again on the next render, around what is shown
  render();
}

void CaptureView::renderNow() {
  if (!cameraPlaced_ &&
      (scene_->cloudPointCount() > 0 || scene_->skeletonJointCount(TrackRole::Sensor) > 0 ||
       scene_->skeletonJointCount(TrackRole::GroundTruth) > 0)) {
    // At the sensor, looking down +z, +y down, framing the person (or everything).
    if (followPerson_ && !personBox_.isEmpty()) {
      Eigen::AlignedBox3f framed = personBox_;
      framed.min() -= Eigen::Vector3f::Constant(0.1F);
      framed.max() += Eigen::Vector3f::Constant(0.1F);
      scene_->resetCameraOn(framed);
    } else {
      scene_->resetCamera();
    }
    vtkCamera* camera = renderer_->GetActiveCamera();
    switch (cameraView_) {
      case CameraView::Default:
        // A little to the side and below the sensor, looking slightly up: the cloud reads as
        // 3D at once. (The view-up is the optical frame's -y, so a positive elevation rises.)
        camera->Azimuth(-20.0);
        camera->Elevation(-12.0);
        break;
      case CameraView::Front:
        break;
      case CameraView::Side:
        camera->Azimuth(-90.0);
        break;
      case CameraView::Top:
        camera->Elevation(89.0);  // not 90: the view-up would lie along the view direction
        break;
    }
    camera->OrthogonalizeViewUp();
    renderer_->ResetCameraClippingRange();
    cameraPlaced_ = true;
    follow_.reset();
    if (personCentre_) follow_.follow(*renderer_, *personCentre_);
  } else if (cameraPlaced_ && followPerson_ && personCentre_) {
    follow_.follow(*renderer_, *personCentre_);
  }
  window_->Render();
}

}  // namespace segue::app
