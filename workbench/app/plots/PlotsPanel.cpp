#include "plots/PlotsPanel.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkAxis.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <Eigen/Geometry>
#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QMouseEvent>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "capture/ReestimationController.h"
#include "plots/SkeletonPlots.h"
#include "segue/analysis/FitAccuracy.h"
#include "segue/analysis/HoltJointFilter.h"
#include "segue/analysis/PersonCloudViews.h"
#include "segue/analysis/Smoothness.h"
#include "segue/render/Palette.h"
#include "segue/render/PlotChart.h"
#include "segue/session/ParameterKeys.h"

namespace segue::app {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

PlotsPanel::PlotsPanel(SessionController& session, ReestimationController& reestimation,
                       const PipelineParameters& parameters, QWidget* parent)
    : QWidget(parent), session_(session), reestimation_(reestimation), parameters_(parameters) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* controls = new QHBoxLayout;
  plotBox_ = new QComboBox(this);
  plotBox_->setObjectName(QStringLiteral("plotChoice"));
  plotBox_->addItem(tr("Fit accuracy over time"));
  plotBox_->addItem(tr("Valid frames per capture"));
  plotBox_->addItem(tr("Smoothness (motion-graph paper, Fig. 4)"));
  plotBox_->addItem(tr("Tracking state over time"));
  plotBox_->addItem(tr("Repetition profile (self-loop period)"));
  plotBox_->addItem(tr("DistMotion to the current frame"));
  plotBox_->addItem(tr("Fit accuracy distribution (threshold)"));
  plotBox_->addItem(tr("Fit of the current frame by joint"));
  // Long plot names must not widen the window: the box gives way.
  plotBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  plotBox_->setMinimumContentsLength(14);
  controls->addWidget(plotBox_, 1);
  useSuggestion_ = new QToolButton(this);
  useSuggestion_->setObjectName(QStringLiteral("useSuggestedThreshold"));
  useSuggestion_->setText(tr("Use suggested"));
  useSuggestion_->setToolTip(
      tr("Set the fit accuracy threshold to the one suggested by this "
         "capture's fits (Edit > Undo takes it back)"));
  useSuggestion_->hide();
  controls->addWidget(useSuggestion_);
  connect(useSuggestion_, &QToolButton::clicked, this, [this] {
    if (std::isfinite(suggested_)) emit fitThresholdChosen(suggested_);
  });
  exportButton_ = new QToolButton(this);
  exportButton_->setText(tr("Export..."));
  controls->addWidget(exportButton_);
  layout->addLayout(controls);
  note_ = new QLabel(this);
  note_->setWordWrap(true);
  layout->addWidget(note_);
  vtkWidget_ = new QVTKOpenGLNativeWidget(this);
  vtkWidget_->setRenderWindow(window_);
  view_->SetRenderWindow(window_);
  view_->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  view_->GetScene()->AddItem(chart_);
  layout->addWidget(vtkWidget_, 1);
  vtkWidget_->installEventFilter(this);  // a click on a time axis seeks there
  vtkWidget_->setToolTip(tr("Click a time plot to show that frame"));

