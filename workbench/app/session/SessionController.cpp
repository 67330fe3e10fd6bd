#include "session/SessionController.h"

#include <QSettings>

#include <algorithm>
#include <string>

#include "segue/capture/NativeFormat.h"
#include "segue/fitting/CaptureFitting.h"
#include "segue/plugin/PluginRegistry.h"

namespace segue::app {

namespace {
constexpr int kMaxRecentFiles = 8;

QString qs(const std::string& text) {
  return QString::fromStdString(text);
}
QString qs(const std::filesystem::path& path) {
  return QString::fromStdString(path.string());
}
}  // namespace

SessionController::SessionController(QObject* parent)
    : QObject(parent), session_(std::make_shared<Session>("untitled")) {
  qRegisterMetaType<segue::app::FrameRef>();
  connect(&loader_, &JobSlot::finished, this, &SessionController::startNextOpen);
  connect(&loader_, &JobSlot::cancelled, this, &SessionController::startNextOpen);
}

void SessionController::openSession(const std::filesystem::path& file) {
  openQueue_.push_back({.session = true, .path = file});
  startNextOpen();
}

void SessionController::openCapture(const std::filesystem::path& path) {
  openQueue_.push_back({.session = false, .path = path});
  startNextOpen();
}

void SessionController::startNextOpen() {
  if (loader_.running() || openQueue_.empty()) return;
  const OpenRequest request = openQueue_.front();
  openQueue_.pop_front();
  if (request.start) {
    request.start();
  } else if (request.session) {
    readSessionNow(request.path);
  } else {
    readCaptureNow(request.path);
  }
}

std::shared_ptr<const Capture> SessionController::capture(int index) const {
  if (index < 0 || index >= captureCount()) return nullptr;
  return session_->captures()[static_cast<std::size_t>(index)].capture;
}

QString SessionController::captureName(int index) const {
  if (index < 0 || index >= captureCount()) return {};
  return qs(session_->captures()[static_cast<std::size_t>(index)].name);
}

void SessionController::newSession() {
  openQueue_.clear();
  loader_.cancel();
  adoptSession(std::make_shared<Session>("untitled"));
}

void SessionController::readSessionNow(const std::filesystem::path& file) {
  loader_.start([this, file](const ProgressReporter& progress) -> std::function<void()> {
    auto read = std::make_shared<Result<Session>>(readSession(file, progress));
    return [this, read, file] {
      if (!read->isOk()) {
        emit failed(tr("Cannot open session"), qs(read->status().describe()));
        return;
      }
      adoptSession(std::make_shared<Session>(std::move(*read).value()));
      rememberRecentFile(qs(file));
    };
  });
}

void SessionController::readCaptureNow(const std::filesystem::path& path) {
  loader_.start([this, path](const ProgressReporter& progress) -> std::function<void()> {
    progress.report(0.0, "reading " + path.filename().string());
    auto read = std::make_shared<Result<Capture>>(segue::openCapture(path));
    return [this, read, path] {
      if (!read->isOk()) {
        emit failed(tr("Cannot open capture"), qs(read->status().describe()));
        return;
      }
      auto capture = std::make_shared<Capture>(std::move(*read).value());
      // The session keeps capture names unique: number a second capture of the same name.
      const std::string base = capture->name();
      for (int k = 2; session_->findCapture(capture->name()) != nullptr; ++k) {
        capture->setName(base + " " + std::to_string(k));
      }
      const Status added = session_->addCapture(capture, std::filesystem::absolute(path));
      if (!added) {
        emit failed(tr("Cannot add capture"), qs(added.describe()));
        return;
      }
      rememberRecentFile(qs(path));
      setModified(true);
      emit sessionChanged();
      if (primary_.capture < 0) setPrimary(openingFrame(captureCount() - 1));
      if (secondary_.capture < 0) setSecondary(openingFrame(captureCount() - 1));
    };
  });
}

void SessionController::recordCapture(const QString& source, std::int64_t frames,
                                      const std::filesystem::path& folder,
                                      const std::filesystem::path& oniFile, bool registration,
                                      bool fitSkeleton) {
  openQueue_.push_back({.start = [this, uri = source.toStdString(), frames, folder, oniFile,
                                  registration, fitSkeleton] {
    recordCaptureNow(uri, frames, folder, oniFile, registration, fitSkeleton);
  }});
  startNextOpen();
}

void SessionController::recordCaptureNow(const std::string& uri, std::int64_t frames,
                                         const std::filesystem::path& folder,
                                         const std::filesystem::path& oniFile, bool registration,
                                         bool fitSkeleton) {
  loader_.start([this, uri, frames, folder, oniFile, registration,
                 fitSkeleton](const ProgressReporter& progress) -> std::function<void()> {
    auto outcome = std::make_shared<Status>();
    auto fitNote = std::make_shared<std::string>();  // why no skeleton was fitted, if not
    std::error_code error;
    if (std::filesystem::exists(folder, error)) {
      *outcome =
          Status(StatusCode::InvalidArgument, "the capture folder exists already; choose a new one",
                 Location{.file = folder.string()});
    } else {
      progress.report(0.0, "recording " + std::to_string(frames) + " frames from " + uri);
      PluginOptions options;
      options.set("frames", std::to_string(frames));
      if (!oniFile.empty()) options.set("record_oni", oniFile.string());
      if (registration) options.set("registration", "1");
      auto recorded = processPluginRegistry().open(uri, options);
      if (!recorded) {
        *outcome = recorded.status();
      } else {
        Capture& capture = *recorded;
        if (fitSkeleton && capture.hasDepth() && capture.track(TrackRole::Sensor) == nullptr) {
          // Depth only: the fitted skeleton is what the analysis will run on.
          progress.report(0.4, "fitting a skeleton to " + folder.filename().string());
          auto fit = fitCapture(capture, PersonSegmenterOptions{}, SkeletonFittingOptions{},
                                progress.stage(0.4, 0.8));
          if (fit) {
            capture.tracks().push_back(std::move(fit->track));
          } else {
            *fitNote = fit.status().describe();
          }
        }
        progress.report(0.8, "writing " + folder.filename().string());
        *outcome = writeNativeCapture(capture, folder, {}, progress.stage(0.8, 1.0));
      }
    }
    return [this, outcome, fitNote, folder] {
      if (!outcome->isOk()) {
        emit failed(tr("Cannot record"), qs(outcome->describe()));
        return;
      }
      openCapture(folder);  // added like any capture folder, after this job
      if (!fitNote->empty()) {
        emit failed(tr("Recorded without a skeleton"),
                    tr("The recording was saved, but no skeleton could be fitted to it: %1")
                        .arg(qs(*fitNote)));
      }
    };
  });
}

void SessionController::fitCaptureAs(int index, const std::filesystem::path& folder) {
  const std::shared_ptr<const Capture> shown = capture(index);
  if (!shown) return;
  const std::filesystem::path source =
      session_->resolve(session_->captures()[static_cast<std::size_t>(index)].path);
  openQueue_.push_back({.start = [this, source, folder, name = shown->name()] {
    loader_.start(
        [this, source, folder, name](const ProgressReporter& progress) -> std::function<void()> {
          auto outcome = std::make_shared<Status>();
          std::error_code error;
          if (std::filesystem::exists(folder, error)) {
            *outcome = Status(StatusCode::InvalidArgument,
                              "the capture folder exists already; choose a new one",
                              Location{.file = folder.string()});
          } else if (source.empty()) {
            *outcome = Status(StatusCode::InvalidArgument,
                              "the capture has no source on disk to read its frames from",
                              Location{.file = name});
          } else {
            progress.report(0.0, "reading " + source.filename().string());
            auto read = segue::openCapture(source);
            if (!read) {
              *outcome = read.status();
            } else {
              Capture& fitted = *read;
              fitted.setName(name + " fitted");
              progress.report(0.05, "fitting a skeleton to " + name);
              auto fit = fitCapture(fitted, PersonSegmenterOptions{}, SkeletonFittingOptions{},
                                    progress.stage(0.05, 0.8));
              if (!fit) {
                *outcome = fit.status();
              } else {
                std::erase_if(fitted.tracks(),
                              [](const SkeletonTrack& t) { return t.role() == TrackRole::Fitted; });
                fitted.tracks().push_back(std::move(fit->track));
                progress.report(0.8, "writing " + folder.filename().string());
                *outcome = writeNativeCapture(fitted, folder, {}, progress.stage(0.8, 1.0));
              }
            }
          }
          return [this, outcome, folder] {
            if (!outcome->isOk()) {
              emit failed(tr("Cannot fit a skeleton"), qs(outcome->describe()));
              return;
            }
            openCapture(folder);
          };
        });
  }});
  startNextOpen();
}

void SessionController::open(const std::filesystem::path& path) {
  if (const auto sessionFile = findSessionFile(path)) {
    openSession(*sessionFile);
  } else {
    openCapture(path);
  }
}

bool SessionController::saveAs(const std::filesystem::path& file) {
  const Status written = writeSession(*session_, file);
  if (!written) {
    emit failed(tr("Cannot save session"), qs(written.describe()));
    return false;
  }
  rememberRecentFile(qs(file));
  setModified(false);
  emit saved(qs(file));
  return true;
}

bool SessionController::save() {
  if (!hasFile()) return false;
  return saveAs(session_->filePath());
}

void SessionController::adoptSession(std::shared_ptr<Session> session) {
  session_ = std::move(session);
  primary_ = openingFrame(captureCount() > 0 ? 0 : -1);
  // The second view starts on the second capture when there is one: side-by-side comparison.
  secondary_ = openingFrame(captureCount() > 1 ? 1 : primary_.capture);
  setModified(false);
  emit sessionChanged();
  emit primaryChanged(primary_);
  emit secondaryChanged(secondary_);
}

FrameRef SessionController::openingFrame(int index) const {
  const auto opened = capture(index);
  if (!opened) return clamped({.capture = index, .frame = 0});
  // A capture opens on a frame with something to show: frame 0 has its depth cloud, but a
  // skeleton-only capture (MSRC-12 starts with ~20 empty frames) opens on its first skeleton.
  std::int64_t frame = 0;
  if (!opened->hasDepth() && !opened->tracks().empty()) {
    frame = std::max<std::int64_t>(0, opened->tracks().front().nextFrameWithSkeleton(0));
  }
  return clamped({.capture = index, .frame = frame});
}

FrameRef SessionController::clamped(FrameRef ref) const {
  const auto selected = capture(ref.capture);
  if (!selected) return {};
  const std::int64_t last = std::max<std::int64_t>(0, selected->frameCount() - 1);
  ref.frame = std::clamp<std::int64_t>(ref.frame, 0, last);
  return ref;
}

void SessionController::setPrimary(FrameRef ref) {
  ref = clamped(ref);
  if (ref == primary_) return;
  primary_ = ref;
  emit primaryChanged(primary_);
}

void SessionController::setPrimaryFrame(std::int64_t frame) {
  setPrimary({.capture = primary_.capture, .frame = frame});
}

void SessionController::stepPrimary(std::int64_t delta) {
  setPrimaryFrame(primary_.frame + delta);
}

void SessionController::setSecondary(FrameRef ref) {
  ref = clamped(ref);
  if (ref == secondary_) return;
  secondary_ = ref;
  emit secondaryChanged(secondary_);
}

void SessionController::setModified(bool modified) {
  if (modified == modified_) return;
  modified_ = modified;
  emit modifiedChanged(modified_);
}

QStringList SessionController::recentFiles() {
  return QSettings().value(QStringLiteral("recentFiles")).toStringList();
}

void SessionController::rememberRecentFile(const QString& path) {
  QStringList files = recentFiles();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > kMaxRecentFiles)
    files.removeLast();
  QSettings().setValue(QStringLiteral("recentFiles"), files);
  emit recentFilesChanged();
}

}  // namespace segue::app
