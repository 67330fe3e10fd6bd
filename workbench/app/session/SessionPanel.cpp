#include "session/SessionPanel.h"

#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QSignalBlocker>
#include <QVBoxLayout>

namespace segue::app {

namespace {

QString describe(const Capture& capture) {
  QStringList tracks;
  for (const SkeletonTrack& track : capture.tracks()) {
    tracks << QString::fromStdString(track.name());
  }
  return QObject::tr("%1 frames · %2 fps · %3 s\ntracks: %4%5")
             .arg(capture.frameCount())
             .arg(capture.fps(), 0, 'g', 3)
             .arg(capture.durationSeconds(), 0, 'f', 1)
             .arg(tracks.isEmpty() ? QObject::tr("none") : tracks.join(QStringLiteral(", ")))
             .arg(capture.hasDepth() ? QObject::tr(" · depth") : QString()) +
         (capture.notes().empty() ? QString() : QObject::tr("\nnote: assumptions, see tooltip"));
}

}  // namespace

SessionPanel::SessionPanel(SessionController& session, QWidget* parent)
    : QWidget(parent), session_(session) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  title_ = new QLabel(this);
  title_->setWordWrap(true);
  layout->addWidget(title_);
  list_ = new QListWidget(this);
  list_->setObjectName(QStringLiteral("captureList"));
  list_->setContextMenuPolicy(Qt::CustomContextMenu);
  list_->setWordWrap(true);
  setMinimumWidth(190);
  layout->addWidget(list_, 1);
  connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0 && row != session_.primary().capture)
      session_.setPrimary({.capture = row, .frame = 0});
  });
  connect(list_, &QListWidget::customContextMenuRequested, this, [this](const QPoint& at) {
    const int row = list_->indexAt(at).row();
    if (row < 0) return;
    QMenu menu(this);
    menu.addAction(tr("Show in main view"), this,
                   [this, row] { session_.setPrimary({.capture = row, .frame = 0}); });
    menu.addAction(tr("Show in second view"), this,
                   [this, row] { session_.setSecondary({.capture = row, .frame = 0}); });
    menu.exec(list_->viewport()->mapToGlobal(at));
  });
  connect(&session_, &SessionController::sessionChanged, this, &SessionPanel::rebuild);
  connect(&session_, &SessionController::saved, this, &SessionPanel::showTitle);  // Save as
  connect(&session_, &SessionController::primaryChanged, this, &SessionPanel::showSelection);
  rebuild();
}

void SessionPanel::showTitle() {
  const Session& session = session_.session();
  // The file name only (the folder is in the tooltip): long paths would widen the dock.
  title_->setText(tr("<b>%1</b><br>%2")
                      .arg(QString::fromStdString(session.name()),
                           session.filePath().empty()
                               ? tr("not saved")
                               : QString::fromStdString(session.filePath().filename().string())));
  title_->setToolTip(QString::fromStdString(session.filePath().string()));
}

void SessionPanel::rebuild() {
  const QSignalBlocker block(list_);
  list_->clear();
  const Session& session = session_.session();
  showTitle();
  for (int k = 0; k < session_.captureCount(); ++k) {
    const auto capture = session_.capture(k);
    auto* item = new QListWidgetItem(session_.captureName(k) + QStringLiteral("\n") +
                                         (capture ? describe(*capture) : tr("not loaded")),
                                     list_);
    // The path, and what the reader had to assume (a default camera, ...).
    QString tip = QString::fromStdString(
        session.resolve(session.captures()[static_cast<std::size_t>(k)].path).string());
    if (capture) {
      for (const std::string& note : capture->notes())
        tip += QStringLiteral("\n") + QString::fromStdString(note);
    }
    item->setToolTip(tip);
  }
  showSelection(session_.primary());
}

void SessionPanel::showSelection(FrameRef ref) {
  if (list_->currentRow() == ref.capture) return;
  const QSignalBlocker block(list_);
  list_->setCurrentRow(ref.capture);
}

}  // namespace segue::app