  connect(plotBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, &PlotsPanel::redraw);
  connect(exportButton_, &QToolButton::clicked, this, &PlotsPanel::chooseExport);
  connect(&reestimation_, &ReestimationController::updated, this, [this] {
    smoothness_.reset();
    computeSmoothness();
    redraw();
  });
  connect(&session_, &SessionController::primaryChanged, this, [this](FrameRef ref) {
    // A capture without depth has no fit to plot: show what applies to its skeleton instead.
    const auto capture = session_.capture(ref.capture);
    const bool depthPlot = plot() == Plot::FitAccuracy || plot() == Plot::Validity ||
                           plot() == Plot::Smoothness || plot() == Plot::FitDistribution ||
                           plot() == Plot::FitByJoint;
    if (capture && !capture->hasDepth() && depthPlot) {
      setPlot(Plot::TrackingState);
      return;
    }
    // The session-wide bars, and the distribution of a capture's fits, do not move with the frame.
    if (plot() == Plot::FitDistribution && ref.capture == drawnCapture_) return;
    if (plot() != Plot::Validity && plot() != Plot::Smoothness) redraw();
  });
  // A profile job cancelled by the user (not one superseded by a newer) may be asked for again.
  connect(&profileJob_, &JobSlot::cancelled, this, [this] {
    if (!profileJob_.running()) profileRunning_.reset();
  });
  connect(&parameters, &PipelineParameters::changed, this, [this](const QString& key) {
    if (key.startsWith(QStringLiteral("similarity.")) ||
        key.startsWith(QStringLiteral("selfloop."))) {
      if (plot() == Plot::Repetition || plot() == Plot::DistMotionToFrame) redraw();
    }
    // Smoothness is DistMotion(t, t + 1) with the session's window and feature points.
    if (key.startsWith(QStringLiteral("similarity.")) && smoothness_) {
      smoothness_.reset();
      computeSmoothness();
      if (plot() == Plot::Smoothness) redraw();
    }
  });
  redraw();
}

PlotsPanel::~PlotsPanel() = default;

QWidget* PlotsPanel::chartWidget() const {
  return vtkWidget_;
}

bool PlotsPanel::hasTimeAxis() const {
  return !bars_ && (plot() == Plot::FitAccuracy || plot() == Plot::TrackingState ||
                    plot() == Plot::DistMotionToFrame);
}

std::optional<double> PlotsPanel::timeAt(QPoint widgetPoint) const {
  if (!hasTimeAxis() || series_.empty()) return std::nullopt;
  vtkAxis* axis = chart_->GetAxis(vtkAxis::BOTTOM);
  const float* from = axis->GetPoint1();  // scene pixels, x as the widget's times its ratio
  const float* to = axis->GetPoint2();
  const double x = widgetPoint.x() * vtkWidget_->devicePixelRatioF();
  if (!(to[0] > from[0]) || x < from[0] || x > to[0]) return std::nullopt;
  return axis->GetMinimum() +
         (x - from[0]) / (to[0] - from[0]) * (axis->GetMaximum() - axis->GetMinimum());
}

bool PlotsPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == vtkWidget_) {
    if (event->type() == QEvent::MouseButtonPress) {
      const auto* mouse = static_cast<QMouseEvent*>(event);
      if (mouse->button() == Qt::LeftButton) pressedAt_ = mouse->pos();
    } else if (event->type() == QEvent::MouseButtonRelease && pressedAt_) {
      const auto* mouse = static_cast<QMouseEvent*>(event);
      const bool click = (mouse->pos() - *pressedAt_).manhattanLength() <= 4;  // not a pan
      pressedAt_.reset();
      const auto capture = session_.capture(session_.primary().capture);
      if (const std::optional<double> time = click ? timeAt(mouse->pos()) : std::nullopt;
          time && capture) {
        const auto frame = static_cast<std::int64_t>(std::lround(*time * capture->fps()));
        session_.setPrimaryFrame(std::clamp<std::int64_t>(frame, 0, capture->frameCount() - 1));
      }
    }
  }
  return QWidget::eventFilter(watched, event);
}

void PlotsPanel::setPlot(Plot plot) {
  plotBox_->setCurrentIndex(static_cast<int>(plot));
}
PlotsPanel::Plot PlotsPanel::plot() const {
  return static_cast<Plot>(plotBox_->currentIndex());
}

