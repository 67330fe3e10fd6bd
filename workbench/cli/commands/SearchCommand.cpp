// segue search <corpus output> --query <capture> [--frames a:b]: the windows of a corpus that
// best match a motion, by DistMotion with the query's length as the window, from the search index
// `segue corpus` wrote (the clips' pose features; no clip is read again).

#include <charconv>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "CliSupport.h"
#include "TrackSelection.h"
#include "segue/corpus/MotionSearch.h"
#include "segue/session/Session.h"
#include "segue/util/AtomicFile.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "search";

struct SearchOptions {
  std::string corpus;
  std::string query;
  std::string frames;  // "a:b", inclusive; empty: the whole capture
  std::string track;
  int count = 10;
  double separation = MotionSearchOptions{}.separation;
  std::string json;
};

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// "a:b" -> [a, b], inclusive.
Result<std::pair<std::int64_t, std::int64_t>> parseFrames(const std::string& text) {
  const auto colon = text.find(':');
  std::int64_t first = 0;
  std::int64_t last = 0;
  const auto parse = [](std::string_view part, std::int64_t& value) {
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    return error == std::errc() && end == part.data() + part.size();
  };
  if (colon == std::string::npos || !parse(std::string_view(text).substr(0, colon), first) ||
      !parse(std::string_view(text).substr(colon + 1), last) || first < 0 || last <= first) {
    return Status(StatusCode::InvalidArgument,
                  "--frames must be first:last with first < last, got '" + text + "'");
  }
  return std::pair{first, last};
}

int runSearch(const SearchOptions& o) {
  MotionSearchOptions search{.count = o.count, .separation = o.separation};
  if (Status valid = search.validate(); !valid) {
    std::cerr << "segue search: " << valid.describe() << "\n";
    return kExitUsageError;
  }
  std::optional<std::pair<std::int64_t, std::int64_t>> range;
  if (!o.frames.empty()) {
    auto parsed = parseFrames(o.frames);
    if (!parsed) {
      std::cerr << "segue search: " << parsed.status().describe() << "\n";
      return kExitUsageError;
    }
    range = *parsed;
  }
  const auto reading = std::chrono::steady_clock::now();
  std::filesystem::path indexFile = o.corpus;
  if (std::filesystem::is_directory(indexFile)) indexFile /= kMotionSearchIndexFile;
  auto index = readMotionSearchIndex(indexFile);
  if (!index) return reportFailure(kCommand, index.status());
  const double readMs = millisecondsSince(reading);

  auto capture = openCapture(o.query);
  if (!capture) return reportFailure(kCommand, capture.status());
  auto track = chooseTrack(*capture, o.track);
  if (!track) return reportFailure(kCommand, track.status());
  auto features = PoseFeatures::extract(**track, index->spec);
  if (!features) return reportFailure(kCommand, features.status());
  std::int64_t first = range ? range->first : 0;
  std::int64_t last = range ? range->second : features->frameCount() - 1;
  if (last >= features->frameCount()) {
    return reportFailure(kCommand, Status(StatusCode::InvalidArgument,
                                          "--frames " + o.frames + " reaches past the query's " +
                                              std::to_string(features->frameCount()) + " frames",
                                          Location{.file = o.query}));
  }
  // DistMotion's window is 2N frames: an odd range gives up its last frame.
  if ((last - first + 1) % 2 != 0) --last;
  auto query = sliceFeatures(*features, first, last - first + 1);
  if (!query) return reportFailure(kCommand, query.status());
  if (query->validFrameCount() != query->frameCount()) {
    return reportFailure(
        kCommand,
        Status(StatusCode::InvalidArgument,
               "the query's frames " + std::to_string(first) + ".." + std::to_string(last) +
                   " include " + std::to_string(query->frameCount() - query->validFrameCount()) +
                   " whose feature joints are not tracked: choose others with --frames",
               Location{.file = o.query}));
  }
  const auto searching = std::chrono::steady_clock::now();
  auto matches = searchMotion(*index, *query, search, stderrProgress(true));
  if (!matches) return reportFailure(kCommand, matches.status());
  const double searchMs = millisecondsSince(searching);

  std::printf(
      "query: %s frames %lld..%lld (%lld frames); index: %zu clips, %lld frames, read in "
      "%.0f ms; searched in %.1f ms\n",
      o.query.c_str(), static_cast<long long>(first), static_cast<long long>(last),
      static_cast<long long>(query->frameCount()), index->clips.size(),
      static_cast<long long>(index->frames()), readMs, searchMs);
  if (matches->empty()) {
    std::printf("no corpus clip holds a window of %lld frames with every feature joint tracked\n",
                static_cast<long long>(query->frameCount()));
  }
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  int rank = 0;
  for (const MotionMatch& match : *matches) {
    const PoseFeatures& clip = index->clips[static_cast<std::size_t>(match.clip)];
    const double fps = index->fps[static_cast<std::size_t>(match.clip)];
    std::printf("%3d  %-40s frames %6lld..%-6lld (%7.2f s)  DistMotion %.4f\n", ++rank,
                clip.name().c_str(), static_cast<long long>(match.firstFrame),
                static_cast<long long>(match.lastFrame),
                static_cast<double>(match.firstFrame) / fps, static_cast<double>(match.cost));
    list.push_back({{"clip", clip.name()},
                    {"first_frame", match.firstFrame},
                    {"last_frame", match.lastFrame},
                    {"first_second", static_cast<double>(match.firstFrame) / fps},
                    {"distmotion", match.cost}});
  }
  if (!o.json.empty()) {
    const nlohmann::ordered_json report = {{"query", o.query},
                                           {"first_frame", first},
                                           {"last_frame", last},
                                           {"window", query->frameCount() / 2},
                                           {"index", indexFile.string()},
                                           {"search_ms", searchMs},
                                           {"matches", list}};
    if (Status written = writeFileAtomically(o.json, report.dump(2) + "\n"); !written) {
      return reportFailure(kCommand, written);
    }
  }
  return kExitOk;
}

Command makeSearchCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "search",
      "Find the k windows of a corpus that best match a motion (DistMotion, the query's length "
      "as the window), from the search index `segue corpus` writes");
  auto o = std::make_shared<SearchOptions>();
  app->add_option("corpus", o->corpus, "A `segue corpus` output folder (or its search-index.bin)")
      ->required();
  app->add_option("--query", o->query, "The motion to look for: any readable capture")->required();
  app->add_option("--frames", o->frames,
                  "The query's frames first:last, inclusive [default: the whole capture]");
  app->add_option("--track", o->track,
                  "The query's track: a role (sensor, reestimated, truth) or a name");
  app->add_option("-k,--count", o->count, "Matches to list")->capture_default_str();
  app->add_option("--separation", o->separation,
                  "Two matches in one clip lie at least this share of the query's length apart")
      ->capture_default_str();
  app->add_option("--json", o->json, "Also write the matches as JSON");
  app->footer(
      "Exit codes: 0 success (also when nothing matches), 1 unreadable index or query, 2 "
      "bad command line.");
  return {app, [o] { return runSearch(*o); }};
}

SEGUE_REGISTER_COMMAND(makeSearchCommand);

}  // namespace
}  // namespace segue::cli
