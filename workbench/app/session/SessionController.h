#pragma once
// The open session and what the user is looking at: which capture, which frame, in the main
// capture view and in the second one. Widgets read it and ask it to change; it reads and
// writes files off the GUI thread and says what happened through signals.

#include <QObject>
#include <QString>
#include <QStringList>

#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>

#include "runtime/JobSlot.h"
#include "segue/session/Session.h"

namespace segue::app {

// A frame of a capture of the session.
struct FrameRef {
  int capture = -1;  // index into the session's captures; -1: none
  std::int64_t frame = 0;
  bool operator==(const FrameRef&) const = default;
};

class SessionController : public QObject {
  Q_OBJECT

 public:
  explicit SessionController(QObject* parent = nullptr);

  const Session& session() const { return *session_; }
  bool hasFile() const { return !session_->filePath().empty(); }
  bool modified() const { return modified_; }
  int captureCount() const { return static_cast<int>(session_->captures().size()); }
  // Loaded captures, shareable with workers (never modified after loading).
  std::shared_ptr<const Capture> capture(int index) const;
  QString captureName(int index) const;

  FrameRef primary() const { return primary_; }
  FrameRef secondary() const { return secondary_; }

  // Reads in the background; on failure the session stays as it was and failed() says why.
  // Requests queue up and run one after another (dropping several files opens them all).
  void openSession(const std::filesystem::path& file);
  // Adds a capture (any format openCapture knows) to the session.
  void openCapture(const std::filesystem::path& path);
  // Records `frames` depth frames from a live source (an importer's, e.g.
  // "openni2://<URI>"), writes them as a native capture `folder` (which must not exist yet),
  // and adds it to the session; with `oniFile`, OpenNI2's recorder writes that too, and with
  // `registration` the device is asked to register its depth to its colour camera. In the
  // background, like opening; failed() says why nothing was added.
  void recordCapture(const QString& source, std::int64_t frames,
                     const std::filesystem::path& folder, const std::filesystem::path& oniFile = {},
                     bool registration = false, bool fitSkeleton = false);
  // Fits a skeleton to the person in capture `index` (read again from its source) and writes it
  // with the fitted track as a new capture `folder`, which is then added to the session: for
  // depth-only captures opened from a device recording, an .oni file or depth frames.
  void fitCaptureAs(int index, const std::filesystem::path& folder);
  // Opens a session file, or adds a capture, depending on what `path` is.
  void open(const std::filesystem::path& path);
  // Atomic (Session.h). Returns false and emits failed() when the write fails.
  bool saveAs(const std::filesystem::path& file);
  bool save();
  void newSession();
  bool busy() const { return loader_.running() || !openQueue_.empty(); }

  // Selection. Frames are clamped to the capture; an invalid capture selects nothing.
  void setPrimary(FrameRef ref);
  void setPrimaryFrame(std::int64_t frame);
  void setSecondary(FrameRef ref);
  void stepPrimary(std::int64_t delta);

  JobSlot& loader() { return loader_; }
  // The session's parameters, for the parameters panel to load from and store into.
  ParameterSet& parameters() { return session_->parameters(); }
  void markModified() { setModified(true); }

  static QStringList recentFiles();
  void rememberRecentFile(const QString& path);

 signals:
  // A different session is open (or its captures changed).
  void sessionChanged();
  void primaryChanged(segue::app::FrameRef ref);
  void secondaryChanged(segue::app::FrameRef ref);
  void failed(const QString& title, const QString& message);
  void saved(const QString& file);
  void modifiedChanged(bool modified);
  void recentFilesChanged();

 private:
  struct OpenRequest {
    bool session = false;
    std::filesystem::path path;
    std::function<void()> start;  // set: a recording, started as it is
  };
  void startNextOpen();
  void readSessionNow(const std::filesystem::path& file);
  void recordCaptureNow(const std::string& uri, std::int64_t frames,
                        const std::filesystem::path& folder, const std::filesystem::path& oniFile,
                        bool registration, bool fitSkeleton);
  void readCaptureNow(const std::filesystem::path& path);
  void adoptSession(std::shared_ptr<Session> session);
  FrameRef clamped(FrameRef ref) const;
  // Where a view starts on capture `index`: its first frame with something to show.
  FrameRef openingFrame(int index) const;
  void setModified(bool modified);

  std::shared_ptr<Session> session_;
  FrameRef primary_;
  FrameRef secondary_;
  bool modified_ = false;
  JobSlot loader_{QStringLiteral("open")};
  std::deque<OpenRequest> openQueue_;
};

}  // namespace segue::app

Q_DECLARE_METATYPE(segue::app::FrameRef)
