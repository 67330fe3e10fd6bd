#pragma once
// Every pipeline threshold as a slider with a spin box. A change is applied at once (the
// panels that depend on it recompute in the background after a short pause, cancelling a
// computation still running), can be undone, and the running computation shows its progress
// here with a cancel button.

#include <QCheckBox>
#include <QWidget>

#include <map>

#include "session/PipelineParameters.h"

class QAction;
class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QSlider;
class QToolButton;
class QUndoStack;

namespace segue::app {

class JobSlot;
class ProgressIndicator;

class ParametersPanel : public QWidget {
  Q_OBJECT

 public:
  ParametersPanel(PipelineParameters& parameters, QUndoStack& undo, QWidget* parent = nullptr);

  // Shows every parameter's current value (after a session was loaded).
  void refresh();
  // Takes what is typed into any box and not yet confirmed with Enter (before a save).
  void commitTypedValues();
  // Shows the progress of `job` and lets the user cancel it.
  void watch(JobSlot& job);
  // A warning about the parameters' effect (rich text, links allowed), shown until replaced;
  // empty hides it.
  void setNotice(const QString& text);
  QString notice() const;

  QSlider* slider(const QString& key) const;
  QDoubleSpinBox* spinBox(const QString& key) const;
  // The feature-point menu's action for a landmark (e.g. "HandLeft") or frame ("root",
  // "camera"); null when there is none.
  QAction* featureAction(const QString& name) const;

 signals:
  void noticeLinkActivated(const QString& link);

 private:
  struct Row {
    QSlider* slider = nullptr;
    QDoubleSpinBox* spin = nullptr;
  };
  void showValue(const QString& key, double value);
  void buildFeatureRow(QGridLayout& grid, int line);
  void showFeatures();
  void editFeatures();
  void edit(const QString& key, double value);
  int sliderPosition(const ParameterSpec& spec, double value) const;
  double sliderValue(const ParameterSpec& spec, int position) const;

  PipelineParameters& parameters_;
  QUndoStack& undo_;
  std::map<QString, Row> rows_;
  QToolButton* featureButton_ = nullptr;
  QCheckBox* refineBox_ = nullptr;
  std::map<QString, QAction*> featureActions_;
  ProgressIndicator* progress_ = nullptr;
  QLabel* jobLabel_ = nullptr;
  QLabel* notice_ = nullptr;
  QToolButton* cancel_ = nullptr;
};

}  // namespace segue::app
