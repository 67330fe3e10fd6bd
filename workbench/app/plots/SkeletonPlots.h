#pragma once
// The plots that apply to any skeleton track, with or without depth frames: how well the sensor
// tracked each frame, the repetition profile the self-loop rule reads its period from, and how
// far every frame of the clip is from the current one. Plain functions from data to series, so
// the Plots panel draws them live and exports them like any figure.

#include <cstdint>
#include <vector>

#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/capture/Capture.h"
#include "segue/render/Plot.h"

namespace segue::app {

// Per frame, the share of the track's joints tracked, inferred and not tracked (three series
// over time in seconds).
std::vector<render::PlotSeries> trackingStateSeries(const SkeletonTrack& track, double fps);

// Mean DistMotion(p, p + L) against the lag L in seconds, one series.
render::PlotSeries lagProfileSeries(const LagProfile& profile, double fps);

// DistMotion(frame, q) for every q of the same clip against q's time (NaN where undefined).
render::PlotSeries distMotionToFrameSeries(const PoseFeatures& clip, std::int64_t frame, int window,
                                           double fps);

// The capture's markers (MSRC-12 action points, repetitions) as times in seconds, for the
// vertical marker lines of every time axis.
std::vector<double> markerTimes(const Capture& capture);

}  // namespace segue::app