void PlotsPanel::redraw() {
  series_.clear();
  barData_ = {};
  style_ = {};
  note_->clear();
  suggested_ = kNaN;
  drawnCapture_ = session_.primary().capture;
  switch (plot()) {
    case Plot::FitAccuracy:
      buildFitAccuracy();
      break;
    case Plot::Validity:
      buildValidity();
      break;
    case Plot::Smoothness:
      buildSmoothness();
      break;
    case Plot::TrackingState:
      buildTrackingState();
      break;
    case Plot::Repetition:
      buildRepetition();
      break;
    case Plot::DistMotionToFrame:
      buildDistMotionToFrame();
      break;
    case Plot::FitDistribution:
      buildFitDistribution();
      break;
    case Plot::FitByJoint:
      buildFitByJoint();
      break;
  }
  useSuggestion_->setVisible(plot() == Plot::FitDistribution && std::isfinite(suggested_));
  // The capture's markers stand on every time axis (the repetition profile's is lag).
  if (!bars_ && plot() != Plot::Repetition && plot() != Plot::FitDistribution) {
    if (const auto capture = session_.capture(session_.primary().capture)) {
      const std::vector<double> markers = markerTimes(*capture);
      style_.markersX.insert(style_.markersX.end(), markers.begin(), markers.end());
    }
  }
  chart_->ClearPlots();
  if (bars_ && barData_.validate().isOk()) {
    render::populateBarChart(*chart_, barData_, style_);
  } else if (!bars_ && render::validateSeries(series_).isOk()) {
    render::populateLineChart(*chart_, series_, style_);
  } else {
    chart_->SetTitle(style_.title);
  }
  exportButton_->setEnabled(bars_ ? barData_.validate().isOk()
                                  : render::validateSeries(series_).isOk());
  window_->Render();
}

void PlotsPanel::buildFitAccuracy() {
  bars_ = false;
  const FrameRef ref = session_.primary();
  const auto capture = session_.capture(ref.capture);
  const auto result = reestimation_.capture(ref.capture);
  style_.title = tr("Fit accuracy, %1").arg(session_.captureName(ref.capture)).toStdString();
  style_.xAxisTitle = tr("time (s)").toStdString();
  style_.yAxisTitle = tr("mean distance to nearest joint (m)").toStdString();
  if (!capture || !result) {
    note_->setText(tr("Fit accuracy appears once re-estimation has run on this capture."));
    return;
  }
  render::PlotSeries before{.name = tr("sensor skeleton").toStdString(),
                            .colour = render::trackColour(TrackRole::Sensor)};
  render::PlotSeries after{.name = tr("after re-estimation").toStdString(),
                           .colour = render::trackColour(TrackRole::Reestimated)};
  // The threshold is what rejects a frame: the rejected state's red.
  render::PlotSeries threshold{.name = tr("threshold").toStdString(),
                               .colour = render::frameStateColour(FrameStatus::Rejected),
                               .lineWidth = 1.0F};
  const double fps = capture->fps();
  for (std::size_t f = 0; f < result->frames.size(); ++f) {
    const double t = static_cast<double>(f) / fps;
    before.x.push_back(t);
    before.y.push_back(result->frames[f].fitBefore);
    // Rejected frames keep no skeleton: a gap.
    after.x.push_back(t);
    after.y.push_back(
        result->frames[f].status == FrameStatus::Rejected ? kNaN : result->frames[f].fitAfter);
  }
  threshold.x = {0.0, static_cast<double>(result->frames.size() - 1) / fps};
  threshold.y = {reestimation_.threshold(), reestimation_.threshold()};
  series_ = {before, after, threshold};
  style_.markersX = {static_cast<double>(ref.frame) / fps};
  const CaptureReestimationSummary& s = result->summary;
  note_->setText(tr("valid before %1 %, after %2 %, rejected %3 %")
                     .arg(100.0 * s.fractionValidBefore(), 0, 'f', 1)
                     .arg(100.0 * s.fractionValidAfter(), 0, 'f', 1)
                     .arg(100.0 * s.fractionRejected(), 0, 'f', 1));
}

