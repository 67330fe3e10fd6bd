#include "similarity/SimilarityPanel.h"

#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QSignalBlocker>
#include <QToolButton>
#include <QVBoxLayout>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "segue/analysis/SimilarityArchive.h"
#include "segue/render/Heatmap.h"
#include "segue/util/AtomicFile.h"
#include "segue/util/NpyWriter.h"
#include "similarity/HeatmapWidget.h"

namespace segue::app {

namespace {

std::vector<render::HeatmapMark> marksOf(const SimilarityResult& result) {
  std::vector<render::HeatmapMark> marks;
  if (result.selfLoop) {
    // The matrix is symmetric: the loop pair appears on both sides of the diagonal.
    const SelfLoop& loop = *result.selfLoop;
    marks.push_back({.row = loop.to, .col = loop.from, .kind = render::HeatmapMarkKind::SelfLoop});
    marks.push_back({.row = loop.from, .col = loop.to, .kind = render::HeatmapMarkKind::SelfLoop});
  }
  for (const TransitionCandidate& candidate : result.transitions) {
    marks.push_back(
        {.row = candidate.row, .col = candidate.col, .kind = render::HeatmapMarkKind::Transition});
  }
  return marks;
}

Status writeCsv(const std::string& file, const SimilarityResult& result) {
  // Row by row into the checked writer: a matrix of many frames is large as text.
  AtomicFileWriter out(file);
  std::ostringstream row;
  for (std::int64_t i = 0; i < result.rows; ++i) {
    row.str({});
    for (std::int64_t j = 0; j < result.cols; ++j) {
      const float v = result.values[static_cast<std::size_t>(i * result.cols + j)];
      if (j > 0) row << ',';
      if (std::isfinite(v)) row << v;  // NaN (not a candidate): an empty field
    }
    row << '\n';
    SEGUE_RETURN_IF_ERROR(out.append(row.view()));
  }
  return out.commit();
}

}  // namespace

SimilarityPanel::SimilarityPanel(SessionController& session, PipelineParameters& parameters,
                                 QWidget* parent)
    : QWidget(parent), session_(session), parameters_(parameters) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* controls = new QHBoxLayout;
  controls->addWidget(new QLabel(tr("A (rows)"), this));
  clipABox_ = new QComboBox(this);
  clipABox_->setObjectName(QStringLiteral("clipA"));
  controls->addWidget(clipABox_, 1);
  controls->addWidget(new QLabel(tr("B (columns)"), this));
  clipBBox_ = new QComboBox(this);
  clipBBox_->setObjectName(QStringLiteral("clipB"));
  controls->addWidget(clipBBox_, 1);
  roleBox_ = new QComboBox(this);
  roleBox_->addItem(tr("Sensor"), static_cast<int>(TrackRole::Sensor));
  roleBox_->addItem(tr("Re-estimated"), static_cast<int>(TrackRole::Reestimated));
  roleBox_->addItem(tr("Truth"), static_cast<int>(TrackRole::GroundTruth));
  roleBox_->setToolTip(tr("The skeleton track compared (the sensor's where a clip lacks it)"));
  controls->addWidget(roleBox_);
  exportButton_ = new QToolButton(this);
  exportButton_->setText(tr("Export..."));
  controls->addWidget(exportButton_);
  layout->addLayout(controls);
  heatmap_ = new HeatmapWidget(this);
  layout->addWidget(heatmap_, 1);
  readout_ = new QLabel(this);
  readout_->setObjectName(QStringLiteral("readout"));
  // Fixed heights: a readout that changes length while hovering must not move the heatmap.
  readout_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  summary_ = new QLabel(this);
  summary_->setWordWrap(true);
  summary_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  summary_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  summary_->setFixedHeight(3 * summary_->fontMetrics().lineSpacing() + 4);
  layout->addWidget(readout_);
  layout->addWidget(summary_);

