#include "segue/capture/TrackArchive.h"

#include <cmath>
#include <limits>
#include <vector>

#include "segue/util/NpzWriter.h"

namespace segue {

Status writeTrackArchive(const Capture& capture, const SkeletonTrack& track,
                         const std::filesystem::path& file) {
  const std::int64_t frames = track.frameCount();
  const int jointCount = track.jointCount();
  const JointSet& joints = track.jointSet();
  const std::size_t samples =
      static_cast<std::size_t>(frames) * static_cast<std::size_t>(jointCount);

  // Untracked joints become NaN so that a mean or a norm over them cannot pass unnoticed.
  std::vector<float> positions(samples * 3);
  std::vector<std::uint8_t> states(samples);
  std::vector<float> confidences(samples);
  for (std::int64_t f = 0; f < frames; ++f) {
    const auto framePositions = track.positions(f);
    const auto frameStates = track.states(f);
    const auto frameConfidences = track.confidences(f);
    for (int j = 0; j < jointCount; ++j) {
      const std::size_t sample =
          static_cast<std::size_t>(f) * static_cast<std::size_t>(jointCount) +
          static_cast<std::size_t>(j);
      const auto state = frameStates[static_cast<std::size_t>(j)];
      states[sample] = static_cast<std::uint8_t>(state);
      confidences[sample] = frameConfidences[static_cast<std::size_t>(j)];
      for (int axis = 0; axis < 3; ++axis) {
        positions[sample * 3 + static_cast<std::size_t>(axis)] =
            state == TrackingState::NotTracked ? std::numeric_limits<float>::quiet_NaN()
                                               : framePositions[static_cast<std::size_t>(j)][axis];
      }
    }
  }
  std::vector<std::string> names;
  std::vector<std::string> landmarks;
  std::vector<std::int32_t> parents;
  for (const Joint& joint : joints.joints()) {
    names.push_back(joint.name);
    landmarks.push_back(toString(joint.anatomy));
    parents.push_back(joint.parent);
  }

  NpzWriter archive;
  archive.addFloat32("positions", positions, {frames, jointCount, 3});
  archive.addUint8("states", states, {frames, jointCount});
  archive.addFloat32("confidences", confidences, {frames, jointCount});
  archive.addFloat64("timestamps", track.timestamps(), {frames});
  archive.addStrings("joint_names", names);
  archive.addInt32("parents", parents, {jointCount});
  archive.addStrings("landmarks", landmarks);
  archive.addScalar("fps", capture.fps());
  archive.addString("capture", capture.name());
  archive.addString("track", track.name());
  archive.addString("role", toString(track.role()));
  archive.addString("joint_set", joints.name());
  return archive.write(file);
}

}  // namespace segue