void PlotsPanel::buildFitDistribution() {
  bars_ = false;
  const FrameRef ref = session_.primary();
  const auto capture = session_.capture(ref.capture);
  const auto result = reestimation_.capture(ref.capture);
  style_.title =
      tr("Fit accuracy distribution, %1").arg(session_.captureName(ref.capture)).toStdString();
  style_.xAxisTitle = tr("sensor skeleton's fit: mean distance to nearest joint (m)").toStdString();
  style_.yAxisTitle = tr("frames").toStdString();
  if (!capture || !result) {
    note_->setText(tr("The distribution appears once re-estimation has run on this capture."));
    return;
  }
  std::vector<double> fits;
  fits.reserve(result->frames.size());
  for (const FrameReestimation& frame : result->frames)
    fits.push_back(frame.fitBefore);
  const FitDistribution distribution = describeFits(fits);
  if (distribution.frames() == 0) {
    note_->setText(tr("No frame of this capture has a fit (no person points or no skeleton)."));
    return;
  }
  const double threshold = reestimation_.threshold();
  suggested_ = distribution.suggestedThreshold;
  // About 60 bins over the span of nearly every fit, the threshold and the suggestion.
  const std::vector<double>& sorted = distribution.sortedFits;
  const auto quantile = [&sorted](double share) {
    return sorted[static_cast<std::size_t>(share * static_cast<double>(sorted.size() - 1))];
  };
  const double high = std::max({quantile(0.99), threshold, suggested_});
  const double low = std::min({quantile(0.01), threshold, suggested_});
  const double margin = 0.1 * std::max(high - low, 0.01);
  const double start = std::max(0.0, low - margin);
  const double width = std::max(0.0005, (high + margin - start) / 60.0);
  const auto bins = static_cast<std::size_t>(std::ceil((high + margin - start) / width));
  std::vector<double> counts(bins, 0.0);
  for (const double fit : sorted) {
    const double bin = std::clamp((fit - start) / width, 0.0, static_cast<double>(bins - 1));
    counts[static_cast<std::size_t>(bin)] += 1.0;  // the few beyond either end join the last
  }
  render::PlotSeries histogram{
      .name = tr("frames per %1 mm").arg(1000.0 * width, 0, 'g', 2).toStdString(),
      .colour = render::trackColour(TrackRole::Sensor)};
  for (std::size_t b = 0; b < bins; ++b) {  // a step outline: each bin's count across its width
    const double left = start + static_cast<double>(b) * width;
    histogram.x.insert(histogram.x.end(), {left, left, left + width, left + width});
    histogram.y.insert(histogram.y.end(),
                       {b == 0 ? 0.0 : counts[b - 1], counts[b], counts[b], counts[b]});
  }
  const double most = *std::max_element(counts.begin(), counts.end());
  render::PlotSeries chosen{.name = tr("threshold %1 m").arg(threshold, 0, 'f', 3).toStdString(),
                            .x = {threshold, threshold},
                            .y = {0.0, most},
                            .colour = render::frameStateColour(FrameStatus::Rejected)};
  render::PlotSeries suggestion{
      .name = tr("suggested %1 m").arg(suggested_, 0, 'f', 3).toStdString(),
      .x = {suggested_, suggested_},
      .y = {0.0, most},
      .colour = render::Rgb{90, 90, 90},  // a proposal, not a state: neutral ink
      .lineWidth = 1.5F};
  series_ = {histogram, chosen, suggestion};
  style_.xRange = render::PlotRange{start, start + static_cast<double>(bins) * width};
  note_->setText(
      tr("At %1 m, %2 % of the frames fail. Suggested from this capture's fits: %3 m (median "
         "%4 m + 3 robust sd of %5 m), where %6 % fail. It assumes most frames are good.")
          .arg(threshold, 0, 'f', 3)
          .arg(100.0 * distribution.shareAbove(threshold), 0, 'f', 1)
          .arg(suggested_, 0, 'f', 3)
          .arg(distribution.median, 0, 'f', 3)
          .arg(distribution.robustSpread, 0, 'f', 3)
          .arg(100.0 * distribution.shareAbove(suggested_), 0, 'f', 1));
}