  debounce_.setSingleShot(true);
  debounce_.setInterval(250);
  connect(&debounce_, &QTimer::timeout, this, &SimilarityPanel::recompute);
  for (QComboBox* box : {clipABox_, clipBBox_, roleBox_}) {
    connect(box, qOverload<int>(&QComboBox::currentIndexChanged), this,
            &SimilarityPanel::scheduleRecompute);
  }
  for (QComboBox* box : {clipABox_, clipBBox_}) {
    connect(box, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
      if (clipA() != resultA_ || clipB() != resultB_) heatmap_->setSelection(std::nullopt);
    });
  }
  connect(&parameters_, &PipelineParameters::changed, this, [this](const QString& key) {
    if (key.startsWith(QStringLiteral("similarity.")) ||
        key.startsWith(QStringLiteral("transition.")) ||
        key.startsWith(QStringLiteral("selfloop."))) {
      scheduleRecompute();
    }
  });
  connect(&session_, &SessionController::sessionChanged, this, &SimilarityPanel::rebuildClipLists);
  connect(heatmap_, &HeatmapWidget::hovered, this, &SimilarityPanel::showHover);
  connect(heatmap_, &HeatmapWidget::left, this, [this] { readout_->setText(readoutText_); });
  connect(heatmap_, &HeatmapWidget::cellClicked, this, [this](std::int64_t row, std::int64_t col) {
    heatmap_->setSelection(std::pair{row, col});
    session_.setPrimary({.capture = resultA_, .frame = row});
    session_.setSecondary({.capture = resultB_, .frame = col});
  });
  connect(exportButton_, &QToolButton::clicked, this, &SimilarityPanel::chooseExport);
  rebuildClipLists();
}

void SimilarityPanel::setTrackSource(
    std::function<std::shared_ptr<const SkeletonTrack>(int capture)> source) {
  trackSource_ = std::move(source);
}

void SimilarityPanel::tracksChanged() {
  if (static_cast<TrackRole>(roleBox_->currentData().toInt()) == TrackRole::Reestimated) {
    scheduleRecompute();
  }
}

int SimilarityPanel::clipA() const {
  return clipABox_->currentIndex();
}
int SimilarityPanel::clipB() const {
  return clipBBox_->currentIndex();
}
const QString& SimilarityPanel::readout() const {
  return readoutText_;
}

void SimilarityPanel::setClips(int a, int b) {
  clipABox_->setCurrentIndex(a);
  clipBBox_->setCurrentIndex(b);
}

void SimilarityPanel::setRole(TrackRole role) {
  roleBox_->setCurrentIndex(roleBox_->findData(static_cast<int>(role)));
}

void SimilarityPanel::highlightCell(int a, std::int64_t row, int b, std::int64_t col) {
  highlight_ = PendingHighlight{.a = a, .b = b, .row = row, .col = col};
  if (result_ && result_->status && a == resultA_ && b == resultB_ && a == clipA() &&
      b == clipB()) {
    heatmap_->setSelection(std::pair{row, col});
    highlight_.reset();
    return;
  }
  setClips(a, b);  // recomputes; showResult() marks the cell
}

void SimilarityPanel::rebuildClipLists() {
  {
    const QString previousA = clipABox_->currentText();
    const QString previousB = clipBBox_->currentText();
    const QSignalBlocker blockA(clipABox_);
    const QSignalBlocker blockB(clipBBox_);
    clipABox_->clear();
    clipBBox_->clear();
    for (int k = 0; k < session_.captureCount(); ++k) {
      clipABox_->addItem(session_.captureName(k));
      clipBBox_->addItem(session_.captureName(k));
    }
    // The pair shown before, when both clips are still there (a capture was added); else a clip
    // with itself, its self-loop being what a capture is opened to find: the primary view's
    // capture, or the first one (a capture can arrive before the primary view points at it).
    const int keptA = clipABox_->findText(previousA);
    const int keptB = clipBBox_->findText(previousB);
    const int primary = session_.primary().capture;
    const int fallback = primary >= 0 && primary < session_.captureCount()
                             ? primary
                             : (session_.captureCount() > 0 ? 0 : -1);
    const bool keep = !previousA.isEmpty() && keptA >= 0 && keptB >= 0;
    clipABox_->setCurrentIndex(keep ? keptA : fallback);
    clipBBox_->setCurrentIndex(keep ? keptB : fallback);
  }
  result_.reset();
  heatmap_->clear();
  heatmap_->setSelection(std::nullopt);
  resultA_ = resultB_ = -1;
  readoutText_.clear();
  readout_->clear();
  summary_->clear();
  if (session_.captureCount() > 0) scheduleRecompute();
}

