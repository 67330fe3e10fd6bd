#include "GltfExporter.h"

#include "ExportedTrack.h"
#include "FlagOption.h"
#include "segue/animation/Gltf.h"

namespace segue::plugins {

Status GltfTrackExporter::write(const Capture& capture, const SkeletonTrack* track,
                                const std::filesystem::path& path,
                                const PluginOptions& options) const {
  auto exported = exportedTrack(
      capture, track, {TrackRole::Reestimated, TrackRole::Derived, TrackRole::Sensor}, path);
  if (!exported) return exported.status();
  auto fps = options.number("fps", capture.fps());
  if (!fps) return fps.status();
  auto bones = flagOption(options, "bones", true);
  if (!bones) return bones.status();
  GltfWriteOptions write;
  write.animationName = capture.name();
  write.boneMesh = *bones;
  return writeTrackGltf(path, **exported, *fps, nullptr, write);
}

}  // namespace segue::plugins
