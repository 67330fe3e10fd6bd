#pragma once
// Two "gestures" of one synthetic motion, for the recognisers' tests: "raise" tagged at frames
// 60, 140, 220 and 300 (the motion's phase 20) and "lower" 40 frames after each (phase 60).

#include <cstdint>
#include <vector>

#include "MotionTestClips.h"
#include "segue/analysis/GestureRecognition.h"

namespace segue::test {

struct TaggedMotion {
  SkeletonTrack track;
  std::vector<TaggedTrack> tagged;  // points at `track`
};

inline TaggedMotion taggedMotion() {
  const ArticulatedMotion motion(9);
  TaggedMotion t{sampleMotion(motion, "train", 400, 0.0, 30.0, 0.002, 3), {}};
  TaggedTrack entry{"train", &t.track, {}};
  for (std::int64_t f = 60; f < 380; f += 80) {
    entry.actions.emplace_back(f, "raise");
    entry.actions.emplace_back(f + 40, "lower");
  }
  t.tagged.push_back(entry);
  return t;
}

}  // namespace segue::test