void PlotsPanel::buildFitByJoint() {
  bars_ = true;
  const FrameRef ref = session_.primary();
  const auto capture = session_.capture(ref.capture);
  const auto result = reestimation_.capture(ref.capture);
  const auto clouds = reestimation_.personClouds(ref.capture);
  style_.title = tr("Fit of frame %1 by joint, %2")
                     .arg(ref.frame)
                     .arg(session_.captureName(ref.capture))
                     .toStdString();
  style_.yAxisTitle = tr("share of the fit (m)").toStdString();
  const SkeletonTrack* sensor = capture ? capture->track(TrackRole::Sensor) : nullptr;
  if (!capture || !result || !clouds || !sensor || ref.frame < 0 ||
      ref.frame >= clouds->frameCount() || ref.frame >= sensor->frameCount() ||
      ref.frame >= static_cast<std::int64_t>(result->frames.size())) {
    note_->setText(tr("The breakdown appears once re-estimation has run on this capture."));
    return;
  }
  const FrameReestimation& frame = result->frames[static_cast<std::size_t>(ref.frame)];
  const QString state = reestimation_.frameDetail(ref);
  if (clouds->pointCount(ref.frame) == 0) {
    note_->setText(tr("No person points in this frame (segmentation: %1). %2")
                       .arg(QString::fromUtf8(toString(clouds->outcome(ref.frame))), state));
    return;
  }
  const PointSetView points = pointSetView(*clouds, ref.frame);
  const std::vector<JointFitShare> shares = fitByJoint(
      points, sensor->jointSet(), sensor->positions(ref.frame), sensor->states(ref.frame));
  if (shares.empty()) {
    note_->setText(tr("The sensor skeleton has no usable joint in this frame. %1").arg(state));
    return;
  }
  const auto total = static_cast<double>(points.size);
  render::BarSeries share{.name = tr("its nearest points' distances / all points").toStdString(),
                          .colour = render::trackColour(TrackRole::Sensor)};
  const JointFitShare* largest = &shares.front();
  for (const JointFitShare& joint : shares) {
    barData_.categories.push_back(sensor->jointSet().joint(joint.joint).name);
    share.values.push_back(joint.distanceSum / total);
    if (joint.distanceSum > largest->distanceSum) largest = &joint;
  }
  barData_.series = {share};
  // The person's size says whether the points are the person (floor left in the cluster makes
  // it metres wide).
  Eigen::AlignedBox3f extent;
  for (std::size_t p = 0; p < points.size; ++p) {
    extent.extend(Eigen::Vector3f(points.x[p], points.y[p], points.z[p]));
  }
  const Eigen::Vector3f size = extent.sizes();
  note_->setText(
      tr("Fit %1 m: the sum of the bars (sensor skeleton, nearest joint, %2 person points, "
         "%3 x %4 m). Largest share: %5. %6")
          .arg(frame.fitBefore, 0, 'f', 3)
          .arg(points.size)
          .arg(size.x(), 0, 'f', 2)
          .arg(size.y(), 0, 'f', 2)
          .arg(QString::fromStdString(sensor->jointSet().joint(largest->joint).name), state));
}

void PlotsPanel::buildValidity() {
  bars_ = true;
  style_.title = tr("Frames passing the fit threshold").toStdString();
  style_.yAxisTitle = tr("fraction of frames").toStdString();
  render::BarSeries before{.name = tr("valid before").toStdString()};
  render::BarSeries after{.name = tr("valid after re-estimation").toStdString()};
  render::BarSeries rejected{.name = tr("rejected").toStdString()};
  for (int k = 0; k < session_.captureCount(); ++k) {
    const auto result = reestimation_.capture(k);
    if (!result) continue;
    barData_.categories.push_back(session_.captureName(k).toStdString());
    before.values.push_back(result->summary.fractionValidBefore());
    after.values.push_back(result->summary.fractionValidAfter());
    rejected.values.push_back(result->summary.fractionRejected());
  }
  barData_.series = {before, after, rejected};
  if (barData_.categories.empty()) {
    note_->setText(tr("The fractions appear once re-estimation has run."));
  } else {
    note_->setText(
        tr("The motion-graph paper reports 10 % valid before and 50 % after on its captures."));
  }
}

