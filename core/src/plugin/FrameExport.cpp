#include "segue/plugin/FrameExport.h"

#include <algorithm>
#include <cstdio>

namespace segue {

std::filesystem::path frameSequenceFile(const std::filesystem::path& out, std::int64_t frame) {
  char number[32];
  std::snprintf(number, sizeof number, "_%06lld", static_cast<long long>(frame));
  return out.parent_path() / (out.stem().string() + number + out.extension().string());
}

bool exportsOneFrame(const CaptureExporter& exporter) {
  const auto options = exporter.options();
  return std::any_of(options.begin(), options.end(),
                     [](const PluginOptionInfo& option) { return option.name == "frame"; });
}

Result<FrameExportResult> exportFrames(const PluginRegistry& registry, const Capture& capture,
                                       const SkeletonTrack* track, FrameRange range,
                                       const std::filesystem::path& out,
                                       const PluginOptions& options,
                                       const std::string& exporterName,
                                       const ProgressReporter& progress) {
  const CaptureExporter* exporter =
      exporterName.empty() ? registry.exporterFor(out) : registry.exporter(exporterName);
  if (exporter == nullptr) {
    return Status(StatusCode::Unsupported,
                  exporterName.empty() ? "no exporter writes this kind of file"
                                       : "no exporter named " + exporterName,
                  {.file = out.string()});
  }
  FrameExportResult result{.exporter = exporter->name()};
  if (exportsOneFrame(*exporter)) {
    if (options.contains("frame")) {
      return Status(StatusCode::InvalidArgument, "give a frame range or a frame option, not both");
    }
    for (std::int64_t f = range.first; f <= range.last; ++f) {
      if (progress.cancelled()) return Status(StatusCode::Cancelled, "the export was cancelled");
      progress.report(static_cast<double>(f - range.first) / static_cast<double>(range.count()),
                      "writing frame " + std::to_string(f));
      PluginOptions one = options;
      one.set("frame", std::to_string(f));
      SEGUE_RETURN_IF_ERROR(
          registry.write(capture, track, frameSequenceFile(out, f), one, exporter->name()));
      ++result.filesWritten;
    }
    return result;
  }
  auto cut = captureFrames(capture, range);
  if (!cut) return cut.status();
  const SkeletonTrack* cutTrack =
      track != nullptr ? cut->track(std::string_view(track->name())) : nullptr;
  SEGUE_RETURN_IF_ERROR(registry.write(*cut, cutTrack, out, options, exporter->name()));
  result.filesWritten = 1;
  return result;
}

}  // namespace segue
