// segue import <source> --out <folder>: reads any capture the plugins can open (a file of any
// importer's format, or a live device such as openni2://<URI>) and writes it as a native
// capture folder. Importer options (segue plugins --options) are given as --option key=value.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "CliSupport.h"
#include "PluginOptionFlags.h"
#include "segue/capture/FrameRange.h"
#include "segue/capture/NativeFormat.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/session/Session.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "import";

struct ImportOptions {
  std::string source;
  std::filesystem::path out;
  std::vector<std::string> options;
  std::string importer;
  std::string frames;
  bool quiet = false;
};

int runImport(const ImportOptions& options) {
  auto pluginOptions = parsePluginOptions(options.options);
  if (!pluginOptions) return reportFailure(kCommand, pluginOptions.status());
  std::error_code error;
  // Never write into (and so never lose) an existing folder's contents.
  if (std::filesystem::exists(options.out, error) &&
      !(std::filesystem::is_directory(options.out, error) &&
        std::filesystem::is_empty(options.out, error))) {
    return reportFailure(
        kCommand, Status(StatusCode::InvalidArgument, "the output folder exists and is not empty",
                         Location{.file = options.out.string()}));
  }
  // openCapture reads every format, the plugins' included; options or a named importer go to
  // the plugin registry directly.
  const std::filesystem::path source(options.source);
  const bool direct = !options.importer.empty() || !options.options.empty();
  auto capture = direct ? processPluginRegistry().open(source, *pluginOptions, options.importer)
                        : openCapture(source);
  if (!capture) return reportFailure(kCommand, capture.status());
  if (!options.frames.empty()) {
    auto range = parseFrameRange(options.frames, capture->frameCount());
    if (!range) return reportFailure(kCommand, range.status());
    capture = captureFrames(*capture, *range);
    if (!capture) return reportFailure(kCommand, capture.status());
  }

  const ProgressReporter progress = stderrProgress(options.quiet);
  if (Status written = writeNativeCapture(*capture, options.out, {}, progress); !written.isOk()) {
    return reportFailure(kCommand, written);
  }
  std::printf("imported %s -> %s: %lld frames at %.2f fps", options.source.c_str(),
              options.out.string().c_str(), static_cast<long long>(capture->frameCount()),
              capture->fps());
  if (auto intrinsics = capture->intrinsics()) {
    std::printf(", depth %dx%d", intrinsics->width, intrinsics->height);
  }
  if (const ColourSource* colour = capture->colourSource()) {
    std::printf(", colour %dx%d", colour->width(), colour->height());
  }
  std::printf(", %zu skeleton track(s)\n", capture->tracks().size());
  // What the importer had to assume goes with the import, as a warning.
  for (const std::string& note : capture->notes())
    std::fprintf(stderr, "segue import: note: %s\n", note.c_str());
  return kExitOk;
}

Command makeImportCommand(CLI::App& parent) {
  Command command;
  auto options = std::make_shared<ImportOptions>();
  command.app = parent.add_subcommand(
      kCommand,
      "Write any readable capture or live device (openni2://<URI>) as a native capture folder");
  command.app
      ->add_option("source", options->source,
                   "Capture file or folder in any plugin format, or a live source such "
                   "as openni2://Dummy (segue plugins --devices lists them)")
      ->required();
  command.app->add_option("--out", options->out, "Native capture folder to create")->required();
  command.app->add_option(
      "--frames", options->frames,
      "Only frames first:last of the capture, inclusive (also first: and :last) [default: all]");
  command.app->add_option("--option", options->options,
                          "Importer option key=value, repeatable (segue plugins --options), "
                          "e.g. --option frames=300 --option record_oni=take.oni");
  command.app->add_option("--importer", options->importer,
                          "Use this importer instead of the one that claims the source");
  command.app->add_flag("-q,--quiet", options->quiet, "No progress on stderr");
  command.run = [options] { return runImport(*options); };
  return command;
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeImportCommand);

}  // namespace segue::cli
