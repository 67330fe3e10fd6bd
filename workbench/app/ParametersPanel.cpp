#include "ParametersPanel.h"

#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QToolButton>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>

#include <cmath>

#include "JobSlot.h"
#include "ProgressIndicator.h"

namespace segue::app {

namespace {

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

}  // namespace

ParametersPanel::ParametersPanel(PipelineParameters& parameters, QUndoStack& undo, QWidget* parent)
    : QWidget(parent), parameters_(parameters), undo_(undo) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  auto* grid = new QGridLayout;
  int line = 0;
  for (const ParameterSpec& spec : parameters_.specs()) {
    auto* label = new QLabel(spec.label, this);
    label->setToolTip(spec.tooltip);
    auto* slider = new QSlider(Qt::Horizontal, this);
    slider->setMinimumWidth(60);
    slider->setObjectName(spec.key + QStringLiteral(".slider"));
    slider->setRange(0, sliderPosition(spec, spec.maximum));
    slider->setToolTip(spec.tooltip);
    auto* spin = new QDoubleSpinBox(this);
    spin->setObjectName(spec.key + QStringLiteral(".spin"));
    spin->setRange(spec.minimum, spec.maximum);
    spin->setSingleStep(spec.step);
    spin->setDecimals(spec.decimals);
    spin->setSuffix(QStringLiteral(" ") + spec.unit);
    spin->setKeyboardTracking(false);
    spin->setToolTip(spec.tooltip);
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
}

int ParametersPanel::sliderPosition(const ParameterSpec& spec, double value) const {
  return static_cast<int>(std::lround((value - spec.minimum) / spec.step));
}

double ParametersPanel::sliderValue(const ParameterSpec& spec, int position) const {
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

void ParametersPanel::refresh() {
  for (const ParameterSpec& spec : parameters_.specs())
    showValue(spec.key, parameters_.value(spec.key));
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
