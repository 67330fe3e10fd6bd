#pragma once
// A person's skeleton from a live source, frame by frame, for whatever watches a person live
// (the Response panel, a recorder's preview): the source's own skeleton when its device has a
// body tracker, else one fitted to the depth frame as it arrives (LiveSkeletonFitter; OpenNI2
// devices have no tracker). Frames come at the device's pace; nothing looks ahead. Used from one
// thread at a time.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "segue/fitting/LiveFitting.h"
#include "segue/plugin/PluginApi.h"
#include "segue/util/Status.h"

namespace segue {

enum class LiveSkeletonSource : std::uint8_t {
  Device,  // the source's own tracker
  Fitted,  // fitted to the depth frame
};

struct LivePersonFrame {
  double time = 0.0;  // seconds since the stream's first frame
  DepthFrame depth;
  // Kinect v1 order; empty when this frame has no skeleton (nobody, not tracked, calibrating).
  std::vector<Eigen::Vector3f> joints;
  std::vector<TrackingState> states;
  LiveSkeletonSource source = LiveSkeletonSource::Fitted;
  std::optional<LiveFit> fit;  // the fit's verdict, for fitted frames
  double fitSeconds = 0.0;     // what fitting this frame cost (wall clock)

  bool hasSkeleton() const { return !joints.empty(); }
};

class LivePersonStream {
 public:
  // `source`: an opened live source (CaptureImporter::openPreview). `fitting` is used only
  // when the source gives no skeletons.
  static Result<std::unique_ptr<LivePersonStream>> create(std::unique_ptr<LivePreview> source,
                                                          const LiveFittingOptions& fitting = {});

  // The next frame of the source, with the person's skeleton. An error when the source gives
  // none within the timeout or goes back in time.
  Result<LivePersonFrame> next(int timeoutMilliseconds);
  // The person's skeleton in `frame`, read from the source elsewhere (one thread reads the
  // device while another fits, so that a slow fit delays frames instead of losing them).
  Result<LivePersonFrame> process(LiveSourceFrame frame);
  // Reads the source's next frame without fitting it (the reading half of next()).
  Result<LiveSourceFrame> read(int timeoutMilliseconds) {
    return source_->nextFrame(timeoutMilliseconds);
  }

  bool fitsSkeletons() const { return fitter_ != nullptr; }
  Intrinsics intrinsics() const { return source_->intrinsics(); }
  std::int64_t framesRead() const { return framesRead_; }

 private:
  LivePersonStream(std::unique_ptr<LivePreview> source, std::unique_ptr<LiveSkeletonFitter> fitter);

  std::unique_ptr<LivePreview> source_;
  std::unique_ptr<LiveSkeletonFitter> fitter_;  // null: the source has a tracker
  std::optional<double> firstTimestamp_;
  double lastTimestamp_ = 0.0;
  std::int64_t framesRead_ = 0;
};

}  // namespace segue
