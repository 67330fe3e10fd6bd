#pragma once
// The tunable thresholds of the pipeline, with their ranges and the paper's defaults, shared by
// the parameters panel (which edits them) and the panels that recompute from them. Values are
// kept in the session's ParameterSet so that saving the session keeps them.

#include <QObject>
#include <QString>

#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SelfLoop.h"

namespace segue {
class ParameterSet;
}

namespace segue::app {

struct ParameterSpec {
  QString key;      // as stored in the session: "similarity.window"
  QString label;    // as shown: "DistMotion window N"
  QString unit;     // "frames", "m", "s"
  QString tooltip;  // what it does and where its default comes from
  double minimum = 0.0;
  double maximum = 1.0;
  double step = 0.01;
  double defaultValue = 0.0;
  int decimals = 2;  // 0: an integer parameter
};

class PipelineParameters : public QObject {
  Q_OBJECT

 public:
  explicit PipelineParameters(QObject* parent = nullptr);

  const std::vector<ParameterSpec>& specs() const { return specs_; }
  const ParameterSpec* spec(const QString& key) const;
  double value(const QString& key) const;
  int intValue(const QString& key) const;
  // Clamped to the spec's range; emits changed() when the value moves.
  void setValue(const QString& key, double value);

  // DistPose's feature points (the motion-graph paper §3.2: head, hands and feet, hip-relative). A
  // change emits changed(kFeaturesKey, 0).
  static inline const QString kFeaturesKey = QStringLiteral("similarity.features");
  const FeatureSpec& features() const { return features_; }
  void setFeatures(const FeatureSpec& features);

  // Re-estimation refined by a body fit (segue/fitting/ReestimationRefinement.h). A change emits
  // changed(kRefineKey, 0 or 1).
  static inline const QString kRefineKey = QStringLiteral("fit.refine");
  bool refine() const { return refine_; }
  void setRefine(bool refine);

  // Kept from the session without a control of their own, so that the workbench builds the
  // graph `segue graph` builds from the same session file.
  SelfLoopRule selfLoopRule() const { return selfLoopRule_; }
  double maxPeriodSeconds() const { return maxPeriodSeconds_; }

  // From and to a session's parameters (unknown keys are left alone; missing ones default).
  // Feature points a session names wrongly keep the defaults; problems() says why.
  void load(const ParameterSet& parameters);
  void store(ParameterSet& parameters) const;
  const QString& problems() const { return problems_; }

 signals:
  void changed(const QString& key, double value);

 private:
  std::vector<ParameterSpec> specs_;
  bool refine_ = false;
  std::vector<double> values_;
  FeatureSpec features_;
  SelfLoopRule selfLoopRule_ = SelfLoopOptions{}.rule;
  double maxPeriodSeconds_ = parameter_defaults::kSelfLoopMaxPeriodSeconds;
  QString problems_;
};

}  // namespace segue::app
