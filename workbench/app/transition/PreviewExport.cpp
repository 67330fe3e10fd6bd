#include "transition/PreviewExport.h"

#include <filesystem>

#include "segue/animation/Bvh.h"
#include "segue/animation/Gltf.h"
#include "segue/render/AnimationExport.h"
#include "transition/TransitionPreview.h"

namespace segue::app {

PreviewExport::PreviewExport(QObject* parent) : QObject(parent) {
  timer_.setInterval(0);
  connect(&timer_, &QTimer::timeout, this, &PreviewExport::step);
}

PreviewExport::~PreviewExport() = default;

bool PreviewExport::startPngSequence(const PlayedPreview* preview, const QString& folder, int width,
                                     int height, QString* error) {
  return start(preview, folder, QString(), width, height, error);
}

bool PreviewExport::startVideo(const PlayedPreview* preview, const QString& file, int width,
                               int height, QString* error) {
  return start(preview, QString(), file, width, height, error);
}

bool PreviewExport::start(const PlayedPreview* preview, const QString& folder,
                          const QString& videoFile, int width, int height, QString* error) {
  auto fail = [error](const QString& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (preview == nullptr) return fail(tr("nothing to export: no preview"));
  if (running()) return fail(tr("an export is running"));
  const render::AnimationRenderOptions options{.width = width, .height = height};
  auto renderer = render::AnimationRenderer::create(preview->animator->rig().jointSet(),
                                                    preview->result.positions, options);
  if (!renderer) return fail(QString::fromStdString(renderer.status().describe()));
  return startFrames(std::move(renderer).value(), folder, videoFile, preview->result.sampleRate,
                     error);
}

bool PreviewExport::startVideoOf(std::unique_ptr<render::AnimationFrames> frames,
                                 const QString& file, double fps, QString* error) {
  if (running()) {
    if (error != nullptr) *error = tr("an export is running");
    return false;
  }
  return startFrames(std::move(frames), QString(), file, fps, error);
}

bool PreviewExport::startFrames(std::unique_ptr<render::AnimationFrames> frames,
                                const QString& folder, const QString& videoFile, double fps,
                                QString* error) {
  if (!videoFile.isEmpty()) {
    auto video = render::AnimationVideoWriter::open(*frames, videoFile.toStdString(), fps);
    if (!video) {
      if (error != nullptr) *error = QString::fromStdString(video.status().describe());
      return false;
    }
    video_ = std::move(video).value();
  } else {
    std::error_code ignored;
    std::filesystem::create_directories(folder.toStdString(), ignored);
  }
  renderer_ = std::move(frames);
  folder_ = folder;
  target_ = videoFile.isEmpty() ? folder : videoFile;
  frame_ = 0;
  timer_.start();
  return true;
}

void PreviewExport::step() {
  Status status;
  if (video_) {
    status = video_->writeFrame(frame_);
  } else {
    status = render::writeAnimationFramePng(
        *renderer_, frame_, render::sequenceFramePath(folder_.toStdString(), "frame", frame_));
  }
  ++frame_;
  const bool done = frame_ >= renderer_->frameCount();
  if (status.isOk() && !done) {
    emit progress(
        static_cast<double>(frame_) / static_cast<double>(renderer_->frameCount()),
        tr("writing %1, frame %2 of %3").arg(target_).arg(frame_).arg(renderer_->frameCount()));
  }
  if (status.isOk() && done && video_) status = video_->finish();
  if (!status.isOk() || done) {
    timer_.stop();
    const std::int64_t frames = renderer_->frameCount();
    video_.reset();
    renderer_.reset();
    emit finished(status.isOk(), status.isOk()
                                     ? tr("%1 frames written to %2").arg(frames).arg(target_)
                                     : QString::fromStdString(status.describe()));
  }
}

void PreviewExport::cancel() {
  if (!running()) return;
  timer_.stop();
  video_.reset();  // before finish(): the partial video is removed
  renderer_.reset();
  emit finished(false, tr("writing %1: cancelled").arg(target_));
}

bool PreviewExport::writeBvh(const PlayedPreview* preview, const QString& file, QString* error) {
  if (preview == nullptr) {
    if (error != nullptr) *error = tr("nothing to export: no preview");
    return false;
  }
  const Status written = segue::writeBvh(file.toStdString(), preview->animator->rig(),
                                         preview->result.poses, preview->result.sampleRate);
  if (!written.isOk() && error != nullptr) *error = QString::fromStdString(written.describe());
  return written.isOk();
}

bool PreviewExport::writeGltf(const PlayedPreview* preview, const QString& file, QString* error) {
  if (preview == nullptr) {
    if (error != nullptr) *error = tr("nothing to export: no preview");
    return false;
  }
  const Status written =
      segue::writeGltf(file.toStdString(), preview->animator->rig(), preview->result.poses,
                       preview->result.sampleRate, {.animationName = "transition"});
  if (!written.isOk() && error != nullptr) *error = QString::fromStdString(written.describe());
  return written.isOk();
}

}  // namespace segue::app
