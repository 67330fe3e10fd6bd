#include "GltfExporter.h"

#include "segue/animation/Gltf.h"

namespace segue::plugins {

Status GltfTrackExporter::write(const Capture& capture, const SkeletonTrack* track,
                                const std::filesystem::path& path,
                                const PluginOptions& options) const {
  if (track == nullptr) {
    for (TrackRole role : {TrackRole::Reestimated, TrackRole::Derived, TrackRole::Sensor}) {
      if ((track = capture.track(role)) != nullptr) break;
    }
  }
  if (track == nullptr && !capture.tracks().empty()) track = &capture.tracks().front();
  if (track == nullptr) {
    return Status(StatusCode::InvalidArgument, "capture has no skeleton track to export",
                  Location{.file = path.string()});
  }
  auto fps = options.number("fps", capture.fps());
  if (!fps) return fps.status();
  auto bones = options.number("bones", 1.0);
  if (!bones) return bones.status();
  GltfWriteOptions write;
  write.animationName = capture.name();
  write.boneMesh = *bones != 0.0;
  return writeTrackGltf(path, *track, *fps, nullptr, write);
}

}  // namespace segue::plugins
