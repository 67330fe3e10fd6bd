#pragma once
// Plots of the analysis, drawn with the same chart code as exported figures: the per-frame fit
// accuracy of the main view's capture (sensor against re-estimated, with the threshold and the
// current frame), the valid / re-estimated / rejected fractions per capture, and the smoothness
// comparison of the motion-graph paper Fig. 4 (sensor, Holt filter, re-estimated, ground truth);
// and, for any skeleton track with or without depth, its tracking state over time, its repetition
// profile (the lag profile the self-loop rule reads, the period marked) and the DistMotion of every
// frame to the current one; and the distribution of the fits with the threshold and one suggested
// from the capture's own fits (which the user can take), and what the current frame's fit is made
// of, joint by joint. The capture's markers (MSRC-12 action
// points) stand on every time axis. Each can be exported as PNG, SVG or PDF.

#include <QWidget>

#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <vtkNew.h>

#include "runtime/JobSlot.h"
#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/render/Plot.h"
#include "session/PipelineParameters.h"
#include "session/SessionController.h"

class QComboBox;
class QLabel;
class QToolButton;
class QVTKOpenGLNativeWidget;
class vtkChartXY;
class vtkContextView;
class vtkGenericOpenGLRenderWindow;

namespace segue::app {

class ReestimationController;

class PlotsPanel : public QWidget {
  Q_OBJECT

 public:
  // The first three need depth frames (re-estimation); the rest apply to any skeleton track.
  enum class Plot {
    FitAccuracy = 0,
    Validity = 1,
    Smoothness = 2,
    TrackingState = 3,
    Repetition = 4,
    DistMotionToFrame = 5,
    FitDistribution = 6,
    FitByJoint = 7
  };

  PlotsPanel(SessionController& session, ReestimationController& reestimation,
             const PipelineParameters& parameters, QWidget* parent = nullptr);

  ~PlotsPanel() override;

  // Asks for a file and exports the plot shown (.png/.svg/.pdf).
  void chooseExport();

  void setPlot(Plot plot);
  Plot plot() const;
  JobSlot& job() { return smoothnessJob_; }
  bool settled() const { return !smoothnessJob_.running() && !profileJob_.running(); }

  // What is drawn now (also what export writes).
  bool isBarChart() const { return bars_; }
  const std::vector<render::PlotSeries>& lineSeries() const { return series_; }
  const render::BarChartData& barData() const { return barData_; }
  const render::PlotStyle& style() const { return style_; }
  // The line under the plot choice: what the plot shows, or why it shows nothing.
  QString note() const;
  bool exportTo(const QString& file, QString* error) const;
  // The time a point of the plot's widget stands for on a time axis (fit accuracy, tracking
  // state, DistMotion to the frame); nullopt off the axis or on another plot.
  std::optional<double> timeAt(QPoint widgetPoint) const;
  QWidget* chartWidget() const;

  // The threshold the fit distribution suggests for the main view's capture (NaN before
  // re-estimation has run or without fits).
  double suggestedThreshold() const { return suggested_; }

 signals:
  // The user took the suggested fit threshold.
  void fitThresholdChosen(double metres);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  bool hasTimeAxis() const;
  void redraw();
  void buildFitAccuracy();
  void buildValidity();
  void buildSmoothness();
  void computeSmoothness();
  void buildTrackingState();
  void buildRepetition();
  void buildDistMotionToFrame();
  void buildFitDistribution();
  void buildFitByJoint();
  // The primary capture's skeleton track for the skeleton plots (the sensor's, else the first).
  const SkeletonTrack* primaryTrack() const;
  // Its DistPose features with the session's feature points, kept until capture or features
  // change.
  const PoseFeatures* primaryFeatures();

  SessionController& session_;
  ReestimationController& reestimation_;
  const PipelineParameters& parameters_;
  QComboBox* plotBox_ = nullptr;
  QToolButton* exportButton_ = nullptr;
  QToolButton* useSuggestion_ = nullptr;
  std::optional<QPoint> pressedAt_;  // a press that may become a click on the chart
  double suggested_ = std::numeric_limits<double>::quiet_NaN();
  int drawnCapture_ = -1;  // the main view's capture when the plot was last drawn
  QLabel* note_ = nullptr;
  QVTKOpenGLNativeWidget* vtkWidget_ = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkContextView> view_;
  vtkNew<vtkChartXY> chart_;

  bool bars_ = false;
  std::vector<render::PlotSeries> series_;
  render::BarChartData barData_;
  render::PlotStyle style_;
  // Smoothness per capture and method (NaN where a method's track is missing), computed on a
  // worker once re-estimation has run.
  std::shared_ptr<const render::BarChartData> smoothness_;
  JobSlot smoothnessJob_{QStringLiteral("smoothness")};
  // The primary capture's features and repetition profile, and what they were made from.
  struct FeatureCache {
    std::shared_ptr<const Capture> capture;
    FeatureSpec spec;
    std::optional<PoseFeatures> features;
    QString problem;
  };
  FeatureCache features_;
  struct ProfileKey {
    std::shared_ptr<const Capture> capture;
    FeatureSpec spec;
    int window = 0;
    double minLoopSeconds = 0.0;
    double maxPeriodSeconds = 0.0;
    double threshold = 0.0;  // the self-loop threshold: the smallest dip counted is a share of it
    bool operator==(const ProfileKey&) const = default;
  };
  struct ProfileCache {
    ProfileKey key;
    std::optional<LagProfile> profile;
    QString problem;
  };
  ProfileKey wantedProfile() const;
  void computeLagProfile(const ProfileKey& key);
  ProfileCache profile_;
  // What the running profile job computes: a redraw while it runs (the frame moved) must not
  // restart it.
  std::optional<ProfileKey> profileRunning_;
  JobSlot profileJob_{QStringLiteral("repetition profile")};
};

}  // namespace segue::app
