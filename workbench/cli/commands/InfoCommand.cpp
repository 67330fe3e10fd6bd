// segue info <capture|session> [--json]: what a capture or a session holds — frames, fps,
// streams, joint set, and how well the skeleton was tracked — as text or as JSON.

#include <array>
#include <charconv>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "CliSupport.h"
#include "segue/capture/NativeFormat.h"
#include "segue/session/Session.h"

namespace segue::cli {
namespace {

using Json = nlohmann::ordered_json;

struct InfoOptions {
  std::string path;
  bool json = false;
};

double percent(std::int64_t part, std::int64_t whole) {
  return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}

Json describeTrack(const SkeletonTrack& track) {
  const TrackingStatistics stats = track.statistics();
  const std::int64_t samples = stats.tracked + stats.inferred + stats.notTracked;
  return {{"name", track.name()},
          {"role", toString(track.role())},
          {"joint_set", track.jointSet().name()},
          {"joints", track.jointCount()},
          {"frames", stats.frames},
          {"tracked_percent", percent(stats.tracked, samples)},
          {"inferred_percent", percent(stats.inferred, samples)},
          {"not_tracked_percent", percent(stats.notTracked, samples)},
          {"frames_fully_tracked", stats.framesFullyTracked}};
}

Json describeCapture(const Capture& capture, const std::filesystem::path& path) {
  Json json;
  json["name"] = capture.name();
  json["path"] = path.string();
  json["frames"] = capture.frameCount();
  json["fps"] = capture.fps();
  json["duration_s"] = capture.durationSeconds();
  if (capture.tracks().empty()) {
    json["joint_set"] = nullptr;
  } else {
    const JointSet& joints = capture.tracks().front().jointSet();
    json["joint_set"] = {{"name", joints.name()}, {"joints", joints.size()}};
  }
  if (const auto k = capture.intrinsics()) {
    json["depth"] = {{"frames", capture.depthSource()->frameCount()},
                     {"width", k->width},
                     {"height", k->height},
                     {"fx", k->fx},
                     {"fy", k->fy},
                     {"cx", k->cx},
                     {"cy", k->cy}};
  } else {
    json["depth"] = nullptr;
  }
  if (const ColourSource* colour = capture.colourSource()) {
    json["colour"] = {{"frames", colour->frameCount()},
                      {"width", colour->width()},
                      {"height", colour->height()},
                      {"registered", capture.colourRegisteredToDepth()}};
  } else {
    json["colour"] = nullptr;
  }
  Json tracks = Json::array();
  for (const SkeletonTrack& track : capture.tracks())
    tracks.push_back(describeTrack(track));
  json["tracks"] = std::move(tracks);
  json["markers"] = capture.markers().size();
  json["segments"] = capture.segments().size();
  json["notes"] = capture.notes();
  return json;
}

Json describeSession(const Session& session) {
  Json json;
  json["kind"] = "session";
  json["name"] = session.name();
  json["path"] = session.filePath().string();
  Json captures = Json::array();
  for (const SessionCapture& entry : session.captures()) {
    Json capture = describeCapture(*entry.capture, session.resolve(entry.path));
    capture["session_name"] = entry.name;
    captures.push_back(std::move(capture));
  }
  json["captures"] = std::move(captures);
  Json parameters = Json::object();
  for (const auto& [key, value] : session.parameters().values()) {
    // A named reference: clang before 16 cannot capture a structured binding.
    const std::string& name = key;
    std::visit([&parameters, &name](const auto& v) { parameters[name] = v; }, value);
  }
  json["parameters"] = std::move(parameters);
  Json results = Json::array();
  for (const auto& [key, result] : session.results()) {
    results.push_back(
        {{"key", key}, {"kind", result.kind}, {"file", result.file.generic_string()}});
  }
  json["results"] = std::move(results);
  return json;
}

// Shortest text that reads back as the same number ("30", "319.5").
std::string number(double value) {
  std::array<char, 32> text{};
  const auto [end, error] = std::to_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() ? std::string(text.data(), end) : "?";
}

std::string fixed(double value, int decimals) {
  std::array<char, 48> text{};
  std::snprintf(text.data(), text.size(), "%.*f", decimals, value);
  return text.data();
}

void printRow(std::ostream& out, const char* label, const std::string& value) {
  std::string padded = label;
  padded.resize(12, ' ');
  out << "  " << padded << value << "\n";
}

void printCapture(std::ostream& out, const Json& capture) {
  out << "capture " << capture["name"].get<std::string>() << "\n";
  printRow(out, "path", capture["path"].get<std::string>());
  printRow(out, "frames", std::to_string(capture["frames"].get<std::int64_t>()));
  printRow(out, "fps", number(capture["fps"].get<double>()));
  printRow(out, "duration", fixed(capture["duration_s"].get<double>(), 3) + " s");
  const Json& joints = capture["joint_set"];
  printRow(out, "joint set",
           joints.is_null() ? "none"
                            : joints["name"].get<std::string>() + " (" +
                                  std::to_string(joints["joints"].get<int>()) + " joints)");
  const Json& depth = capture["depth"];
  printRow(out, "depth",
           depth.is_null() ? "none"
                           : std::to_string(depth["width"].get<int>()) + "x" +
                                 std::to_string(depth["height"].get<int>()) + ", fx " +
                                 number(depth["fx"].get<double>()) + " fy " +
                                 number(depth["fy"].get<double>()) + " cx " +
                                 number(depth["cx"].get<double>()) + " cy " +
                                 number(depth["cy"].get<double>()));
  const Json& colour = capture["colour"];
  printRow(out, "colour",
           colour.is_null()
               ? "none"
               : std::to_string(colour["width"].get<int>()) + "x" +
                     std::to_string(colour["height"].get<int>()) +
                     (colour["registered"].get<bool>() ? ", registered to the depth"
                                                       : ", not registered to the depth"));
  printRow(out, "tracks", std::to_string(capture["tracks"].size()));
  for (const Json& track : capture["tracks"]) {
    out << "    " << track["name"].get<std::string>() << " (" << track["role"].get<std::string>()
        << ", " << track["joint_set"].get<std::string>() << "): tracked "
        << fixed(track["tracked_percent"].get<double>(), 1) << "%, inferred "
        << fixed(track["inferred_percent"].get<double>(), 1) << "%, not tracked "
        << fixed(track["not_tracked_percent"].get<double>(), 1) << "%; "
        << track["frames_fully_tracked"].get<std::int64_t>() << " of "
        << track["frames"].get<std::int64_t>() << " frames fully tracked\n";
  }
  printRow(out, "markers", std::to_string(capture["markers"].get<std::size_t>()));
  printRow(out, "segments", std::to_string(capture["segments"].get<std::size_t>()));
  for (const Json& note : capture["notes"])
    printRow(out, "note", note.get<std::string>());
}

std::string parameterText(const Json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) return number(value.get<double>());
  if (!value.is_array()) return value.dump();
  std::string text = "[";
  for (const Json& item : value)
    text += (text.size() > 1 ? ", " : "") + item.get<std::string>();
  return text + "]";
}

void printSession(std::ostream& out, const Json& session) {
  out << "session " << session["name"].get<std::string>() << "\n";
  printRow(out, "path", session["path"].get<std::string>());
  printRow(out, "captures", std::to_string(session["captures"].size()));
  printRow(out, "parameters", std::to_string(session["parameters"].size()));
  for (const auto& [key, value] : session["parameters"].items()) {
    out << "    " << key << " = " << parameterText(value) << "\n";
  }
  printRow(out, "results", std::to_string(session["results"].size()));
  for (const Json& result : session["results"]) {
    out << "    " << result["key"].get<std::string>() << ": " << result["kind"].get<std::string>()
        << " (" << result["file"].get<std::string>() << ")\n";
  }
  for (const Json& capture : session["captures"]) {
    out << "\n";
    printCapture(out, capture);
  }
}

int runInfo(const InfoOptions& options) {
  const std::filesystem::path path(options.path);
  const ProgressReporter progress({}, interruptToken());
  Json report;
  const std::optional<std::filesystem::path> sessionFile =
      isNativeCapture(path) ? std::nullopt : findSessionFile(path);
  if (sessionFile) {
    auto session = readSession(*sessionFile, progress);
    if (!session) return reportFailure("info", session.status());
    report = describeSession(*session);
  } else {
    auto capture = openCapture(path);
    if (!capture) return reportFailure("info", capture.status());
    report = Json{{"kind", "capture"}};
    report.update(describeCapture(*capture, path));
  }
  if (options.json) {
    std::cout << report.dump(2) << "\n";
  } else if (sessionFile) {
    printSession(std::cout, report);
  } else {
    printCapture(std::cout, report);
  }
  return kExitOk;
}

Command makeInfoCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "info",
      "Show what a capture or session holds: frames, fps, streams, joint set and per-track "
      "tracking statistics");
  auto options = std::make_shared<InfoOptions>();
  app->add_option("path", options->path,
                  "A capture (a native capture folder, or a file an importer reads) or a session "
                  "(a session .json file, or a folder holding session.segue.json)")
      ->required();
  app->add_flag("--json", options->json, "Print the report as JSON");
  app->footer("Exit codes: 0 success, 1 unreadable path or data, 2 bad command line.");
  return {app, [options] { return runInfo(*options); }};
}

SEGUE_REGISTER_COMMAND(makeInfoCommand);

}  // namespace
}  // namespace segue::cli