void SimilarityPanel::scheduleRecompute() {
  if (clipA() < 0 || clipB() < 0) return;
  debounce_.start();
}

void SimilarityPanel::recompute() {
  const auto a = session_.capture(clipA());
  const auto b = session_.capture(clipB());
  if (!a || !b) return;
  const bool same = clipA() == clipB();
  SimilarityRequest request;
  request.role = static_cast<TrackRole>(roleBox_->currentData().toInt());
  request.window = parameters_.intValue(QStringLiteral("similarity.window"));
  request.features = parameters_.features();
  request.transitionThreshold = parameters_.value(QStringLiteral("transition.threshold"));
  request.selfLoopThreshold = parameters_.value(QStringLiteral("selfloop.threshold"));
  request.minLoopSeconds = parameters_.value(QStringLiteral("selfloop.minLoopSeconds"));
  request.selfLoopRule = parameters_.selfLoopRule();
  request.maxPeriodSeconds = parameters_.maxPeriodSeconds();
  const int indexA = clipA();
  const int indexB = clipB();
  if (request.role == TrackRole::Reestimated && trackSource_) {
    request.trackA = trackSource_(indexA);
    request.trackB = trackSource_(indexB);
  }
  summary_->setText(tr("computing DistMotion of %1 x %2...")
                        .arg(session_.captureName(indexA), session_.captureName(indexB)));
  job_.start([this, a, b, same, request, indexA,
              indexB](const ProgressReporter& progress) -> std::function<void()> {
    auto result = std::make_shared<const SimilarityResult>(
        computeSimilarity(*a, *b, same, request, progress));
    return [this, result, indexA, indexB] {
      // A cell chosen on another pair of clips means nothing on this one.
      if (indexA != resultA_ || indexB != resultB_) heatmap_->setSelection(std::nullopt);
      resultA_ = indexA;
      resultB_ = indexB;
      showResult(result);
    };
  });
}

void SimilarityPanel::showResult(std::shared_ptr<const SimilarityResult> result) {
  result_ = std::move(result);
  if (!result_->status) {
    heatmap_->clear();
    summary_->setText(QString::fromStdString(result_->status.describe()));
    emit computed();
    return;
  }
  heatmap_->setMatrix(result_->values, result_->rows, result_->cols, result_->blockRows,
                      result_->blockCols);
  heatmap_->setMarks(marksOf(*result_));
  if (highlight_ && highlight_->a == resultA_ && highlight_->b == resultB_) {
    heatmap_->setSelection(std::pair{highlight_->row, highlight_->col});
    highlight_.reset();
  }
  QStringList lines;
  const QString pooled = result_->blockRows > 1 || result_->blockCols > 1
                             ? tr(" (min-pooled, %1 x %2 frames per cell)")
                                   .arg(result_->blockRows)
                                   .arg(result_->blockCols)
                             : QString();
  lines << tr("%1 x %2 frames, %3 track, window N = %4%5")
               .arg(result_->frameRows)
               .arg(result_->frameCols)
               .arg(QString::fromUtf8(toString(result_->roleUsed)))
               .arg(parameters_.intValue(QStringLiteral("similarity.window")))
               .arg(pooled);
  if (resultA_ == resultB_) {
    if (result_->selfLoop) {
      const SelfLoop& loop = *result_->selfLoop;
      lines << tr("self-loop: frame %1 back to %2 (%3 frames, %4 s), DistMotion %5")
                   .arg(loop.from)
                   .arg(loop.to)
                   .arg(loop.length)
                   .arg(loop.lengthSeconds, 0, 'f', 2)
                   .arg(loop.cost, 0, 'f', 3);
    } else {
      lines
          << tr("no self-loop: %1").arg(QString::fromStdString(result_->selfLoopStatus.message()));
    }
  } else {
    lines << tr("%n transition candidate(s) below %1", "",
                static_cast<int>(result_->transitions.size()))
                 .arg(parameters_.value(QStringLiteral("transition.threshold")), 0, 'f', 2);
    if (!result_->transitions.empty()) {
      const TransitionCandidate& best = result_->transitions.front();
      lines << tr("best: frame %1 -> frame %2, DistMotion %3")
                   .arg(best.row)
                   .arg(best.col)
                   .arg(best.cost, 0, 'f', 3);
    }
  }
  summary_->setText(lines.join(QStringLiteral("\n")));
  readoutText_ = tr("hover for (i, j, DistMotion); click to show both frames");
  readout_->setText(readoutText_);
  emit computed();
}

