#pragma once
// Runs the built `segue` program through the shell, as a user would, capturing its exit code
// and both output streams.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ReadText.h"

namespace segue::test {

struct CliRunResult {
  int exitCode = -1;
  std::string out;
  std::string err;
};

// Single-quoted for the shell (test paths hold no quotes).
inline std::string shellQuoted(const std::filesystem::path& path) {
  return "'" + path.string() + "'";
}

// `segue <arguments>`; the streams go through files in `scratch`.
inline CliRunResult runSegue(const std::string& arguments, const std::filesystem::path& scratch) {
  const auto out = scratch / "stdout.txt";
  const auto err = scratch / "stderr.txt";
  const std::string command = shellQuoted(SEGUE_CLI_BINARY) + " " + arguments + " >" +
                              shellQuoted(out) + " 2>" + shellQuoted(err);
  const int status = std::system(command.c_str());
  CliRunResult result;
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readText(out);
  result.err = readText(err);
  return result;
}

}  // namespace segue::test
