#include "session/ParametersPanel.h"

#include <QActionGroup>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMenu>
#include <QMouseEvent>
#include <QSignalBlocker>
#include <QSlider>
#include <QToolButton>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <optional>

#include "runtime/JobSlot.h"
#include "runtime/ProgressIndicator.h"

namespace segue::app {

namespace {

// A slider whose drag with Shift held moves one step per kFinePixels, from where the drag
// began, so that a threshold can be set finely without typing.
class FineSlider : public QSlider {
 public:
  static constexpr int kFinePixels = 8;
  using QSlider::QSlider;

 protected:
  void mousePressEvent(QMouseEvent* event) override {
    if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier)) {
      fineFrom_ = event->pos().x();
      fineValue_ = value();
      setSliderDown(true);
      event->accept();
      return;
    }
    QSlider::mousePressEvent(event);
  }
  void mouseMoveEvent(QMouseEvent* event) override {
    if (fineFrom_) {
      setValue(fineValue_ + (event->pos().x() - *fineFrom_) / kFinePixels * singleStep());
      event->accept();
      return;
    }
    QSlider::mouseMoveEvent(event);
  }
  void mouseReleaseEvent(QMouseEvent* event) override {
    if (fineFrom_) {
      fineFrom_.reset();
      setSliderDown(false);
      event->accept();
      return;
    }
    QSlider::mouseReleaseEvent(event);
  }

 private:
  std::optional<int> fineFrom_;
  int fineValue_ = 0;
};

// Ranges that span decades (a threshold of 0.01 to 3 m) move on a log scale, so that the small
// values the papers use get as much of the slider as the large ones.
bool logScaled(const ParameterSpec& spec) {
  return spec.minimum > 0.0 && spec.maximum / spec.minimum >= 50.0;
}
constexpr int kLogPositions = 1000;

// Return in a parameter box confirms the value and gives the keyboard back to the window, so
// that Left and Right step frames again.
class ReturnGivesBackFocus : public QObject {
 public:
  using QObject::QObject;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() == QEvent::KeyPress) {
      const int key = static_cast<QKeyEvent*>(event)->key();
      auto* spin = qobject_cast<QAbstractSpinBox*>(watched);
      if (spin != nullptr && (key == Qt::Key_Return || key == Qt::Key_Enter)) {
        spin->interpretText();
        spin->clearFocus();
        return true;
      }
    }
    return QObject::eventFilter(watched, event);
  }
};

// One parameter edit; consecutive edits of the same parameter (a slider drag) merge into one.
class ParameterChange : public QUndoCommand {
 public:
  ParameterChange(PipelineParameters& parameters, QString key, double before, double after)
      : parameters_(parameters), key_(std::move(key)), before_(before), after_(after) {
    const ParameterSpec* spec = parameters_.spec(key_);
    setText(QObject::tr("change %1").arg(spec != nullptr ? spec->label : key_));
  }
  int id() const override { return 1; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* change = dynamic_cast<const ParameterChange*>(other);
    if (change == nullptr || change->key_ != key_) return false;
    after_ = change->after_;
    return true;
  }
  void undo() override { parameters_.setValue(key_, before_); }
  void redo() override { parameters_.setValue(key_, after_); }

 private:
  PipelineParameters& parameters_;
  QString key_;
  double before_;
  double after_;
};

// Refinement switched on or off.
class RefineChange : public QUndoCommand {
 public:
  RefineChange(PipelineParameters& parameters, bool after)
      : parameters_(parameters), after_(after) {
    setText(after ? QObject::tr("refine by a body fit")
                  : QObject::tr("stop refining by a body fit"));
  }
  void undo() override { parameters_.setRefine(!after_); }
  void redo() override { parameters_.setRefine(after_); }

 private:
  PipelineParameters& parameters_;
  bool after_;
};

// One change of the feature points.
class FeatureChange : public QUndoCommand {
 public:
  FeatureChange(PipelineParameters& parameters, FeatureSpec before, FeatureSpec after)
      : parameters_(parameters), before_(std::move(before)), after_(std::move(after)) {
    setText(QObject::tr("change feature points"));
  }
  void undo() override { parameters_.setFeatures(before_); }
  void redo() override { parameters_.setFeatures(after_); }

 private:
  PipelineParameters& parameters_;
  FeatureSpec before_;
  FeatureSpec after_;
};