void PlotsPanel::buildSmoothness() {
  bars_ = true;
  style_.title = tr("Temporal smoothness (lower is smoother)").toStdString();
  style_.yAxisTitle = tr("mean DistMotion(t, t+1) (m)").toStdString();
  if (!smoothness_) {
    note_->setText(smoothnessJob_.running() ? tr("computing smoothness...")
                                            : tr("Smoothness appears once re-estimation has run."));
    return;
  }
  barData_ = *smoothness_;
  note_->setText(
      tr("Mean of DistMotion between consecutive frames, every track of a capture on the frame "
         "pairs all of them define, counted beside its name (the motion-graph paper, "
         "section 4.1)."));
}

void PlotsPanel::computeSmoothness() {
  std::vector<std::shared_ptr<const Capture>> captures;
  std::vector<std::shared_ptr<const SkeletonTrack>> reestimated;
  std::vector<std::string> names;
  for (int k = 0; k < session_.captureCount(); ++k) {
    captures.push_back(session_.capture(k));
    reestimated.push_back(reestimation_.track(k));
    names.push_back(session_.captureName(k).toStdString());
  }
  if (captures.empty()) return;
  SmoothnessOptions options;
  options.window = parameters_.intValue(QString::fromLatin1(parameter_keys::kSimilarityWindow));
  options.features = parameters_.features();
  smoothnessJob_.start([this, captures, reestimated, names,
                        options](const ProgressReporter& progress) -> std::function<void()> {
    auto chart = std::make_shared<render::BarChartData>();
    render::BarSeries sensor{.name = "Kinect (sensor)"};
    render::BarSeries holt{.name = "Holt filter"};
    render::BarSeries proposed{.name = "re-estimated"};
    render::BarSeries truth{.name = "ground truth"};
    for (std::size_t k = 0; k < captures.size() && !progress.cancelled(); ++k) {
      progress.report(static_cast<double>(k) / static_cast<double>(captures.size()),
                      "smoothness of " + names[k]);
      const SkeletonTrack* raw = captures[k]->track(TrackRole::Sensor);
      std::optional<SkeletonTrack> filtered;
      if (raw != nullptr) {
        Result<SkeletonTrack> track = HoltJointFilter{}.run(*raw);
        if (track) filtered = std::move(track).value();
      }
      // Every track on the frame pairs all of them define, as the paper's figure compares them.
      const SkeletonTrack* tracks[] = {raw, filtered ? &*filtered : nullptr, reestimated[k].get(),
                                       captures[k]->track(TrackRole::GroundTruth)};
      const auto results = smoothnessOnCommonPairs(tracks, options);
      std::int64_t pairs = 0;
      std::array<double, 4> means{kNaN, kNaN, kNaN, kNaN};
      for (std::size_t r = 0; r < results.size(); ++r) {
        if (!results[r]) continue;
        means[r] = results[r]->meanDistMotion;
        pairs = results[r]->terms;
      }
      chart->categories.push_back(names[k] + " (" + std::to_string(pairs) + " pairs)");
      sensor.values.push_back(means[0]);
      holt.values.push_back(means[1]);
      proposed.values.push_back(means[2]);
      truth.values.push_back(means[3]);
    }
    chart->series = {sensor, holt, proposed, truth};
    // A method no capture has (no truth on real captures) is left out of the chart.
    std::erase_if(chart->series, [](const render::BarSeries& s) {
      return std::none_of(s.values.begin(), s.values.end(),
                          [](double v) { return std::isfinite(v); });
    });
    return [this, chart] {
      smoothness_ = chart;
      if (plot() == Plot::Smoothness) redraw();
    };
  });
}

QString PlotsPanel::note() const {
  return note_->text();
}

const SkeletonTrack* PlotsPanel::primaryTrack() const {
  const auto capture = session_.capture(session_.primary().capture);
  if (!capture || capture->tracks().empty()) return nullptr;
  const SkeletonTrack* sensor = capture->track(TrackRole::Sensor);
  return sensor != nullptr ? sensor : &capture->tracks().front();
}