void SimilarityPanel::showHover(std::int64_t row, std::int64_t col, float value) {
  readout_->setText(
      std::isfinite(value)
          ? tr("i = %1, j = %2, DistMotion = %3").arg(row).arg(col).arg(value, 0, 'f', 4)
          : tr("i = %1, j = %2: not a candidate (window leaves a clip)").arg(row).arg(col));
}

bool SimilarityPanel::exportTo(const QString& file, QString* error) {
  if (!result_ || !result_->status) {
    if (error != nullptr) *error = tr("nothing computed to export");
    return false;
  }
  const std::string path = file.toStdString();
  Status written;
  if (file.endsWith(QStringLiteral(".npy"), Qt::CaseInsensitive)) {
    written = writeNpyFloat32(path, result_->values, result_->rows, result_->cols);
  } else if (file.endsWith(QStringLiteral(".npz"), Qt::CaseInsensitive)) {
    SimilarityArchive archive;
    archive.distances = result_->values;
    archive.rows = result_->rows;
    archive.cols = result_->cols;
    archive.rowFrames = result_->frameRows;
    archive.colFrames = result_->frameCols;
    archive.blockRows = result_->blockRows;
    archive.blockCols = result_->blockCols;
    archive.window = result_->window;
    archive.fps = result_->fps;
    archive.rowCapture = session_.captureName(resultA_).toStdString();
    archive.colCapture = session_.captureName(resultB_).toStdString();
    written = writeSimilarityArchive(archive, path);
  } else if (file.endsWith(QStringLiteral(".csv"), Qt::CaseInsensitive)) {
    written = writeCsv(path, *result_);
  } else {
    render::HeatmapStyle style;
    style.title = tr("DistMotion, %1 x %2")
                      .arg(session_.captureName(resultA_), session_.captureName(resultB_))
                      .toStdString();
    style.rowAxisTitle = tr("frame i of %1").arg(session_.captureName(resultA_)).toStdString();
    style.colAxisTitle = tr("frame j of %1").arg(session_.captureName(resultB_)).toStdString();
    if (result_->blockRows == 1 && result_->blockCols == 1) style.marks = marksOf(*result_);
    written = render::writeHeatmap(result_->values, result_->rows, result_->cols, style, path);
  }
  if (!written && error != nullptr) *error = QString::fromStdString(written.describe());
  return written.isOk();
}

void SimilarityPanel::chooseExport() {
  const QString file = QFileDialog::getSaveFileName(
      this, tr("Export similarity"), QStringLiteral("similarity.png"),
      tr("Figures (*.png *.svg *.pdf);;NumPy matrix (*.npy);;"
         "NumPy arrays, the matrix with its frames (*.npz);;CSV matrix (*.csv)"));
  if (file.isEmpty()) return;
  QString error;
  if (!exportTo(file, &error)) QMessageBox::warning(this, tr("Export failed"), error);
}

}  // namespace segue::app
