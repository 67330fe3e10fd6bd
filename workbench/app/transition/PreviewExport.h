#pragma once
// Writes a played transition preview as a PNG sequence or a video (.ogv, .mp4), one frame per
// event-loop turn so that the workbench stays responsive, or as BVH at once; and any other
// animation's frames as a video the same way (the graph player's walk of clouds). The same code
// as the command line (render/AnimationExport.h, core Bvh.h); finished() says how it went.

#include <QObject>
#include <QString>
#include <QTimer>

#include <cstdint>
#include <memory>

namespace segue::render {
class AnimationFrames;
class AnimationVideoWriter;
}  // namespace segue::render

namespace segue::app {

struct PlayedPreview;

class PreviewExport : public QObject {
  Q_OBJECT

 public:
  explicit PreviewExport(QObject* parent = nullptr);
  ~PreviewExport() override;

  // Start writing `preview` (which is copied from: it may change while the export runs). False
  // with `error` when nothing could start: no preview, an export already running, a bad size
  // or an unwritable video file.
  bool startPngSequence(const PlayedPreview* preview, const QString& folder, int width, int height,
                        QString* error);
  bool startVideo(const PlayedPreview* preview, const QString& file, int width, int height,
                  QString* error);
  // Any animation's frames as a video at `fps` frames a second.
  bool startVideoOf(std::unique_ptr<render::AnimationFrames> frames, const QString& file,
                    double fps, QString* error);
  static bool writeBvh(const PlayedPreview* preview, const QString& file, QString* error);
  // The preview as a glTF 2.0 skinned skeleton animation (.glb).
  static bool writeGltf(const PlayedPreview* preview, const QString& file, QString* error);
  bool running() const { return renderer_ != nullptr; }
  // Stops a running export; a video abandoned this way leaves no file. finished() says so.
  void cancel();

 signals:
  // After every frame written: the share done and what is being written.
  void progress(double fraction, const QString& message);
  void finished(bool ok, const QString& message);

 private:
  bool start(const PlayedPreview* preview, const QString& folder, const QString& videoFile,
             int width, int height, QString* error);
  bool startFrames(std::unique_ptr<render::AnimationFrames> frames, const QString& folder,
                   const QString& videoFile, double fps, QString* error);
  void step();

  std::unique_ptr<render::AnimationFrames> renderer_;
  std::unique_ptr<render::AnimationVideoWriter> video_;
  QString folder_;
  QString target_;
  std::int64_t frame_ = 0;
  QTimer timer_;
};

}  // namespace segue::app