const PoseFeatures* PlotsPanel::primaryFeatures() {
  const auto capture = session_.capture(session_.primary().capture);
  const FeatureSpec& spec = parameters_.features();
  if (features_.capture != capture || !(features_.spec == spec)) {
    features_ = {.capture = capture, .spec = spec};
    if (const SkeletonTrack* track = primaryTrack()) {
      Result<PoseFeatures> extracted = PoseFeatures::extract(*track, spec);
      if (extracted) {
        features_.features = std::move(extracted).value();
      } else {
        features_.problem = QString::fromStdString(extracted.status().describe());
      }
    }
  }
  return features_.features ? &*features_.features : nullptr;
}

void PlotsPanel::buildTrackingState() {
  bars_ = false;
  const FrameRef ref = session_.primary();
  const auto capture = session_.capture(ref.capture);
  style_.title = tr("Tracking state, %1").arg(session_.captureName(ref.capture)).toStdString();
  style_.xAxisTitle = tr("time (s)").toStdString();
  style_.yAxisTitle = tr("share of joints").toStdString();
  // A little room above 1 and below 0: an all-tracked stretch must not hide in the frame.
  style_.yRange = render::PlotRange{-0.04, 1.04};
  const SkeletonTrack* track = primaryTrack();
  if (!capture || track == nullptr) {
    note_->setText(tr("The tracking state appears for a capture with a skeleton track."));
    return;
  }
  series_ = trackingStateSeries(*track, capture->fps());
  style_.markersX = {static_cast<double>(ref.frame) / capture->fps()};
  const TrackingStatistics stats = track->statistics();
  const double samples = static_cast<double>(
      std::max<std::int64_t>(1, stats.tracked + stats.inferred + stats.notTracked));
  note_->setText(tr("%1: %2 % of joint samples tracked, %3 % inferred; %4 of %5 frames fully "
                    "tracked")
                     .arg(QString::fromStdString(track->name()))
                     .arg(100.0 * stats.trackedFraction(), 0, 'f', 1)
                     .arg(100.0 * static_cast<double>(stats.inferred) / samples, 0, 'f', 1)
                     .arg(stats.framesFullyTracked)
                     .arg(stats.frames));
}

void PlotsPanel::buildDistMotionToFrame() {
  bars_ = false;
  const FrameRef ref = session_.primary();
  const auto capture = session_.capture(ref.capture);
  const int window = parameters_.intValue(QString::fromLatin1(parameter_keys::kSimilarityWindow));
  style_.title = tr("DistMotion to frame %1, %2")
                     .arg(ref.frame)
                     .arg(session_.captureName(ref.capture))
                     .toStdString();
  style_.xAxisTitle = tr("time (s)").toStdString();
  style_.yAxisTitle = tr("DistMotion (m)").toStdString();
  const PoseFeatures* features = primaryFeatures();
  if (!capture || features == nullptr) {
    note_->setText(features_.problem.isEmpty()
                       ? tr("DistMotion appears for a capture with a skeleton track.")
                       : features_.problem);
    return;
  }
  series_ = {distMotionToFrameSeries(*features, ref.frame, window, capture->fps())};
  style_.markersX = {static_cast<double>(ref.frame) / capture->fps()};
  if (!distMotionDefined(*features, ref.frame, *features, ref.frame, window)) {
    note_->setText(tr("DistMotion is not defined at frame %1: its window (frames %2 to %3) leaves "
                      "the clip or holds frames without a skeleton. Step a few frames on.")
                       .arg(ref.frame)
                       .arg(ref.frame + 1 - window)
                       .arg(ref.frame + window));
    return;
  }
  note_->setText(tr("Low values are frames that move like the current one (window N = %1); "
                    "the valleys are where a loop or a transition could join.")
                     .arg(window));
}

