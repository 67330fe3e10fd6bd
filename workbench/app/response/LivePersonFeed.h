#pragma once
// A live source watched as the person of the Response panel. One thread reads the device, a
// second gives each frame its person's skeleton (LivePersonStream: the device's own, or one
// fitted to the depth), so that a fit slower than the device for a while (a fresh start after
// the person was lost) delays frames instead of losing them; a backlog over a second drops the
// oldest. Each skeleton is queued for the GUI and the depth points around the newest one kept
// for the view. The GUI drains the queue at its own pace: every skeleton frame reaches the
// recogniser in order, and a slow view shows fewer clouds but never falls behind.

#include <QObject>
#include <QString>

#include <Eigen/Core>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "segue/capture/DepthFrame.h"
#include "segue/fitting/LivePersonStream.h"

namespace segue::app {

// The depth points within `reachMetres` of the box around `joints` (every `stride`-th pixel):
// the person and what they hold, without segmenting.
std::vector<Eigen::Vector3f> pointsAroundSkeleton(const DepthFrame& depth,
                                                  std::span<const Eigen::Vector3f> joints,
                                                  float reachMetres = 0.25F, int stride = 2);

class LivePersonFeed final : public QObject {
  Q_OBJECT

 public:
  struct Frame {
    double time = 0.0;                    // seconds since the stream's first frame
    std::vector<Eigen::Vector3f> joints;  // Kinect v1; empty: no skeleton in this frame
    std::vector<TrackingState> states;
    LiveSkeletonSource source = LiveSkeletonSource::Fitted;
    std::optional<LiveFit> fit;
    double fitSeconds = 0.0;
  };

  explicit LivePersonFeed(QObject* parent = nullptr);
  ~LivePersonFeed() override;

  // Opens `source` (a live source an importer accepts, e.g. openni2://Dummy) and reads it until
  // stop(). `cloud`: also keep the points around each skeleton.
  void start(const QString& source, bool cloud);
  // Stops reading and releases the device (blocks until the thread has ended).
  void stop();
  bool running() const { return thread_.joinable() && !finished_; }
  QString source() const { return source_; }

  // The frames read since the last call, oldest first.
  std::vector<Frame> take();
  // The newest cloud, when one came since the last call.
  std::optional<std::vector<Eigen::Vector3f>> takeCloud();
  std::int64_t framesRead() const { return framesRead_; }
  // Frames the device gave that were dropped because the fit was over a second behind.
  std::int64_t framesDropped() const { return framesDropped_; }
  bool fitting() const { return fitting_; }

 signals:
  // The device could not be opened or stopped giving frames; reading has ended.
  void failed(const QString& message);

 private:
  void run(QString source, bool cloud);

  // More queued frames than this (a GUI stalled for seconds) drops the oldest.
  static constexpr std::size_t kMaxQueued = 900;
  // Device frames waiting for the fit: a second at 30 frames/s.
  static constexpr std::size_t kMaxBacklog = 30;

  QString source_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> finished_{false};
  std::atomic<bool> fitting_{false};
  std::atomic<std::int64_t> framesRead_{0};
  std::atomic<std::int64_t> framesDropped_{0};
  std::mutex mutex_;  // guards the two below
  std::vector<Frame> queued_;
  std::optional<std::vector<Eigen::Vector3f>> cloud_;
};

}  // namespace segue::app
