// segue parameters: every parameter a session file can hold that Segue reads, with its default,
// its unit and the commands that read it; --markdown prints the table docs/session-format.md
// holds, --session shows what a session sets against the defaults.

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "CaptureInputs.h"
#include "CliSupport.h"
#include "segue/session/ParameterTable.h"
#include "segue/session/Session.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "parameters";

struct ParametersOptions {
  bool markdown = false;
  std::string session;
};

std::string valueText(const ParameterValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return v;
        } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          std::string text = "[";
          for (std::size_t k = 0; k < v.size(); ++k)
            text += (k == 0 ? "" : ", ") + v[k];
          return text + "]";
        } else {
          char number[32];
          std::snprintf(number, sizeof(number), "%g", static_cast<double>(v));
          return number;
        }
      },
      value);
}

void printMarkdown() {
  std::cout << "| key | type | default | unit | read by | meaning |\n"
               "|---|---|---|---|---|---|\n";
  for (const ParameterInfo& p : sessionParameterTable()) {
    std::cout << "| `" << p.key << "` | " << toString(p.type) << " | "
              << (p.defaultText.empty() ? "(empty)" : std::string(p.defaultText)) << " | " << p.unit
              << " | " << p.readBy << " | " << p.meaning << " |\n";
  }
}

void printTable() {
  for (const ParameterInfo& p : sessionParameterTable()) {
    std::cout << p.key << " = " << (p.defaultText.empty() ? "(empty)" : p.defaultText)
              << (p.unit.empty() ? "" : " ") << p.unit << "\n    " << p.meaning
              << "\n    read by: " << p.readBy << "\n";
  }
}

int printSession(const std::string& input) {
  const auto file = findSessionFile(input);
  if (!file) {
    return reportFailure(
        kCommand, Status(StatusCode::NotFound, "no session file found", Location{.file = input}));
  }
  std::optional<ParameterSet> parameters;
  auto loaded = loadCaptureInputs({file->string()}, ProgressReporter{}, &parameters);
  if (!loaded) return reportFailure(kCommand, loaded.status());
  std::cout << "parameters of " << file->string() << ":\n";
  for (const ParameterInfo& p : sessionParameterTable()) {
    const ParameterValue* value = parameters->find(std::string(p.key));
    std::cout << "  " << p.key << " = "
              << (value != nullptr ? valueText(*value) : std::string(p.defaultText) + " (default)")
              << "\n";
  }
  for (const auto& [key, value] : parameters->values()) {
    if (findSessionParameter(key) == nullptr) {
      std::cout << "  " << key << " = " << valueText(value) << " (not read by Segue)\n";
    }
  }
  return kExitOk;
}

Command makeParametersCommand(CLI::App& parent) {
  auto options = std::make_shared<ParametersOptions>();
  CLI::App* app = parent.add_subcommand(
      kCommand, "List the session parameters Segue reads: defaults, units, which commands");
  app->add_flag("--markdown", options->markdown, "Print the table as Markdown");
  app->add_option("--session", options->session,
                  "Show what this session (file or folder) sets, against the defaults");
  return {app, [options] {
            if (!options->session.empty()) return printSession(options->session);
            if (options->markdown) {
              printMarkdown();
            } else {
              printTable();
            }
            return static_cast<int>(kExitOk);
          }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeParametersCommand);

}  // namespace segue::cli