void PlotsPanel::buildRepetition() {
  bars_ = false;
  const FrameRef ref = session_.primary();
  const auto capture = session_.capture(ref.capture);
  style_.title = tr("Repetition profile, %1").arg(session_.captureName(ref.capture)).toStdString();
  style_.xAxisTitle = tr("lag (s)").toStdString();
  style_.yAxisTitle = tr("mean DistMotion(p, p + lag) (m)").toStdString();
  const PoseFeatures* features = primaryFeatures();
  if (!capture || features == nullptr) {
    note_->setText(features_.problem.isEmpty()
                       ? tr("The repetition profile appears for a capture with a skeleton track.")
                       : features_.problem);
    return;
  }
  const ProfileKey wanted = wantedProfile();
  const double minLoop = wanted.minLoopSeconds;
  if (!(profile_.key == wanted)) {
    if (!(profileRunning_ && *profileRunning_ == wanted)) computeLagProfile(wanted);
    note_->setText(tr("computing the repetition profile..."));
    return;
  }
  if (!profile_.profile) {
    note_->setText(profile_.problem);
    return;
  }
  series_ = {lagProfileSeries(*profile_.profile, capture->fps())};
  if (profile_.profile->periodFrames > 0) {
    const double period = static_cast<double>(profile_.profile->periodFrames) / capture->fps();
    style_.markersX = {period};
    note_->setText(tr("Period %1 frames (%2 s): the first strong minimum at or beyond the "
                      "minimum loop of %3 s, marked; the repetition rule takes its loop there.")
                       .arg(profile_.profile->periodFrames)
                       .arg(period, 0, 'f', 2)
                       .arg(minLoop, 0, 'f', 2));
  } else {
    note_->setText(tr("No repetition between %1 s and %2 s: the profile has no strong minimum.")
                       .arg(minLoop, 0, 'f', 2)
                       .arg(wanted.maxPeriodSeconds, 0, 'f', 0));
  }
}

PlotsPanel::ProfileKey PlotsPanel::wantedProfile() const {
  return {
      .capture = session_.capture(session_.primary().capture),
      .spec = parameters_.features(),
      .window = parameters_.intValue(QString::fromLatin1(parameter_keys::kSimilarityWindow)),
      .minLoopSeconds = parameters_.value(QString::fromLatin1(parameter_keys::kSelfLoopMinSeconds)),
      .maxPeriodSeconds = parameters_.maxPeriodSeconds(),
      .threshold = parameters_.value(QString::fromLatin1(parameter_keys::kSelfLoopThreshold))};
}

void PlotsPanel::computeLagProfile(const ProfileKey& key) {
  const PoseFeatures* features = primaryFeatures();
  if (!key.capture || features == nullptr) return;
  SelfLoopOptions options;
  options.window = key.window;
  options.minLoopSeconds = key.minLoopSeconds;
  options.maxPeriodSeconds = key.maxPeriodSeconds;
  options.threshold = key.threshold;
  auto clip = std::make_shared<const PoseFeatures>(*features);
  const double fps = key.capture->fps();
  profileRunning_ = key;
  profileJob_.start(
      [this, clip, fps, options, key](const ProgressReporter& progress) -> std::function<void()> {
        Result<LagProfile> computed = segue::computeLagProfile(*clip, fps, options, progress);
        return [this, computed = std::move(computed), key]() mutable {
          profileRunning_.reset();
          profile_ = {.key = key};
          if (computed) {
            profile_.profile = std::move(computed).value();
          } else {
            profile_.problem = QString::fromStdString(computed.status().describe());
          }
          if (plot() == Plot::Repetition) redraw();
        };
      });
}

bool PlotsPanel::exportTo(const QString& file, QString* error) const {
  const Status written = bars_ ? render::writeBarChart(barData_, style_, file.toStdString())
                               : render::writeLinePlot(series_, style_, file.toStdString());
  if (!written && error != nullptr) *error = QString::fromStdString(written.describe());
  return written.isOk();
}

void PlotsPanel::chooseExport() {
  const QString file = QFileDialog::getSaveFileName(
      this, tr("Export plot"), QStringLiteral("plot.svg"), tr("Figures (*.png *.svg *.pdf)"));
  if (file.isEmpty()) return;
  QString error;
  if (!exportTo(file, &error)) QMessageBox::warning(this, tr("Export failed"), error);
}

}  // namespace segue::app
