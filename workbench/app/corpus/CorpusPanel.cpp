#include "corpus/CorpusPanel.h"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

#include <chrono>

#include "segue/analysis/PoseFeatures.h"
#include "session/SessionController.h"
#include "similarity/HeatmapWidget.h"

namespace segue::app {
namespace {

// A number shown with a fixed number of decimals that sorts as a number, not as text.
class NumberItem : public QTableWidgetItem {
 public:
  NumberItem(double value, int decimals, const QString& suffix = {})
      : QTableWidgetItem(QString::number(value, 'f', decimals) + suffix), value_(value) {
    setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  }
  bool operator<(const QTableWidgetItem& other) const override {
    if (const auto* number = dynamic_cast<const NumberItem*>(&other))
      return value_ < number->value_;
    return QTableWidgetItem::operator<(other);
  }

 private:
  double value_;
};

QTableWidgetItem* numberItem(double value, int decimals, const QString& suffix = {}) {
  return new NumberItem(value, decimals, suffix);
}

QTableWidget* makeTable(const QStringList& headers, QWidget* parent) {
  auto* table = new QTableWidget(0, static_cast<int>(headers.size()), parent);
  table->setHorizontalHeaderLabels(headers);
  table->setSelectionBehavior(QAbstractItemView::SelectRows);
  table->setSelectionMode(QAbstractItemView::SingleSelection);
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->verticalHeader()->hide();
  table->horizontalHeader()->setStretchLastSection(true);
  return table;
}

}  // namespace

CorpusPanel::CorpusPanel(SessionController& session, QWidget* parent)
    : QWidget(parent), session_(session) {
  auto* open = new QPushButton(tr("Open corpus..."), this);
  open->setToolTip(tr("A folder written by `segue corpus`"));
  summary_ = new QLabel(tr("No corpus open: File > Open corpus output..."), this);
  summary_->setWordWrap(true);
  auto* top = new QHBoxLayout;
  top->addWidget(open);
  top->addWidget(summary_, 1);

  clips_ = makeTable({tr("Clip"), tr("Frames"), tr("s"), tr("Self-loop"), tr("Loop s"),
                      tr("Loop DistMotion"), tr("In largest SCC")},
                     this);
  clips_->setObjectName(QStringLiteral("corpusClips"));
  clips_->setSortingEnabled(true);
  overview_ = new HeatmapWidget(this);
  overview_->setObjectName(QStringLiteral("corpusOverview"));
  overview_->setPlaceholder(tr("no corpus open"));
  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(clips_);
  split->addWidget(overview_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);

  firstFrame_ = new QSpinBox(this);
  lastFrame_ = new QSpinBox(this);
  for (QSpinBox* box : {firstFrame_, lastFrame_}) {
    box->setRange(0, 99999999);
    box->setKeyboardTracking(false);
    box->setMinimumWidth(70);
    box->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
  }
  auto* around = new QPushButton(tr("Around current frame"), this);
  around->setToolTip(tr("A second either side of the main view's frame"));
  searchButton_ = new QPushButton(tr("Find in corpus"), this);
  searchButton_->setEnabled(false);
  searchStatus_ = new QLabel(this);
  // Two short rows rather than one long one: the panel shares its column with the heatmap.
  auto* query = new QVBoxLayout;
  auto* range = new QHBoxLayout;
  auto* queryLabel = new QLabel(tr("Query frames"), this);
  queryLabel->setToolTip(tr("Frames of the main view's capture to search the corpus for"));
  range->addWidget(queryLabel);
  range->addWidget(firstFrame_);
  range->addWidget(new QLabel(tr("to"), this));
  range->addWidget(lastFrame_);
  range->addStretch(1);
  auto* actions = new QHBoxLayout;
  actions->addWidget(around);
  actions->addWidget(searchButton_);
  actions->addWidget(searchStatus_, 1);
  searchStatus_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  query->addLayout(range);
  query->addLayout(actions);
  matchTable_ =
      makeTable({tr("Rank"), tr("Clip"), tr("Frames"), tr("Start s"), tr("DistMotion")}, this);
  matchTable_->setObjectName(QStringLiteral("corpusMatches"));

  auto* layout = new QVBoxLayout(this);
  layout->addLayout(top);
  layout->addWidget(split, 3);
  layout->addLayout(query);
  layout->addWidget(matchTable_, 1);

  connect(open, &QPushButton::clicked, this, &CorpusPanel::chooseCorpus);
  connect(around, &QPushButton::clicked, this, &CorpusPanel::queryAroundCurrentFrame);
  connect(searchButton_, &QPushButton::clicked, this, &CorpusPanel::search);
  connect(lastFrame_, &QSpinBox::editingFinished, this, [this] {
    if (searchButton_->isEnabled()) search();
  });
  connect(clips_, &QTableWidget::itemSelectionChanged, this, &CorpusPanel::updateMarks);
  connect(matchTable_, &QTableWidget::itemSelectionChanged, this, &CorpusPanel::updateMarks);
  connect(overview_, &HeatmapWidget::cellClicked, this, [this](std::int64_t row, std::int64_t) {
    // The clip holding the clicked corpus frame is selected in the list.
    if (!corpus_) return;
    for (int r = 0; r < clips_->rowCount(); ++r) {
      const int c = clips_->item(r, 0)->data(Qt::UserRole).toInt();
      const CorpusOutputClip& clip = corpus_->clips[static_cast<std::size_t>(c)];
      if (row >= clip.firstCorpusFrame && row < clip.firstCorpusFrame + clip.frames) {
        clips_->selectRow(r);
        clips_->scrollToItem(clips_->item(r, 0));
        return;
      }
    }
  });
}

void CorpusPanel::chooseCorpus() {
  const QString folder =
      QFileDialog::getExistingDirectory(this, tr("Open a segue corpus output folder"));
  if (!folder.isEmpty()) openCorpus(folder);
}

void CorpusPanel::openCorpus(const QString& folder) {
  summary_->setText(tr("Opening %1 ...").arg(folder));
  const std::filesystem::path path = folder.toStdString();
  job_.start([this, path](const ProgressReporter& progress) -> std::function<void()> {
    progress.report(0.0, "reading the corpus report");
    auto corpus = readCorpusOutput(path);
    if (!corpus) {
      const QString message = QString::fromStdString(corpus.status().describe());
      return [this, message] {
        summary_->setText(tr("Could not open the corpus: %1").arg(message));
        emit failed(message);
      };
    }
    progress.report(0.3, "reading the search index");
    auto index = readMotionSearchIndex(path / kMotionSearchIndexFile);
    auto shared = std::make_shared<const CorpusOutput>(std::move(corpus).value());
    std::shared_ptr<const MotionSearchIndex> searchIndex;
    QString problem;
    if (index) {
      searchIndex = std::make_shared<const MotionSearchIndex>(std::move(index).value());
    } else {
      problem = QString::fromStdString(index.status().describe());
    }
    return [this, shared, searchIndex, problem] { showCorpus(shared, searchIndex, problem); };
  });
}

void CorpusPanel::showCorpus(std::shared_ptr<const CorpusOutput> corpus,
                             std::shared_ptr<const MotionSearchIndex> index,
                             const QString& indexProblem) {
  corpus_ = std::move(corpus);
  index_ = std::move(index);
  matches_.clear();
  matchTable_->setRowCount(0);
  clips_->setSortingEnabled(false);
  clips_->setRowCount(static_cast<int>(corpus_->clips.size()));
  for (std::size_t c = 0; c < corpus_->clips.size(); ++c) {
    const CorpusOutputClip& clip = corpus_->clips[c];
    const int row = static_cast<int>(c);
    auto* name = new QTableWidgetItem(QString::fromStdString(clip.name));
    name->setData(Qt::UserRole, row);
    name->setToolTip(QString::fromStdString(clip.file));
    clips_->setItem(row, 0, name);
    clips_->setItem(row, 1, numberItem(static_cast<double>(clip.frames), 0));
    clips_->setItem(row, 2, numberItem(static_cast<double>(clip.frames) / clip.fps, 1));
    if (clip.loop) {
      clips_->setItem(row, 3,
                      new QTableWidgetItem(tr("%1 -> %2").arg(clip.loop->from).arg(clip.loop->to)));
      clips_->setItem(row, 4, numberItem(clip.loop->lengthSeconds, 2));
      clips_->setItem(row, 5, numberItem(clip.loop->cost, 3));
    } else {
      auto* none = new QTableWidgetItem(tr("none"));
      none->setToolTip(QString::fromStdString(clip.noLoopReason));
      clips_->setItem(row, 3, none);
      clips_->setItem(row, 4, new QTableWidgetItem);
      clips_->setItem(row, 5, new QTableWidgetItem);
    }
    clips_->setItem(
        row, 6,
        numberItem(100.0 * static_cast<double>(clip.sccFrames) / static_cast<double>(clip.frames),
                   0, QStringLiteral(" %")));
  }
  clips_->setSortingEnabled(true);
  clips_->resizeColumnsToContents();
  overview_->setMatrix(corpus_->overview, corpus_->overviewCells, corpus_->overviewCells,
                       corpus_->overviewCellFrames, corpus_->overviewCellFrames);
  searchButton_->setEnabled(index_ != nullptr);
  searchStatus_->setText(index_ ? QString() : tr("no search: %1").arg(indexProblem));
  summary_->setText(summary());
  if (firstFrame_->value() == 0 && lastFrame_->value() == 0) queryAroundCurrentFrame();
  updateMarks();
  emit opened();
}

QString CorpusPanel::summary() const {
  if (!corpus_) return summary_->text();
  const double share = corpus_->frames > 0 ? 100.0 * static_cast<double>(corpus_->sccFrames) /
                                                 static_cast<double>(corpus_->frames)
                                           : 0.0;
  return tr("%1: %2 clips, %3 frames (%4 skipped); %5 transition candidates below %6; largest "
            "strongly connected component %7 % of the frames, %8 of %2 clips")
      .arg(QString::fromStdString(corpus_->folder.filename().string()))
      .arg(corpus_->clips.size())
      .arg(corpus_->frames)
      .arg(corpus_->skipped)
      .arg(corpus_->candidates)
      .arg(corpus_->threshold)
      .arg(share, 0, 'f', 1)
      .arg(corpus_->sccClips);
}

QString CorpusPanel::searchStatus() const {
  return searchStatus_->text();
}

void CorpusPanel::setQueryFrames(std::int64_t first, std::int64_t last) {
  firstFrame_->setValue(static_cast<int>(first));
  lastFrame_->setValue(static_cast<int>(last));
}

void CorpusPanel::queryAroundCurrentFrame() {
  const FrameRef ref = session_.primary();
  const auto capture = session_.capture(ref.capture);
  if (!capture) return;
  const auto second = static_cast<std::int64_t>(std::lround(capture->fps()));
  const std::int64_t frames = capture->frameCount();
  const std::int64_t first = std::clamp<std::int64_t>(ref.frame - second, 0, frames - 1);
  setQueryFrames(first, std::clamp<std::int64_t>(first + 2 * second - 1, 0, frames - 1));
}

void CorpusPanel::search() {
  if (!index_) return;
  const FrameRef ref = session_.primary();
  const auto capture = session_.capture(ref.capture);
  if (!capture) {
    searchStatus_->setText(tr("open a capture: its frames are the query"));
    return;
  }
  // The track `segue corpus` takes by default: a stored re-estimated one, else the sensor's.
  const SkeletonTrack* stored = capture->track(TrackRole::Reestimated);
  if (stored == nullptr) stored = capture->track(TrackRole::Sensor);
  if (stored == nullptr && !capture->tracks().empty()) stored = &capture->tracks().front();
  if (stored == nullptr) {
    searchStatus_->setText(tr("the main view's capture has no skeleton to search with"));
    return;
  }
  const std::shared_ptr<const SkeletonTrack> track(capture, stored);
  std::int64_t first = firstFrame_->value();
  std::int64_t last = lastFrame_->value();
  if ((last - first + 1) % 2 != 0) --last;  // DistMotion's window is 2N frames
  if (last <= first || last >= track->frameCount()) {
    searchStatus_->setText(tr("frames %1 to %2 are not a range of this capture (%3 frames)")
                               .arg(first)
                               .arg(lastFrame_->value())
                               .arg(track->frameCount()));
    return;
  }
  searchStatus_->setText(tr("searching..."));
  const auto index = index_;
  job_.start(
      [this, index, track, first, last](const ProgressReporter& progress) -> std::function<void()> {
        const auto started = std::chrono::steady_clock::now();
        Result<std::vector<MotionMatch>> found = Status(StatusCode::Internal, "no search");
        auto features = PoseFeatures::extract(*track, index->spec);
        auto query = features ? sliceFeatures(*features, first, last - first + 1)
                              : Result<PoseFeatures>(features.status());
        if (query && query->validFrameCount() != query->frameCount()) {
          query = Status(StatusCode::InvalidArgument,
                         "some of these frames have untracked feature joints: choose others");
        }
        if (query) found = searchMotion(*index, *query, {}, progress);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
                .count();
        if (!found) {
          const QString message =
              QString::fromStdString(query ? found.status().message() : query.status().message());
          return [this, message] { searchStatus_->setText(tr("search failed: %1").arg(message)); };
        }
        return [this, matches = std::move(found).value(), ms]() mutable {
          showMatches(std::move(matches), ms);
        };
      });
}

void CorpusPanel::showMatches(std::vector<MotionMatch> matches, double milliseconds) {
  matches_ = std::move(matches);
  matchTable_->setRowCount(static_cast<int>(matches_.size()));
  for (std::size_t i = 0; i < matches_.size(); ++i) {
    const MotionMatch& m = matches_[i];
    const PoseFeatures& clip = index_->clips[static_cast<std::size_t>(m.clip)];
    const double fps = index_->fps[static_cast<std::size_t>(m.clip)];
    const int row = static_cast<int>(i);
    matchTable_->setItem(row, 0, numberItem(static_cast<double>(i + 1), 0));
    matchTable_->setItem(row, 1, new QTableWidgetItem(QString::fromStdString(clip.name())));
    matchTable_->setItem(row, 2,
                         new QTableWidgetItem(tr("%1 to %2").arg(m.firstFrame).arg(m.lastFrame)));
    matchTable_->setItem(row, 3, numberItem(static_cast<double>(m.firstFrame) / fps, 2));
    matchTable_->setItem(row, 4, numberItem(static_cast<double>(m.cost), 4));
  }
  matchTable_->resizeColumnsToContents();
  searchStatus_->setText(
      tr("%1 matches in %2 ms").arg(matches_.size()).arg(milliseconds, 0, 'f', 0));
  updateMarks();
  emit searched();
}

// The selected clip's self-loop, every match (the selected one as the highlight), on the
// corpus diagonal where they lie.
void CorpusPanel::updateMarks() {
  if (!corpus_) return;
  std::vector<render::HeatmapMark> marks;
  const auto selectedClips = clips_->selectionModel()->selectedRows();
  if (!selectedClips.isEmpty()) {
    const int c = clips_->item(selectedClips.front().row(), 0)->data(Qt::UserRole).toInt();
    const CorpusOutputClip& clip = corpus_->clips[static_cast<std::size_t>(c)];
    if (clip.loop) {
      marks.push_back({clip.firstCorpusFrame + clip.loop->to,
                       clip.firstCorpusFrame + clip.loop->from, render::HeatmapMarkKind::SelfLoop});
    }
    const std::int64_t middle = clip.firstCorpusFrame + clip.frames / 2;
    overview_->setSelection(std::pair{middle, middle});
  }
  const auto selectedMatches = matchTable_->selectionModel()->selectedRows();
  const int chosen = selectedMatches.isEmpty() ? -1 : selectedMatches.front().row();
  for (std::size_t i = 0; i < matches_.size(); ++i) {
    const MotionMatch& m = matches_[i];
    const std::int64_t at = corpus_->clips[static_cast<std::size_t>(m.clip)].firstCorpusFrame +
                            (m.firstFrame + m.lastFrame) / 2;
    marks.push_back({at, at,
                     static_cast<int>(i) == chosen ? render::HeatmapMarkKind::Highlight
                                                   : render::HeatmapMarkKind::Transition});
  }
  overview_->setMarks(std::move(marks));
}

}  // namespace segue::app