// The landmarks offered, in body order (every Kinect v1 and v2 joint set has these).
const Anatomy kOfferedLandmarks[] = {
    Anatomy::Head,       Anatomy::SpineShoulder, Anatomy::SpineMid,  Anatomy::ShoulderLeft,
    Anatomy::ElbowLeft,  Anatomy::WristLeft,     Anatomy::HandLeft,  Anatomy::ShoulderRight,
    Anatomy::ElbowRight, Anatomy::WristRight,    Anatomy::HandRight, Anatomy::HipLeft,
    Anatomy::KneeLeft,   Anatomy::AnkleLeft,     Anatomy::FootLeft,  Anatomy::HipRight,
    Anatomy::KneeRight,  Anatomy::AnkleRight,    Anatomy::FootRight};

}  // namespace

ParametersPanel::ParametersPanel(PipelineParameters& parameters, QUndoStack& undo, QWidget* parent)
    : QWidget(parent), parameters_(parameters), undo_(undo) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  // A warning stands above the rows, where a panel that scrolls still shows it.
  notice_ = new QLabel(this);
  notice_->setObjectName(QStringLiteral("parametersNotice"));
  notice_->setWordWrap(true);
  notice_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  notice_->setStyleSheet(QStringLiteral("color: #a35200;"));
  notice_->setTextInteractionFlags(Qt::LinksAccessibleByMouse | Qt::LinksAccessibleByKeyboard);
  notice_->hide();
  layout->addWidget(notice_);
  connect(notice_, &QLabel::linkActivated, this, &ParametersPanel::noticeLinkActivated);
  auto* grid = new QGridLayout;
  int line = 0;
  auto* returnFilter = new ReturnGivesBackFocus(this);
  for (const ParameterSpec& spec : parameters_.specs()) {
    auto* label = new QLabel(spec.label, this);
    label->setToolTip(spec.tooltip);
    auto* slider = new FineSlider(Qt::Horizontal, this);
    slider->setMinimumWidth(70);
    slider->setObjectName(spec.key + QStringLiteral(".slider"));
    slider->setRange(0, sliderPosition(spec, spec.maximum));
    slider->setPageStep(std::max(1, slider->maximum() / 10));
    if (logScaled(spec)) slider->setSingleStep(kLogPositions / 200);  // 0.5 % of the range
    slider->setToolTip(spec.tooltip + tr("<br>Shift+drag: fine steps; arrow keys: one step%1.")
                                          .arg(logScaled(spec) ? tr("; log scale") : QString()));
    auto* spin = new QDoubleSpinBox(this);
    spin->setObjectName(spec.key + QStringLiteral(".spin"));
    spin->setRange(spec.minimum, spec.maximum);
    spin->setSingleStep(spec.step);
    spin->setDecimals(spec.decimals);
    spin->setSuffix(QStringLiteral(" ") + spec.unit);
    spin->setKeyboardTracking(false);
    spin->setToolTip(spec.tooltip);
    spin->installEventFilter(returnFilter);
    grid->addWidget(label, line, 0);
    grid->addWidget(slider, line, 1);
    grid->addWidget(spin, line, 2);
    ++line;
    rows_[spec.key] = {.slider = slider, .spin = spin};
    const QString key = spec.key;
    connect(slider, &QSlider::valueChanged, this, [this, key](int position) {
      edit(key, sliderValue(*parameters_.spec(key), position));
    });
    connect(spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this, key](double value) { edit(key, value); });
    showValue(key, parameters_.value(key));
  }
  buildFeatureRow(*grid, line);
  ++line;
  refineBox_ = new QCheckBox(tr("Refine by a body fit"), this);
  refineBox_->setObjectName(QStringLiteral("fit.refine.check"));
  refineBox_->setToolTip(
      tr("After exemplar re-estimation, fit an articulated body to every frame it re-estimated "
         "or rejected, and keep the fits that explain the points (docs/fitting.md). Off: the "
         "paper's method alone."));
  refineBox_->setChecked(parameters_.refine());
  grid->addWidget(refineBox_, line, 0, 1, 3);
  connect(refineBox_, &QCheckBox::toggled, this, [this](bool on) {
    if (on != parameters_.refine()) undo_.push(new RefineChange(parameters_, on));
  });
  grid->setColumnStretch(1, 1);
  layout->addLayout(grid);

  // What is being recomputed, on its own line: long messages must not widen the panel.
  jobLabel_ = new QLabel(this);
  jobLabel_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  layout->addWidget(jobLabel_);
  auto* jobRow = new QHBoxLayout;
  progress_ = new ProgressIndicator(this);
  progress_->setTextVisible(false);
  cancel_ = new QToolButton(this);
  cancel_->setText(tr("Cancel"));
  cancel_->setEnabled(false);
  jobRow->addWidget(progress_, 1);
  jobRow->addWidget(cancel_);
  layout->addLayout(jobRow);
  layout->addStretch(1);
  jobLabel_->setText(tr("idle"));

  connect(&parameters_, &PipelineParameters::changed, this, &ParametersPanel::showValue);
  connect(&parameters_, &PipelineParameters::changed, this, [this](const QString& key) {
    if (key == PipelineParameters::kFeaturesKey) showFeatures();
    if (key == PipelineParameters::kRefineKey) {
      const QSignalBlocker quiet(refineBox_);
      refineBox_->setChecked(parameters_.refine());
    }
  });
}

