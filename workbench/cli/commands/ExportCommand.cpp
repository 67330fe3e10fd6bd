// segue export <capture> --out <file>: writes a capture through an exporter plugin chosen by
// the file's extension (or --exporter): a skeleton track as BVH or NumPy arrays, a depth frame
// as a PCD or PLY cloud, ... Exporter options (segue plugins --options) are given as --option
// key=value.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "CliSupport.h"
#include "PluginOptionFlags.h"
#include "TrackSelection.h"
#include "segue/plugin/FrameExport.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/session/Session.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "export";

struct ExportOptions {
  std::string source;
  std::filesystem::path out;
  std::string exporter;
  std::string track;
  std::string frames;
  std::vector<std::string> options;
};

int runExport(const ExportOptions& options) {
  auto pluginOptions = parsePluginOptions(options.options);
  if (!pluginOptions) return reportFailure(kCommand, pluginOptions.status());
  auto capture = openCapture(options.source);
  if (!capture) return reportFailure(kCommand, capture.status());
  // A named track is looked up; otherwise the exporter picks (BVH: the sensor's).
  const SkeletonTrack* track = nullptr;
  if (!options.track.empty()) {
    auto chosen = chooseTrack(*capture, options.track);
    if (!chosen) return reportFailure(kCommand, chosen.status());
    track = *chosen;
  }
  const PluginRegistry& registry = processPluginRegistry();
  const CaptureExporter* exporter = options.exporter.empty() ? registry.exporterFor(options.out)
                                                             : registry.exporter(options.exporter);
  if (!options.frames.empty()) {
    auto range = parseFrameRange(options.frames, capture->frameCount());
    if (!range) return reportFailure(kCommand, range.status());
    auto written = exportFrames(registry, *capture, track, *range, options.out, *pluginOptions,
                                options.exporter);
    if (!written) return reportFailure(kCommand, written.status());
    if (exporter != nullptr && exportsOneFrame(*exporter)) {  // a file per frame
      std::printf(
          "exported frames %lld..%lld of %s -> %s .. %s (%s)\n",
          static_cast<long long>(range->first), static_cast<long long>(range->last),
          options.source.c_str(), frameSequenceFile(options.out, range->first).string().c_str(),
          frameSequenceFile(options.out, range->last).string().c_str(), written->exporter.c_str());
    } else {
      std::printf("exported frames %lld..%lld of %s -> %s (%s)\n",
                  static_cast<long long>(range->first), static_cast<long long>(range->last),
                  options.source.c_str(), options.out.string().c_str(), written->exporter.c_str());
    }
    return kExitOk;
  }
  if (Status written =
          registry.write(*capture, track, options.out, *pluginOptions, options.exporter);
      !written.isOk()) {
    return reportFailure(kCommand, written);
  }
  std::printf("exported %s -> %s (%s)\n", options.source.c_str(), options.out.string().c_str(),
              exporter != nullptr ? exporter->name().c_str() : "?");
  return kExitOk;
}

Command makeExportCommand(CLI::App& parent) {
  Command command;
  auto options = std::make_shared<ExportOptions>();
  command.app = parent.add_subcommand(
      kCommand,
      "Write a capture through an exporter plugin: a skeleton track as BVH or NumPy .npz, a depth "
      "frame as a PCD or PLY cloud (segue plugins lists the exporters)");
  command.app->add_option("capture", options->source, "Capture file or folder in any plugin format")
      ->required();
  command.app
      ->add_option("--out", options->out,
                   "File to write; its extension chooses the exporter (.bvh, .npz, .pcd, .ply)")
      ->required();
  command.app->add_option("--exporter,--format", options->exporter,
                          "Use this exporter (by name: bvh_writer, npz, ...) instead of the one "
                          "the extension chooses");
  command.app->add_option("--track", options->track,
                          "Skeleton track for exporters that write one: a role (sensor, "
                          "reestimated, truth) or a track name");
  command.app->add_option("--option", options->options,
                          "Exporter option key=value, repeatable (segue plugins --options), "
                          "e.g. --option frame=120 --option organised=0");
  command.app->add_option("--frames", options->frames,
                          "Only frames first:last, inclusive: a skeleton exporter writes them as "
                          "one file, a cloud exporter one file per frame (out_NNNNNN.ply, "
                          "numbered as in the capture)");
  command.run = [options] { return runExport(*options); };
  return command;
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeExportCommand);

}  // namespace segue::cli
