#pragma once
// The skeleton track a track exporter writes: the one the user chose, else the first of the
// capture's tracks with a role in `preference`, else its first track; an error naming the file
// when the capture has none.

#include <filesystem>
#include <initializer_list>

#include "segue/capture/Capture.h"
#include "segue/util/Status.h"

namespace segue::plugins {

inline Result<const SkeletonTrack*> exportedTrack(const Capture& capture,
                                                  const SkeletonTrack* chosen,
                                                  std::initializer_list<TrackRole> preference,
                                                  const std::filesystem::path& file) {
  if (chosen != nullptr) return chosen;
  for (const TrackRole role : preference) {
    if (const SkeletonTrack* track = capture.track(role)) return track;
  }
  if (!capture.tracks().empty()) return &capture.tracks().front();
  return Status(StatusCode::InvalidArgument,
                "capture " + capture.name() + " has no skeleton track to export",
                Location{.file = file.string()});
}

}  // namespace segue::plugins
