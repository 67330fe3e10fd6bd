#include "segue/fitting/LivePersonStream.h"

#include <algorithm>
#include <chrono>
#include <string>

#include "segue/skeleton/JointSet.h"

namespace segue {

Result<std::unique_ptr<LivePersonStream>> LivePersonStream::create(
    std::unique_ptr<LivePreview> source, const LiveFittingOptions& fitting) {
  if (!source) return Status(StatusCode::InvalidArgument, "live person: no source to read");
  std::unique_ptr<LiveSkeletonFitter> fitter;
  if (!source->givesSkeletons()) {
    auto created = LiveSkeletonFitter::create(fitting);
    if (!created) return created.status();
    fitter = std::move(*created);
  }
  return std::unique_ptr<LivePersonStream>(
      new LivePersonStream(std::move(source), std::move(fitter)));
}

LivePersonStream::LivePersonStream(std::unique_ptr<LivePreview> source,
                                   std::unique_ptr<LiveSkeletonFitter> fitter)
    : source_(std::move(source)), fitter_(std::move(fitter)) {}

Result<LivePersonFrame> LivePersonStream::next(int timeoutMilliseconds) {
  auto frame = read(timeoutMilliseconds);
  if (!frame) return frame.status();
  return process(std::move(*frame));
}

Result<LivePersonFrame> LivePersonStream::process(LiveSourceFrame frame) {
  if (firstTimestamp_ && frame.timestamp < lastTimestamp_) {
    return Status(StatusCode::Malformed, "live source went back in time: frame " +
                                             std::to_string(framesRead_) + " at " +
                                             std::to_string(frame.timestamp) + " s after one at " +
                                             std::to_string(lastTimestamp_) + " s");
  }
  if (!firstTimestamp_) firstTimestamp_ = frame.timestamp;
  lastTimestamp_ = frame.timestamp;
  ++framesRead_;

  LivePersonFrame out;
  out.time = frame.timestamp - *firstTimestamp_;
  if (fitter_) {
    const auto started = std::chrono::steady_clock::now();
    auto fit = fitter_->next(frame.depth, out.time);
    out.fitSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (!fit) return fit.status();
    out.source = LiveSkeletonSource::Fitted;
    if (fit->fit.status != FittedFrameStatus::NotTracked) {
      out.joints = fit->joints;
      out.states = fit->states;
    }
    out.fit = std::move(*fit);
  } else {
    out.source = LiveSkeletonSource::Device;
    const auto joints = static_cast<std::size_t>(JointSet::kinectV1().size());
    if (frame.skeleton && frame.skeleton->positions.size() == joints &&
        frame.skeleton->states.size() == joints &&
        std::any_of(frame.skeleton->states.begin(), frame.skeleton->states.end(),
                    [](TrackingState s) { return s != TrackingState::NotTracked; })) {
      out.joints = std::move(frame.skeleton->positions);
      out.states = std::move(frame.skeleton->states);
    }
  }
  out.depth = std::move(frame.depth);
  return out;
}

}  // namespace segue
