// segue: the command line of the Segue workbench. Subcommands register themselves
// (commands/*.cpp); this file parses, dispatches and maps failures to exit codes.

#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>
#include <new>

#include "CliSupport.h"
#include "segue/plugin/PluginRegistry.h"
#include "segue/util/BuildInfo.h"

int main(int argc, char** argv) {
  using namespace segue::cli;
  CLI::App app{"Segue: depth-camera human-motion captures, from skeleton repair to motion graphs"};
  app.footer(
      "Exit codes: 0 success, 1 unreadable or unusable data, 2 bad command line, 130 "
      "interrupted.\nRun 'segue <command> --help' for a command's options.");
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Log what is done to stderr");
  app.set_version_flag("--version", segue::segueVersionText(),
                       "Print the version and build (git describe) and exit");

  std::vector<Command> commands;
  for (CommandFactory factory : commandFactories())
    commands.push_back(factory(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return kExitUsageError;
  }
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::warn);
  installInterruptHandler();
  segue::installPluginCaptureOpener();  // openCapture reads every plugin format

  for (const Command& command : commands) {
    if (!command.app->parsed()) continue;
    // Nothing a command meets may end the program without a message: memory that cannot be had
    // (a matrix too large for this machine) or a library's exception is reported and exits 1.
    try {
      return command.run();
    } catch (const std::bad_alloc&) {
      std::cerr << "segue " << command.app->get_name()
                << ": out of memory: the work is larger than this machine can hold (options such "
                   "as --tile, --overview or fewer frames make it smaller)\n";
    } catch (const std::exception& error) {
      std::cerr << "segue " << command.app->get_name() << ": internal error: " << error.what()
                << "\n";
    }
    return kExitDataError;
  }
  return kExitUsageError;
}
