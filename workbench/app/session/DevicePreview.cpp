#include "session/DevicePreview.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <QLabel>
#include <QLocale>
#include <QPointer>
#include <QVBoxLayout>

#include <chrono>
#include <optional>

#include "runtime/GuiTaskQueue.h"
#include "runtime/OpenGlProbe.h"
#include "segue/capture/DepthFrame.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/render/CaptureScene.h"
#include "segue/render/ScenePolyData.h"

namespace segue::app {

namespace {

constexpr int kFrameTimeoutMilliseconds = 3000;
constexpr int kStride = 2;  // every second pixel in u and v: a quarter of the points, smooth

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

// The newest frame the thread has made, waiting for the GUI.
struct DevicePreview::Latest {
  std::mutex mutex;
  bool fresh = false;  // made and not shown yet
  std::vector<Eigen::Vector3f> points;
  std::vector<render::Rgb> colours;
  int width = 0;
  int height = 0;
  std::int64_t framesRead = 0;
  std::int64_t pointsShown = 0;
  QString error;
};

DevicePreview::DevicePreview(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  status_ = new QLabel(tr("Preview off"), this);
  status_->setObjectName(QStringLiteral("previewStatus"));
  layout->addWidget(status_);
  vtkWidget_ = makeLiveSceneWidget(this, *window_, *renderer_, QSize(320, 240));
  scene_ = std::make_unique<render::CaptureScene>(renderer_);
  layout->addWidget(vtkWidget_, 1);
}

DevicePreview::~DevicePreview() {
  stop();
}

void DevicePreview::start(const QString& source) {
  stop();
  stopping_ = false;
  latest_ = std::make_shared<Latest>();
  framesShown_ = 0;
  cameraPlaced_ = false;
  startedAt_ = steadySeconds();
  scene_->clearCloud();
  status_->setText(tr("Opening %1 ...").arg(source));
  thread_ = std::thread([this, source] { readFrames(source); });
}

void DevicePreview::stop() {
  if (!thread_.joinable()) return;
  stopping_ = true;
  thread_.join();  // the thread waits at most one frame timeout for the device
  status_->setText(tr("Preview off"));
}

std::int64_t DevicePreview::pointCount() const {
  return scene_->cloudPointCount();
}

QString DevicePreview::statusText() const {
  return status_->text();
}

void DevicePreview::readFrames(QString source) {
  const std::shared_ptr<Latest> latest = latest_;
  const auto fail = [&](const QString& message) {
    {
      std::lock_guard lock(latest->mutex);
      latest->error = message;
    }
    QMetaObject::invokeMethod(
        this, [this] { showLatest(); }, Qt::QueuedConnection);
  };
  auto preview = processPluginRegistry().openPreview(source.toStdString());
  if (!preview) {
    fail(QString::fromStdString(preview.status().describe()));
    return;
  }
  std::optional<render::ValueRange> range;  // fixed at the first frame, so colours hold still
  std::vector<Eigen::Vector3f> points;
  while (!stopping_) {
    auto frame = (*preview)->nextFrame(kFrameTimeoutMilliseconds);
    if (stopping_) break;
    if (!frame) {
      fail(QString::fromStdString(frame.status().describe()));
      return;
    }
    depthToCloud(frame->depth, points, CloudOptions{.stride = kStride});
    if (!range || !range->valid()) range = render::depthRange(points);
    std::vector<render::Rgb> colours = render::colourByDepth(points, *range);
    bool wanted = false;
    {
      std::lock_guard lock(latest->mutex);
      wanted = !latest->fresh;  // the GUI took the last one: ask it to show this one
      latest->fresh = true;
      latest->points.swap(points);
      latest->colours = std::move(colours);
      latest->width = frame->depth.width();
      latest->height = frame->depth.height();
      ++latest->framesRead;
    }
    if (wanted) {
      QMetaObject::invokeMethod(
          this, [this] { showLatest(); }, Qt::QueuedConnection);
    }
  }
}

void DevicePreview::showLatest() {
  if (!latest_) return;
  std::vector<Eigen::Vector3f> points;
  std::vector<render::Rgb> colours;
  int width = 0, height = 0;
  std::int64_t framesRead = 0;
  QString error;
  {
    std::lock_guard lock(latest_->mutex);
    error = latest_->error;
    if (latest_->fresh) {
      points.swap(latest_->points);
      colours.swap(latest_->colours);
      latest_->fresh = false;
    }
    width = latest_->width;
    height = latest_->height;
    framesRead = latest_->framesRead;
  }
  if (!error.isEmpty()) {
    status_->setText(tr("Preview stopped: %1").arg(error));
    if (thread_.joinable()) thread_.join();  // the thread has returned after reporting
    emit failed(error);
    return;
  }
  if (points.empty() && framesRead == 0) return;
  scene_->setCloud(points, colours);
  ++framesShown_;
  const double seconds = std::max(1e-3, steadySeconds() - startedAt_);
  status_->setText(tr("Live: %1 x %2 depth · %3 points · %4 frames/s read, %5 shown")
                       .arg(width)
                       .arg(height)
                       .arg(QLocale().toString(static_cast<qlonglong>(points.size())))
                       .arg(static_cast<double>(framesRead) / seconds, 0, 'f', 1)
                       .arg(static_cast<double>(framesShown_) / seconds, 0, 'f', 1));
  if (!cameraPlaced_ && !points.empty()) {
    scene_->resetCamera();
    cameraPlaced_ = true;
  }
  GuiTaskQueue::instance().enqueue(this, [this] { window_->Render(); });
}

}  // namespace segue::app
