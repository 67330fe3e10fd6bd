// Reads a session file (docs/session-format.md): the whole file is checked first, then every
// capture is opened; any failure returns the error and no session at all.

#include <set>
#include <system_error>

#include "SessionJson.h"
#include "segue/session/Session.h"

namespace segue {
namespace {

using session_json::Json;
using session_json::Members;

struct CaptureEntry {
  std::string name;
  std::filesystem::path path;
};

Result<std::vector<CaptureEntry>> parseCaptures(const Json& document, const Members& members) {
  auto list = members.require(document, "captures", "");
  if (!list) return list.status();
  SEGUE_RETURN_IF_ERROR(members.expect((*list)->is_array(), **list, "a JSON array", "captures"));
  std::vector<CaptureEntry> entries;
  std::set<std::string> names;
  for (std::size_t i = 0; i < (*list)->size(); ++i) {
    const Json& item = (**list)[i];
    const std::string at = "captures[" + std::to_string(i) + "]";
    SEGUE_RETURN_IF_ERROR(members.expect(item.is_object(), item, "a JSON object", at));
    auto name = members.string(item, "name", at);
    if (!name) return name.status();
    if (name->empty()) return members.fail(at + ".name", "capture name is empty");
    if (!names.insert(*name).second) {
      return members.fail(at + ".name", "capture name '" + *name +
                                            "' appears twice; names in a session must be unique");
    }
    auto path = members.string(item, "path", at);
    if (!path) return path.status();
    if (path->empty()) return members.fail(at + ".path", "capture '" + *name + "' has no path");
    entries.push_back({*name, std::filesystem::path(*path)});
  }
  return entries;
}

Result<std::map<std::string, SessionResult>> parseResults(const Json& document,
                                                          const Members& members) {
  std::map<std::string, SessionResult> results;
  const auto it = document.find("results");
  if (it == document.end()) return results;
  SEGUE_RETURN_IF_ERROR(members.expect(it->is_object(), *it, "a JSON object", "results"));
  for (const auto& [key, value] : it->items()) {
    const std::string at = session_json::join("results", key);
    SEGUE_RETURN_IF_ERROR(members.expect(value.is_object(), value, "a JSON object", at));
    SessionResult result;
    auto kind = members.string(value, "kind", at);
    if (!kind) return kind.status();
    result.kind = *kind;
    auto file = members.string(value, "file", at);
    if (!file) return file.status();
    result.file = *file;
    if (const auto parameters = value.find("parameters"); parameters != value.end()) {
      auto parsed = session_json::parametersFromJson(*parameters, at + ".parameters", members);
      if (!parsed) return parsed.status();
      result.parameters = std::move(parsed).value();
    }
    results.emplace(key, std::move(result));
  }
  return results;
}

}  // namespace

Result<Session> readSession(const std::filesystem::path& file, const ProgressReporter& progress) {
  const std::filesystem::path sessionFile = std::filesystem::absolute(file).lexically_normal();
  auto document = session_json::readFile(sessionFile);
  if (!document) return document.status();
  const Members members(sessionFile.string());
  SEGUE_RETURN_IF_ERROR(
      members.expect(document->is_object(), *document, "a JSON object at the top level", ""));

  auto format = members.string(*document, "format", "");
  if (!format) return format.status();
  if (*format != "segue-session") {
    return members.fail("format", "format is '" + *format + "'; expected 'segue-session'",
                        StatusCode::Unsupported);
  }
  auto version = members.require(*document, "version", "");
  if (!version) return version.status();
  SEGUE_RETURN_IF_ERROR(
      members.expect((*version)->is_number_integer(), **version, "an integer", "version"));
  if ((*version)->get<std::int64_t>() != kSessionFormatVersion) {
    return members.fail("version",
                        "session format version " + (*version)->dump() +
                            " is not supported; this build reads version " +
                            std::to_string(kSessionFormatVersion),
                        StatusCode::Unsupported);
  }
  auto name = members.string(*document, "name", "");
  if (!name) return name.status();
  auto captures = parseCaptures(*document, members);
  if (!captures) return captures.status();
  ParameterSet parameters;
  if (const auto it = document->find("parameters"); it != document->end()) {
    auto parsed = session_json::parametersFromJson(*it, "parameters", members);
    if (!parsed) return parsed.status();
    parameters = std::move(parsed).value();
  }
  auto results = parseResults(*document, members);
  if (!results) return results.status();

  Session session(*name);
  session.filePath_ = sessionFile;
  session.parameters_ = std::move(parameters);
  session.results_ = std::move(results).value();
  const auto total = static_cast<double>(std::max<std::size_t>(1, captures->size()));
  for (std::size_t i = 0; i < captures->size(); ++i) {
    const CaptureEntry& entry = (*captures)[i];
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "opening the session cancelled");
    progress.report(static_cast<double>(i) / total, "opening capture '" + entry.name + "'");
    const std::filesystem::path resolved = session.resolve(entry.path);
    auto capture = openCapture(resolved);
    if (!capture) {
      return Status(
          capture.status().code(),
          "capture '" + entry.name + "' (" + entry.path.string() +
              ") cannot be opened: " + capture.status().describe(),
          Location{.file = sessionFile.string(), .field = "captures[" + std::to_string(i) + "]"});
    }
    session.captures_.push_back(
        {entry.name, entry.path, std::make_shared<Capture>(std::move(capture).value())});
  }
  progress.report(1.0, "session opened");
  return session;
}

}  // namespace segue
