#include "NumpyExporter.h"

#include "segue/capture/TrackArchive.h"

namespace segue::plugins {

Status NumpyTrackExporter::write(const Capture& capture, const SkeletonTrack* track,
                                 const std::filesystem::path& path,
                                 const PluginOptions& options) const {
  (void)options;
  if (track == nullptr) track = capture.track(TrackRole::Sensor);
  if (track == nullptr && !capture.tracks().empty()) track = &capture.tracks().front();
  if (track == nullptr) {
    return Status(StatusCode::InvalidArgument,
                  "capture " + capture.name() + " has no skeleton track to export",
                  Location{.file = path.string()});
  }
  return writeTrackArchive(capture, *track, path);
}

}  // namespace segue::plugins
