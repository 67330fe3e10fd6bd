#include "NumpyExporter.h"

#include "ExportedTrack.h"
#include "segue/capture/TrackArchive.h"

namespace segue::plugins {

Status NumpyTrackExporter::write(const Capture& capture, const SkeletonTrack* track,
                                 const std::filesystem::path& path,
                                 const PluginOptions& options) const {
  (void)options;
  auto exported = exportedTrack(capture, track, {TrackRole::Sensor}, path);
  if (!exported) return exported.status();
  return writeTrackArchive(capture, **exported, path);
}

}  // namespace segue::plugins
