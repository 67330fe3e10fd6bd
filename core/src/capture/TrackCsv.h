#pragma once
// One skeleton track as CSV (docs/native-format.md): a header line
//   frame,timestamp,<Joint>_x,<Joint>_y,<Joint>_z,<Joint>_state,<Joint>_conf,...
// then one row per frame. Numbers are written as the shortest text that reads back to the
// same float (positions, confidences) or double (timestamps), so files round-trip exactly.

#include <filesystem>
#include <memory>
#include <string>

#include "segue/capture/SkeletonTrack.h"

namespace segue {

inline constexpr int kTrackCsvColumnsPerJoint = 5;

std::string trackCsvHeader(const JointSet& joints);

// Rows must be frames 0..expectedFrames-1 in order; the file's size is checked against
// expectedFrames before anything is allocated for it.
Result<SkeletonTrack> readTrackCsv(const std::filesystem::path& file, std::string name,
                                   TrackRole role, std::shared_ptr<const JointSet> joints,
                                   std::int64_t expectedFrames);

// Refuses (InvalidArgument) what the format cannot hold exactly: non-finite numbers, joint
// names with commas, quotes or line breaks.
Status writeTrackCsv(const SkeletonTrack& track, const std::filesystem::path& file);

}  // namespace segue
