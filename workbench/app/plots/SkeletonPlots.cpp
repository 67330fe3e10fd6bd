#include "plots/SkeletonPlots.h"

#include <limits>

#include "segue/render/Palette.h"

namespace segue::app {

std::vector<render::PlotSeries> trackingStateSeries(const SkeletonTrack& track, double fps) {
  render::PlotSeries tracked{.name = "tracked",
                             .colour = render::jointStateColour(TrackingState::Tracked)};
  render::PlotSeries inferred{.name = "inferred",
                              .colour = render::jointStateColour(TrackingState::Inferred)};
  render::PlotSeries missing{.name = "not tracked",
                             .colour = render::jointStateColour(TrackingState::NotTracked)};
  const double joints = static_cast<double>(track.jointCount());
  for (std::int64_t f = 0; f < track.frameCount(); ++f) {
    int counts[3] = {0, 0, 0};
    for (const TrackingState state : track.states(f))
      ++counts[static_cast<int>(state)];
    const double t = static_cast<double>(f) / fps;
    for (render::PlotSeries* series : {&tracked, &inferred, &missing})
      series->x.push_back(t);
    tracked.y.push_back(counts[static_cast<int>(TrackingState::Tracked)] / joints);
    inferred.y.push_back(counts[static_cast<int>(TrackingState::Inferred)] / joints);
    missing.y.push_back(counts[static_cast<int>(TrackingState::NotTracked)] / joints);
  }
  return {tracked, inferred, missing};
}

render::PlotSeries lagProfileSeries(const LagProfile& profile, double fps) {
  render::PlotSeries series{.name = "mean DistMotion at lag", .colour = render::Rgb{78, 121, 167}};
  for (std::size_t lag = 0; lag < profile.meanDistMotion.size(); ++lag) {
    series.x.push_back(static_cast<double>(lag) / fps);
    series.y.push_back(profile.meanDistMotion[lag]);
  }
  return series;
}

render::PlotSeries distMotionToFrameSeries(const PoseFeatures& clip, std::int64_t frame, int window,
                                           double fps) {
  render::PlotSeries series{.name = "DistMotion to the current frame",
                            .colour = render::Rgb{78, 121, 167}};
  const bool defined = frame >= 0 && frame < clip.frameCount();
  for (std::int64_t q = 0; q < clip.frameCount(); ++q) {
    series.x.push_back(static_cast<double>(q) / fps);
    series.y.push_back(defined && distMotionDefined(clip, frame, clip, q, window)
                           ? static_cast<double>(distMotion(clip, frame, clip, q, window))
                           : std::numeric_limits<double>::quiet_NaN());
  }
  return series;
}

std::vector<double> markerTimes(const Capture& capture) {
  std::vector<double> times;
  times.reserve(capture.markers().size());
  for (const FrameMarker& marker : capture.markers())
    times.push_back(static_cast<double>(marker.frame) / capture.fps());
  return times;
}

}  // namespace segue::app
