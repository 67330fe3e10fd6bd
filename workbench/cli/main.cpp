// segue: the command line of the Segue workbench. Subcommands register themselves
// (commands/*.cpp); this file parses, dispatches and maps failures to exit codes.

#include <spdlog/spdlog.h>

#include <iostream>

#include "CliSupport.h"
#include "segue/plugin/PluginRegistry.h"

int main(int argc, char** argv) {
  using namespace segue::cli;
  CLI::App app{"Segue: depth-camera human-motion captures, from skeleton repair to motion graphs"};
  app.footer(
      "Exit codes: 0 success, 1 unreadable or unusable data, 2 bad command line, 130 "
      "interrupted.\nRun 'segue <command> --help' for a command's options.");
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Log what is done to stderr");

  std::vector<Command> commands;
  for (CommandFactory factory : commandFactories())
    commands.push_back(factory(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return kExitUsageError;
  }
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::warn);
  installInterruptHandler();
  segue::installPluginCaptureOpener();  // openCapture reads every plugin format

  for (const Command& command : commands) {
    if (command.app->parsed()) return command.run();
  }
  return kExitUsageError;
}
