#pragma once
// A `segue corpus` output opened in the workbench: the min-pooled overview of the whole corpus
// (clip boundaries, the selected clip's self-loop and the search matches marked), the clips
// with their self-loops and how much of each lies in the graph's largest strongly connected
// component, and motion search: the main view's capture around its current frame as the query
// (its stored track, as `segue corpus` takes it),
// its best matches across the corpus listed and marked. Loading and searching run on workers.

#include <QWidget>

#include <functional>
#include <memory>
#include <vector>

#include "runtime/JobSlot.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/corpus/CorpusOutput.h"
#include "segue/corpus/MotionSearch.h"

class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace segue::app {

class HeatmapWidget;
class SessionController;

class CorpusPanel : public QWidget {
  Q_OBJECT

 public:
  explicit CorpusPanel(SessionController& session, QWidget* parent = nullptr);

  // Asks for a corpus output folder and opens it.
  void chooseCorpus();
  void openCorpus(const QString& folder);
  // Searches the corpus for the main view's capture, frames from..to (inclusive).
  void search();
  void setQueryFrames(std::int64_t first, std::int64_t last);
  // The query around the main view's current frame: a second either side.
  void queryAroundCurrentFrame();

  JobSlot& job() { return job_; }
  bool settled() const { return !job_.running(); }
  const CorpusOutput* corpus() const { return corpus_.get(); }
  const std::vector<MotionMatch>& matches() const { return matches_; }
  QTableWidget& clipTable() { return *clips_; }
  QTableWidget& matchTable() { return *matchTable_; }
  HeatmapWidget& overview() { return *overview_; }
  QString summary() const;
  QString searchStatus() const;

 signals:
  void opened();
  void searched();
  void failed(const QString& message);

 private:
  void showCorpus(std::shared_ptr<const CorpusOutput> corpus,
                  std::shared_ptr<const MotionSearchIndex> index, const QString& indexProblem);
  void showMatches(std::vector<MotionMatch> matches, double milliseconds);
  void updateMarks();

  SessionController& session_;
  QLabel* summary_ = nullptr;
  QTableWidget* clips_ = nullptr;
  HeatmapWidget* overview_ = nullptr;
  QSpinBox* firstFrame_ = nullptr;
  QSpinBox* lastFrame_ = nullptr;
  QPushButton* searchButton_ = nullptr;
  QLabel* searchStatus_ = nullptr;
  QTableWidget* matchTable_ = nullptr;
  std::shared_ptr<const CorpusOutput> corpus_;
  std::shared_ptr<const MotionSearchIndex> index_;
  std::vector<MotionMatch> matches_;
  JobSlot job_{QStringLiteral("corpus")};
};

}  // namespace segue::app
