#include "response/LivePersonFeed.h"

#include <Eigen/Geometry>

#include "segue/plugin/PluginRegistry.h"

namespace segue::app {

namespace {
constexpr int kFrameTimeoutMilliseconds = 3000;
}  // namespace

std::vector<Eigen::Vector3f> pointsAroundSkeleton(const DepthFrame& depth,
                                                  std::span<const Eigen::Vector3f> joints,
                                                  float reachMetres, int stride) {
  Eigen::AlignedBox3f near;
  for (const Eigen::Vector3f& joint : joints)
    if (joint.allFinite()) near.extend(joint);
  std::vector<Eigen::Vector3f> out;
  if (near.isEmpty()) return out;
  near.min() -= Eigen::Vector3f::Constant(reachMetres);
  near.max() += Eigen::Vector3f::Constant(reachMetres);
  std::vector<Eigen::Vector3f> all;
  depthToCloud(depth, all, {.stride = stride});
  for (const Eigen::Vector3f& point : all)
    if (near.contains(point)) out.push_back(point);
  return out;
}

LivePersonFeed::LivePersonFeed(QObject* parent) : QObject(parent) {}

LivePersonFeed::~LivePersonFeed() {
  stop();
}

void LivePersonFeed::start(const QString& source, bool cloud) {
  stop();
  source_ = source;
  stopping_ = false;
  finished_ = false;
  framesRead_ = 0;
  {
    std::lock_guard lock(mutex_);
    queued_.clear();
    cloud_.reset();
  }
  framesDropped_ = 0;
  thread_ = std::thread([this, source, cloud] { run(source, cloud); });
}

void LivePersonFeed::stop() {
  if (!thread_.joinable()) return;
  stopping_ = true;
  thread_.join();  // the thread waits at most one frame timeout for the device
}

std::vector<LivePersonFeed::Frame> LivePersonFeed::take() {
  std::lock_guard lock(mutex_);
  std::vector<Frame> out;
  out.swap(queued_);
  return out;
}

std::optional<std::vector<Eigen::Vector3f>> LivePersonFeed::takeCloud() {
  std::lock_guard lock(mutex_);
  std::optional<std::vector<Eigen::Vector3f>> out;
  out.swap(cloud_);
  return out;
}

void LivePersonFeed::run(QString source, bool cloud) {
  const auto fail = [this](const QString& message) {
    finished_ = true;
    QMetaObject::invokeMethod(
        this, [this, message] { emit failed(message); }, Qt::QueuedConnection);
  };
  auto preview = processPluginRegistry().openPreview(source.toStdString());
  if (!preview) {
    fail(QString::fromStdString(preview.status().describe()));
    return;
  }
  auto created = LivePersonStream::create(std::move(*preview));
  if (!created) {
    fail(QString::fromStdString(created.status().describe()));
    return;
  }
  LivePersonStream& stream = **created;
  fitting_ = stream.fitsSkeletons();

  // This thread reads the device; `fitter` turns the backlog into skeletons.
  std::mutex backlogMutex;
  std::condition_variable arrived;
  std::deque<LiveSourceFrame> backlog;
  bool readingDone = false;
  std::thread fitter([&] {
    for (;;) {
      LiveSourceFrame frame;
      {
        std::unique_lock lock(backlogMutex);
        arrived.wait(lock, [&] { return !backlog.empty() || readingDone || stopping_; });
        if (stopping_ || backlog.empty()) return;
        frame = std::move(backlog.front());
        backlog.pop_front();
      }
      auto next = stream.process(std::move(frame));
      if (!next) {
        stopping_ = true;  // the reader ends too
        fail(QString::fromStdString(next.status().describe()));
        return;
      }
      std::optional<std::vector<Eigen::Vector3f>> points;  // empty: nobody to show
      if (cloud) {
        points = next->hasSkeleton() ? pointsAroundSkeleton(next->depth, next->joints)
                                     : std::vector<Eigen::Vector3f>();
      }
      Frame out{next->time,   std::move(next->joints), std::move(next->states),
                next->source, std::move(next->fit),    next->fitSeconds};
      std::lock_guard lock(mutex_);
      if (queued_.size() >= kMaxQueued) queued_.erase(queued_.begin());
      queued_.push_back(std::move(out));
      if (points) cloud_ = std::move(points);
    }
  });
  QString readError;
  while (!stopping_) {
    auto frame = stream.read(kFrameTimeoutMilliseconds);
    if (stopping_) break;
    if (!frame) {
      readError = QString::fromStdString(frame.status().describe());
      break;
    }
    ++framesRead_;
    {
      std::lock_guard lock(backlogMutex);
      if (backlog.size() >= kMaxBacklog) {
        backlog.pop_front();
        ++framesDropped_;
      }
      backlog.push_back(std::move(*frame));
    }
    arrived.notify_one();
  }
  {
    std::lock_guard lock(backlogMutex);
    readingDone = true;
    if (!readError.isEmpty()) backlog.clear();
  }
  arrived.notify_one();
  fitter.join();
  if (!readError.isEmpty() && !stopping_) {
    fail(readError);
    return;
  }
  finished_ = true;
}

}  // namespace segue::app
