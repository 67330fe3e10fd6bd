#pragma once
// The similarity view: DistMotion of clip A (rows) against clip B (columns) as an interactive
// heatmap with the self-loop (A with itself) or the transition candidates (A with B) marked.
// Hovering reads out (i, j, value); clicking a cell shows frame i of A in the main capture view
// and frame j of B in the second. Recomputed in the background when the clips, the track or
// a threshold change; a newer change cancels the running computation.

#include <QTimer>
#include <QWidget>

#include <functional>
#include <memory>
#include <optional>

#include "runtime/JobSlot.h"
#include "session/PipelineParameters.h"
#include "session/SessionController.h"
#include "similarity/SimilarityJob.h"

class QComboBox;
class QLabel;
class QToolButton;

namespace segue::app {

class HeatmapWidget;

class SimilarityPanel : public QWidget {
  Q_OBJECT

 public:
  SimilarityPanel(SessionController& session, PipelineParameters& parameters,
                  QWidget* parent = nullptr);

  // Asks for a file and exports the heatmap (.png/.svg/.pdf) or the matrix (.npy/.csv).
  void chooseExport();

  HeatmapWidget& heatmap() { return *heatmap_; }
  JobSlot& job() { return job_; }
  bool settled() const { return !job_.running() && !debounce_.isActive(); }
  // The result on display (null before the first one).
  const std::shared_ptr<const SimilarityResult>& result() const { return result_; }
  int clipA() const;
  int clipB() const;
  void setClips(int a, int b);
  void setRole(TrackRole role);
  // Highlights frame pair (row, col) of clips (a, b), switching the clips first when others
  // are shown; the cell is marked once their matrix is on display.
  void highlightCell(int a, std::int64_t row, int b, std::int64_t col);
  const QString& readout() const;

  // Figure export: .png, .svg or .pdf; matrices: .npy or .csv. False with a message on failure.
  bool exportTo(const QString& file, QString* error);

  // Recomputes after a short pause (changes in a burst cost one computation).
  void scheduleRecompute();
  // Where the re-estimated tracks come from (they are not stored in the captures); their
  // arrival recomputes a re-estimated comparison.
  void setTrackSource(std::function<std::shared_ptr<const SkeletonTrack>(int capture)> source);
  void tracksChanged();

 signals:
  void computed();

 private:
  void rebuildClipLists();
  void recompute();
  void showResult(std::shared_ptr<const SimilarityResult> result);
  void showHover(std::int64_t row, std::int64_t col, float value);

  SessionController& session_;
  PipelineParameters& parameters_;
  QComboBox* clipABox_ = nullptr;
  QComboBox* clipBBox_ = nullptr;
  QComboBox* roleBox_ = nullptr;
  QToolButton* exportButton_ = nullptr;
  HeatmapWidget* heatmap_ = nullptr;
  QLabel* readout_ = nullptr;
  QLabel* summary_ = nullptr;
  QString readoutText_;
  std::shared_ptr<const SimilarityResult> result_;
  int resultA_ = -1;
  int resultB_ = -1;
  struct PendingHighlight {
    int a = -1;
    int b = -1;
    std::int64_t row = 0;
    std::int64_t col = 0;
  };
  std::optional<PendingHighlight> highlight_;
  std::function<std::shared_ptr<const SkeletonTrack>(int capture)> trackSource_;
  QTimer debounce_;
  JobSlot job_{QStringLiteral("similarity")};
};

}  // namespace segue::app
