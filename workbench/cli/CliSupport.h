#pragma once
// What every subcommand shares: exit codes, progress on stderr, Ctrl-C as cancellation.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue::cli {

// Exit codes scripts can rely on (also in `segue --help`).
enum ExitCode : int {
  kExitOk = 0,
  kExitDataError = 1,   // a file could not be read or written, or the data was unusable
  kExitUsageError = 2,  // bad command line
  kExitCancelled = 130  // interrupted (Ctrl-C)
};

// A subcommand registers itself with the app and sets `run`; main calls it after parsing.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

using CommandFactory = Command (*)(CLI::App& parent);
// Defined in commands/*.cpp via SEGUE_REGISTER_COMMAND.
std::vector<CommandFactory>& commandFactories();

struct CommandRegistrar {
  explicit CommandRegistrar(CommandFactory factory) { commandFactories().push_back(factory); }
};

#define SEGUE_REGISTER_COMMAND(factory) \
  static const ::segue::cli::CommandRegistrar segueRegistrar_##factory(&factory)

// Cancelled on SIGINT/SIGTERM; a second Ctrl-C exits at once.
const CancellationToken& interruptToken();
void installInterruptHandler();

// Progress as a single updating line on stderr (plain lines when stderr is not a terminal).
ProgressReporter stderrProgress(bool quiet);

// The --help footer of every command that takes a session.
inline constexpr const char* kSessionParametersFooter =
    "A session given as input supplies its parameters for every option the command line leaves "
    "unset (`segue parameters` lists them, their defaults and who reads them).";

// Prints "segue <command>: <description>" on stderr and returns the matching exit code.
int reportFailure(const std::string& command, const Status& status);

}  // namespace segue::cli