void ParametersPanel::setNotice(const QString& text) {
  notice_->setText(text);
  notice_->setVisible(!text.isEmpty());
}

QString ParametersPanel::notice() const {
  return notice_->text();
}

void ParametersPanel::buildFeatureRow(QGridLayout& grid, int line) {
  const QString tooltip =
      tr("The joints DistPose compares (the motion-graph paper eq. 2; default head, hands and "
         "feet), and "
         "whether they are taken relative to the hip centre or in the camera frame.");
  auto* label = new QLabel(tr("Feature points"), this);
  label->setToolTip(tooltip);
  featureButton_ = new QToolButton(this);
  featureButton_->setObjectName(QStringLiteral("similarity.features.button"));
  featureButton_->setPopupMode(QToolButton::InstantPopup);
  featureButton_->setToolButtonStyle(Qt::ToolButtonTextOnly);
  featureButton_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  featureButton_->setToolTip(tooltip);
  auto* menu = new QMenu(featureButton_);
  for (const Anatomy landmark : kOfferedLandmarks) {
    const QString name = QString::fromLatin1(toString(landmark));
    QAction* action = menu->addAction(name);
    action->setCheckable(true);
    featureActions_[name] = action;
    connect(action, &QAction::triggered, this, &ParametersPanel::editFeatures);
  }
  menu->addSeparator();
  auto* frames = new QActionGroup(menu);
  for (const auto& [name, text] :
       {std::pair{QStringLiteral("root"), tr("Relative to the hip centre")},
        std::pair{QStringLiteral("camera"), tr("In the camera frame")}}) {
    QAction* action = menu->addAction(text);
    action->setCheckable(true);
    frames->addAction(action);
    featureActions_[name] = action;
    connect(action, &QAction::triggered, this, &ParametersPanel::editFeatures);
  }
  menu->addSeparator();
  QAction* defaults = menu->addAction(tr("Paper's default (head, hands, feet)"));
  connect(defaults, &QAction::triggered, this, [this] {
    const FeatureSpec before = parameters_.features();
    if (!(before == FeatureSpec{})) {
      undo_.push(new FeatureChange(parameters_, before, FeatureSpec{}));
    }
  });
  featureButton_->setMenu(menu);
  grid.addWidget(label, line, 0);
  grid.addWidget(featureButton_, line, 1, 1, 2);
  showFeatures();
}

QAction* ParametersPanel::featureAction(const QString& name) const {
  const auto it = featureActions_.find(name);
  return it == featureActions_.end() ? nullptr : it->second;
}

void ParametersPanel::showFeatures() {
  const FeatureSpec& spec = parameters_.features();
  for (auto& [name, action] : featureActions_) {
    const QSignalBlocker block(action);
    if (name == QStringLiteral("root")) {
      action->setChecked(spec.frame == FeatureFrame::RootRelative);
    } else if (name == QStringLiteral("camera")) {
      action->setChecked(spec.frame == FeatureFrame::Camera);
    } else {
      const auto landmark = anatomyFromString(name.toStdString());
      action->setChecked(landmark && std::find(spec.joints.begin(), spec.joints.end(), *landmark) !=
                                         spec.joints.end());
    }
  }
  QStringList names;
  for (const Anatomy landmark : spec.joints)
    names << QString::fromLatin1(toString(landmark));
  const QString frame =
      spec.frame == FeatureFrame::RootRelative ? tr("hip-relative") : tr("camera frame");
  // The count fits any panel width; the names are in the tooltip and the menu.
  const QString count = names.size() == 1 ? tr("1 joint") : tr("%1 joints").arg(names.size());
  QString text = spec.joints == FeatureSpec::defaultJoints() ? tr("head, hands, feet") : count;
  if (spec.frame == FeatureFrame::Camera) text += tr(" · camera");
  featureButton_->setText(text);
  featureButton_->setToolTip(tr("DistPose compares %1 (%2). Click to choose.")
                                 .arg(names.join(QStringLiteral(", ")), frame));
}

