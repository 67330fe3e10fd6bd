#pragma once
// The two palettes every view, strip, plot and export shares, so that a colour means one thing:
// skeleton tracks (what a skeleton is: sensor, re-estimated, truth, ...) and frame states (what
// re-estimation made of a frame: valid, exemplar, re-estimated, refined, rejected). No state
// shares a hue with a track, and each palette stays distinct under protanopia, deuteranopia and
// tritanopia; tests/render/PaletteTest.cpp measures both in CIELAB. Tracks take the Okabe-Ito
// colours; states are neutral where a frame is fine, so that the eye goes to what is not.

#include "segue/analysis/ExemplarReestimator.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/render/ColorMap.h"

namespace segue::render {

// Sensor orange, re-estimated bluish green, ground truth sky blue, derived reddish purple,
// fitted yellow.
Rgb trackColour(TrackRole role);

// Valid grey, exemplar white, re-estimated blue, refined violet, rejected red.
Rgb frameStateColour(FrameStatus status);

// Per-joint tracking: tracked light grey, inferred dark grey, not tracked the rejected red.
Rgb jointStateColour(TrackingState state);

}  // namespace segue::render
