#pragma once
// File > Record from device: which live source (every importer's connected devices, or a URI
// typed in), a live preview of it as a point cloud, how many frames, and where the new native
// capture goes (optionally also an .oni file through OpenNI2's recorder).

#include <QDialog>
#include <QStringList>

#include <cstdint>
#include <filesystem>

class QCheckBox;
class QComboBox;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QToolButton;

namespace segue::app {

class DevicePreview;

class RecordDialog final : public QDialog {
 public:
  explicit RecordDialog(QWidget* parent = nullptr);
  ~RecordDialog() override;

  // The preview streams the chosen source until the dialog closes or records (the device is
  // released first, so the recording can open it).
  void setPreviewOn(bool on);
  DevicePreview* preview() const { return preview_; }
  void done(int result) override;

  QString source() const;
  std::int64_t frames() const;
  std::filesystem::path folder() const;
  std::filesystem::path oniFile() const;  // empty unless asked for: <folder>.oni
  // Ask an OpenNI2 device to register its depth to its colour camera.
  bool registration() const;
  // Fit a skeleton to the person in the recording (devices give depth only).
  bool fitSkeleton() const;

  // The sources offered: each importer's connected devices ("<uri>  (<vendor> <name>)"), then
  // OpenNI2's Dummy test device when the OpenNI2 plugin is loaded.
  static QStringList offeredSources();
  // The source of an offered entry (or of a typed URI): the text before its description.
  static QString sourceOf(const QString& entry);

 private:
  void updateOk();

  QComboBox* sourceBox_ = nullptr;
  QSpinBox* framesBox_ = nullptr;
  QLineEdit* folderEdit_ = nullptr;
  QCheckBox* oniBox_ = nullptr;
  QCheckBox* registrationBox_ = nullptr;
  QCheckBox* fitBox_ = nullptr;
  QToolButton* previewButton_ = nullptr;
  DevicePreview* preview_ = nullptr;
  QPushButton* okButton_ = nullptr;
};

}  // namespace segue::app
