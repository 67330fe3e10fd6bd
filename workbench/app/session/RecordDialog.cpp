#include "session/RecordDialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QKeySequence>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

#include "segue/plugin/PluginRegistry.h"
#include "session/DevicePreview.h"

namespace segue::app {

QStringList RecordDialog::offeredSources() {
  QStringList sources;
  const PluginRegistry& registry = processPluginRegistry();
  bool openNi2 = false;
  for (const LoadedPlugin& plugin : registry.plugins()) {
    for (const std::string& name : plugin.importers) {
      const CaptureImporter* importer = registry.importer(name);
      if (importer == nullptr) continue;
      if (name == "openni2_live") openNi2 = true;
      for (const std::string& source : importer->liveSources())
        sources << QString::fromStdString(source);
    }
  }
  if (openNi2) sources << QStringLiteral("openni2://Dummy  (OpenNI2 test device)");
  return sources;
}

RecordDialog::RecordDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Record from device"));
  auto* form = new QFormLayout;
  sourceBox_ = new QComboBox(this);
  sourceBox_->setObjectName(QStringLiteral("recordSource"));
  sourceBox_->setEditable(true);  // a URI the list does not show can be typed in
  sourceBox_->addItems(offeredSources());
  sourceBox_->setToolTip(tr("A live source: openni2://<URI> (segue plugins --devices lists them)"));
  auto* sourceRow = new QHBoxLayout;
  sourceRow->addWidget(sourceBox_, 1);
  previewButton_ = new QToolButton(this);
  previewButton_->setObjectName(QStringLiteral("recordPreview"));
  previewButton_->setText(tr("Preview"));
  previewButton_->setCheckable(true);
  previewButton_->setShortcut(QKeySequence(tr("Ctrl+P")));
  previewButton_->setToolTip(
      tr("Stream the device's depth as a point cloud before recording "
         "(Ctrl+P)"));
  sourceRow->addWidget(previewButton_);
  form->addRow(tr("Device"), sourceRow);
  framesBox_ = new QSpinBox(this);
  framesBox_->setObjectName(QStringLiteral("recordFrames"));
  framesBox_->setRange(1, 108000);
  framesBox_->setValue(300);
  framesBox_->setSuffix(tr(" frames"));
  form->addRow(tr("Length"), framesBox_);
  auto* folderRow = new QHBoxLayout;
  folderEdit_ = new QLineEdit(this);
  folderEdit_->setObjectName(QStringLiteral("recordFolder"));
  folderEdit_->setPlaceholderText(tr("new capture folder"));
  auto* browse = new QToolButton(this);
  browse->setText(tr("..."));
  folderRow->addWidget(folderEdit_, 1);
  folderRow->addWidget(browse);
  form->addRow(tr("Save as"), folderRow);
  oniBox_ = new QCheckBox(tr("Also write an .oni recording beside it"), this);
  form->addRow(QString(), oniBox_);
  registrationBox_ = new QCheckBox(tr("Register depth to colour"), this);
  registrationBox_->setObjectName(QStringLiteral("recordRegistration"));
  registrationBox_->setToolTip(
      tr("Ask the device to register its depth to its colour camera (OpenNI2 image "
         "registration), so the cloud can take the camera's colours; recording fails with the "
         "reason when the device cannot"));
  form->addRow(QString(), registrationBox_);
  fitBox_ = new QCheckBox(tr("Fit a skeleton to the person once recorded"), this);
  fitBox_->setObjectName(QStringLiteral("recordFitSkeleton"));
  fitBox_->setChecked(true);
  fitBox_->setToolTip(
      tr("The device gives depth only: after recording, the person is followed through the "
         "frames and a body is fitted to their points (as segue fit does), so the recording "
         "has a skeleton for the analysis. Its track is called \"fitted\"."));
  form->addRow(QString(), fitBox_);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  okButton_ = buttons->button(QDialogButtonBox::Ok);
  okButton_->setText(tr("Record"));
  preview_ = new DevicePreview(this);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(preview_, 1);
  layout->addWidget(buttons);

  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(browse, &QToolButton::clicked, this, [this] {
    const QString chosen =
        QFileDialog::getSaveFileName(this, tr("New capture folder"), folderEdit_->text());
    if (!chosen.isEmpty()) folderEdit_->setText(chosen);
  });
  connect(folderEdit_, &QLineEdit::textChanged, this, &RecordDialog::updateOk);
  connect(sourceBox_, &QComboBox::currentTextChanged, this, &RecordDialog::updateOk);
  connect(previewButton_, &QToolButton::toggled, this, &RecordDialog::setPreviewOn);
  connect(sourceBox_, &QComboBox::currentTextChanged, this, [this] {
    if (preview_->running()) preview_->start(source());  // follow the chosen device
  });
  connect(preview_, &DevicePreview::failed, this, [this] { previewButton_->setChecked(false); });
  updateOk();
}

RecordDialog::~RecordDialog() = default;

void RecordDialog::setPreviewOn(bool on) {
  if (previewButton_->isChecked() != on) previewButton_->setChecked(on);
  if (on && !source().isEmpty()) {
    if (!preview_->running()) preview_->start(source());
  } else {
    preview_->stop();
  }
}

void RecordDialog::done(int result) {
  preview_->stop();
  QDialog::done(result);
}

void RecordDialog::updateOk() {
  okButton_->setEnabled(!source().isEmpty() && !folderEdit_->text().trimmed().isEmpty());
  // Image registration is OpenNI2's; other sources have no such setting.
  registrationBox_->setEnabled(source().startsWith(QStringLiteral("openni2://")));
}

bool RecordDialog::fitSkeleton() const {
  return fitBox_->isChecked();
}

bool RecordDialog::registration() const {
  return registrationBox_->isEnabled() && registrationBox_->isChecked();
}

QString RecordDialog::sourceOf(const QString& entry) {
  // Offered entries carry a description after two spaces.
  const QString text = entry.trimmed();
  const int description = text.indexOf(QStringLiteral("  "));
  return description < 0 ? text : text.left(description);
}

QString RecordDialog::source() const {
  return sourceOf(sourceBox_->currentText());
}

std::int64_t RecordDialog::frames() const {
  return framesBox_->value();
}

std::filesystem::path RecordDialog::folder() const {
  return folderEdit_->text().trimmed().toStdString();
}

std::filesystem::path RecordDialog::oniFile() const {
  if (!oniBox_->isChecked()) return {};
  std::filesystem::path oni = folder();
  oni += ".oni";
  return oni;
}

}  // namespace segue::app
