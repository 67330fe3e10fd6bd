#pragma once
// A live device's depth as a point cloud, streaming until stopped: the preview of File >
// Record from device. Frames are read and turned into points on a thread of its own; the view
// takes the newest one at each turn of the event loop and drops the rest, so a slow renderer
// shows fewer frames but never falls behind the device.

#include <QWidget>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

#include <vtkNew.h>

#include "segue/render/ColorMap.h"

class QLabel;
class QVTKOpenGLNativeWidget;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace segue::render {
class CaptureScene;
}

namespace segue::app {

class DevicePreview final : public QWidget {
  Q_OBJECT

 public:
  explicit DevicePreview(QWidget* parent = nullptr);
  ~DevicePreview() override;

  // Opens `source` (a live source an importer accepts, e.g. openni2://Dummy) and streams it.
  // A running preview is stopped first. Failures show in the status line and as failed().
  void start(const QString& source);
  // Stops streaming and releases the device (blocks until the reading thread has ended).
  void stop();
  bool running() const { return thread_.joinable(); }

  // Frames shown since start(), and the points of the last one (for tests and the status).
  std::int64_t framesShown() const { return framesShown_; }
  std::int64_t pointCount() const;
  QString statusText() const;

 signals:
  void failed(const QString& message);

 private:
  struct Latest;
  void readFrames(QString source);
  void showLatest();

  QLabel* status_ = nullptr;
  QVTKOpenGLNativeWidget* vtkWidget_ = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkRenderer> renderer_;
  std::unique_ptr<render::CaptureScene> scene_;

  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::shared_ptr<Latest> latest_;  // shared with the thread; guarded by its mutex
  std::int64_t framesShown_ = 0;
  bool cameraPlaced_ = false;
  double startedAt_ = 0.0;  // seconds, steady clock
};

}  // namespace segue::app