// The menu's ticks as a feature set; at least one landmark stays ticked.
void ParametersPanel::editFeatures() {
  FeatureSpec after;
  after.joints.clear();
  for (const Anatomy landmark : kOfferedLandmarks) {
    const QAction* action = featureAction(QString::fromLatin1(toString(landmark)));
    if (action != nullptr && action->isChecked()) after.joints.push_back(landmark);
  }
  const QAction* camera = featureAction(QStringLiteral("camera"));
  after.frame =
      camera != nullptr && camera->isChecked() ? FeatureFrame::Camera : FeatureFrame::RootRelative;
  const FeatureSpec before = parameters_.features();
  if (after.joints.empty() || after == before) {
    showFeatures();  // back to the ticks of the current set
    return;
  }
  undo_.push(new FeatureChange(parameters_, before, after));  // redo() applies it
}

int ParametersPanel::sliderPosition(const ParameterSpec& spec, double value) const {
  if (logScaled(spec)) {
    const double share = std::log(std::max(value, spec.minimum) / spec.minimum) /
                         std::log(spec.maximum / spec.minimum);
    return static_cast<int>(std::lround(std::clamp(share, 0.0, 1.0) * kLogPositions));
  }
  return static_cast<int>(std::lround((value - spec.minimum) / spec.step));
}

double ParametersPanel::sliderValue(const ParameterSpec& spec, int position) const {
  if (logScaled(spec)) {
    const double value =
        spec.minimum * std::pow(spec.maximum / spec.minimum, position / double{kLogPositions});
    // On the parameter's own step, as the box shows it.
    return std::clamp(spec.minimum + std::round((value - spec.minimum) / spec.step) * spec.step,
                      spec.minimum, spec.maximum);
  }
  return spec.minimum + position * spec.step;
}

QSlider* ParametersPanel::slider(const QString& key) const {
  const auto it = rows_.find(key);
  return it == rows_.end() ? nullptr : it->second.slider;
}

QDoubleSpinBox* ParametersPanel::spinBox(const QString& key) const {
  const auto it = rows_.find(key);
  return it == rows_.end() ? nullptr : it->second.spin;
}

void ParametersPanel::edit(const QString& key, double value) {
  const double before = parameters_.value(key);
  if (std::abs(before - value) < 1e-12) return;
  undo_.push(new ParameterChange(parameters_, key, before, value));  // redo() applies it
}

void ParametersPanel::showValue(const QString& key, double value) {
  const auto it = rows_.find(key);
  if (it == rows_.end()) return;
  const ParameterSpec& spec = *parameters_.spec(key);
  const QSignalBlocker blockSlider(it->second.slider);
  const QSignalBlocker blockSpin(it->second.spin);
  it->second.slider->setValue(sliderPosition(spec, value));
  it->second.spin->setValue(value);
}

void ParametersPanel::commitTypedValues() {
  for (const auto& [key, row] : rows_)
    row.spin->interpretText();
}

void ParametersPanel::refresh() {
  for (const ParameterSpec& spec : parameters_.specs())
    showValue(spec.key, parameters_.value(spec.key));
  showFeatures();
  const QSignalBlocker quiet(refineBox_);
  refineBox_->setChecked(parameters_.refine());
}

void ParametersPanel::watch(JobSlot& job) {
  connect(&job, &JobSlot::started, this, [this, &job](const QString& name) {
    jobLabel_->setText(tr("computing %1").arg(name));
    progress_->setValue(0);
    cancel_->setEnabled(true);
    cancel_->disconnect();
    connect(cancel_, &QToolButton::clicked, &job, &JobSlot::cancel);
  });
  connect(&job, &JobSlot::progress, this, [this](double fraction, const QString& message) {
    progress_->setValue(static_cast<int>(fraction * 1000.0));
    jobLabel_->setText(message);
  });
  connect(&job, &JobSlot::finished, this, [this](const QString& name) {
    progress_->setValue(1000);
    jobLabel_->setText(tr("%1 up to date").arg(name));
    cancel_->setEnabled(false);
  });
  connect(&job, &JobSlot::cancelled, this, [this, &job](const QString& name) {
    if (job.running()) return;  // superseded by a newer run, which reports itself
    jobLabel_->setText(tr("%1 cancelled").arg(name));
    cancel_->setEnabled(false);
  });
}

}  // namespace segue::app
