// segue recognize: gestures by example (the transition paper's character answers what the person
// does). Three uses:
//   --build --vocabulary V <tagged captures...>   a vocabulary from the captures' markers
//   --vocabulary V <captures...> [--out events.json] [--script triggers.json --map G=clip]
//                                                  events, streamed frame by frame
//   --evaluate <tagged captures...>               leave-one-person-out: per gesture precision,
//                                                  recall, F1, latency and the margin curve

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include "CaptureInputs.h"
#include "CliSupport.h"
#include "TrackSelection.h"
#include "segue/analysis/GestureEvaluation.h"
#include "segue/animation/TransitionScript.h"
#include "segue/util/AtomicFile.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "recognize";

struct RecognizeCommandOptions {
  std::vector<std::string> inputs;
  std::string vocabulary;
  bool build = false;
  bool evaluate = false;
  std::string track;
  std::string metric = "discriminant";
  double threshold = 0.0;  // 0: the metric's default
  double margin = 0.0;     // 0: the metric's default
  int refractory = GestureDetectorOptions{}.refractoryFrames;
  int tolerance = 10;
  double minPrecision = 0.8;
  std::string out;
  std::string script;
  std::vector<std::string> clipMap;
  bool quiet = false;
};

// The inputs' chosen tracks with their markers as tagged actions.
struct TaggedInputs {
  std::vector<LoadedCapture> captures;
  std::vector<GroupedTrack> tracks;
};

Result<TaggedInputs> loadTagged(const RecognizeCommandOptions& o, const ProgressReporter& progress,
                                bool needTags) {
  auto loaded = loadCaptureInputs(o.inputs, progress);
  if (!loaded) return loaded.status();
  TaggedInputs inputs{std::move(*loaded), {}};
  for (const LoadedCapture& entry : inputs.captures) {
    auto track = chooseTrack(*entry.capture, o.track, {TrackRole::Sensor, TrackRole::Reestimated});
    if (!track) return track.status();
    GroupedTrack grouped{{entry.name, *track, {}}, performerOf(entry.name)};
    for (const FrameMarker& marker : entry.capture->markers())
      grouped.tagged.actions.emplace_back(marker.frame, marker.label);
    if (needTags && grouped.tagged.actions.empty()) {
      return Status(StatusCode::InvalidArgument,
                    "capture '" + entry.name +
                        "' has no markers: tagged actions are what a vocabulary is built from and "
                        "measured against (MSRC-12 .tagstream files, a capture's markers)");
    }
    inputs.tracks.push_back(std::move(grouped));
  }
  return inputs;
}

GestureDetectorOptions detectorOptions(const RecognizeCommandOptions& o, GestureMetric metric) {
  GestureDetectorOptions options = defaultDetectorOptions(metric);
  if (o.threshold > 0.0) options.threshold = o.threshold;
  if (o.margin > 0.0) options.margin = o.margin;
  options.refractoryFrames = o.refractory;
  return options;
}

void printScoreTable(const std::vector<GestureScore>& perGesture, double fps) {
  std::printf("%-12s %9s %9s %9s %8s %10s\n", "gesture", "precision", "recall", "F1", "actions",
              "detections");
  for (const GestureScore& g : perGesture) {
    if (g.actions == 0 && g.detections == 0) continue;  // not in these recordings
    std::printf("%-12s %9.3f %9.3f %9.3f %8d %10d\n", g.name.c_str(), g.precision(), g.recall(),
                g.f1(), g.actions, g.detections);
  }
  const GestureScore total = totalScore(perGesture);
  std::printf("%-12s %9.3f %9.3f %9.3f %8d %10d\n", "all", total.precision(), total.recall(),
              total.f1(), total.actions, total.detections);
  std::vector<std::int64_t> latencies = total.latencies;
  if (latencies.empty()) return;
  std::sort(latencies.begin(), latencies.end());
  auto at = [&latencies](double q) {
    return latencies[static_cast<std::size_t>(q * static_cast<double>(latencies.size() - 1))];
  };
  const double ms = fps > 0.0 ? 1000.0 / fps : 0.0;
  std::printf(
      "latency, detection minus action point (frames): 10%% %lld, median %lld, 90%% %lld "
      "(median %.0f ms at %.0f frames/s)\n",
      static_cast<long long>(at(0.1)), static_cast<long long>(at(0.5)),
      static_cast<long long>(at(0.9)), static_cast<double>(at(0.5)) * ms, fps);
}

double frameRateOf(const TaggedInputs& inputs) {
  return inputs.captures.empty() ? 30.0 : inputs.captures.front().capture->fps();
}

int runBuild(const RecognizeCommandOptions& o, const GestureFeatureSpec& spec,
             const ProgressReporter& progress) {
  auto inputs = loadTagged(o, progress, true);
  if (!inputs) return reportFailure(kCommand, inputs.status());
  std::vector<TaggedTrack> tagged;
  for (const GroupedTrack& track : inputs->tracks)
    tagged.push_back(track.tagged);
  int skipped = 0;
  auto vocabulary = GestureVocabulary::fromTagged(tagged, spec, &skipped);
  if (!vocabulary) return reportFailure(kCommand, vocabulary.status());
  if (Status written = vocabulary->write(o.vocabulary); !written) {
    return reportFailure(kCommand, written);
  }
  std::printf(
      "%s: %zu gestures, %zu examples, %zu background windows (%d actions skipped: "
      "window outside the recording or without a skeleton)\n",
      o.vocabulary.c_str(), vocabulary->gestures().size(), vocabulary->exampleCount(),
      vocabulary->background().size(), skipped);
  for (const GestureClass& gesture : vocabulary->gestures())
    std::printf("  %-12s %zu examples\n", gesture.name.c_str(), gesture.examples.size());
  return kExitOk;
}

int runEvaluate(const RecognizeCommandOptions& o, const GestureFeatureSpec& spec,
                const ProgressReporter& progress) {
  auto inputs = loadTagged(o, progress, true);
  if (!inputs) return reportFailure(kCommand, inputs.status());
  // A given vocabulary is measured on the inputs as it is: no hold-out (the user vouches that
  // they are not its examples).
  std::optional<GestureVocabulary> given;
  if (!o.vocabulary.empty()) {
    auto vocabulary = GestureVocabulary::read(o.vocabulary);
    if (!vocabulary) return reportFailure(kCommand, vocabulary.status());
    given = std::move(*vocabulary);
  }
  const GestureMetric metric = given ? given->spec().metric : spec.metric;
  const GestureDetectorOptions detector = detectorOptions(o, metric);
  GestureEvaluationOptions options{spec, detector, GestureKnob::Margin,
                                   defaultSweep(GestureKnob::Margin, metric), o.tolerance};
  // The margin in use is one of the sweep, so its row and the table agree.
  std::vector<double>& margins = options.values;
  margins.push_back(detector.margin);
  std::sort(margins.begin(), margins.end());
  margins.erase(std::unique(margins.begin(), margins.end(),
                            [](double a, double b) { return std::abs(a - b) < 1e-9; }),
                margins.end());
  Result<GestureSweep> sweep = Status(StatusCode::Internal, "not run");
  if (given) {
    std::vector<const GroupedTrack*> tests;
    for (const GroupedTrack& track : inputs->tracks)
      tests.push_back(&track);
    sweep = sweepVocabulary(*given, tests, options);
  } else {
    sweep = leaveOneGroupOut(inputs->tracks, options, progress);
  }
  if (!sweep) return reportFailure(kCommand, sweep.status());
  const auto current = static_cast<std::size_t>(
      std::find_if(sweep->values.begin(), sweep->values.end(),
                   [&](double m) { return std::abs(m - detector.margin) < 1e-9; }) -
      sweep->values.begin());
  std::printf(
      "%s, %zu recordings, detections within +-%d frames of an action point, "
      "threshold %.2f, margin %.2f:\n",
      o.vocabulary.empty() ? "leave-one-person-out" : o.vocabulary.c_str(), inputs->tracks.size(),
      o.tolerance, detector.threshold, detector.margin);
  printScoreTable(sweep->perGesture[current], frameRateOf(*inputs));
  const std::vector<GestureScore> totals = sweep->totals();
  std::printf("\n   margin  precision  recall     F1\n");
  for (std::size_t t = 0; t < totals.size(); ++t) {
    std::printf("%9.2f %10.3f %7.3f %6.3f%s\n", sweep->values[t], totals[t].precision(),
                totals[t].recall(), totals[t].f1(), t == current ? "  (in use)" : "");
  }
  const std::size_t point = precisionOperatingPoint(totals, o.minPrecision);
  std::printf("operating point for precision %.2f: margin %.2f (precision %.3f, recall %.3f)%s\n",
              o.minPrecision, sweep->values[point], totals[point].precision(),
              totals[point].recall(),
              totals[point].precision() >= o.minPrecision ? "" : ": not reached, the most precise");
  return kExitOk;
}

Result<std::map<std::string, std::string>> parseClipMap(const std::vector<std::string>& entries) {
  std::map<std::string, std::string> map;
  for (const std::string& entry : entries) {
    const auto equals = entry.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == entry.size()) {
      return Status(StatusCode::InvalidArgument, "--map takes GESTURE=CLIP, got '" + entry + "'");
    }
    map[entry.substr(0, equals)] = entry.substr(equals + 1);
  }
  return map;
}

int runRecognize(const RecognizeCommandOptions& o, const ProgressReporter& progress) {
  auto vocabulary = GestureVocabulary::read(o.vocabulary);
  if (!vocabulary) return reportFailure(kCommand, vocabulary.status());
  auto clipMap = parseClipMap(o.clipMap);
  if (!clipMap) return reportFailure(kCommand, clipMap.status());
  if (!o.script.empty() && o.inputs.size() != 1) {
    return reportFailure(kCommand, Status(StatusCode::InvalidArgument,
                                          "--script writes the triggers of one recording: give "
                                          "one capture"));
  }
  auto inputs = loadTagged(o, progress, false);
  if (!inputs) return reportFailure(kCommand, inputs.status());
  const GestureDetectorOptions detector = detectorOptions(o, vocabulary->spec().metric);
  nlohmann::json captures = nlohmann::json::array();
  std::vector<GestureScore> scores;
  std::vector<TriggerEvent> triggers;
  int unmapped = 0;
  for (const GroupedTrack& track : inputs->tracks) {
    const SkeletonTrack& skeleton = *track.tagged.track;
    auto trace = scoreTrack(*vocabulary, skeleton);
    if (!trace) {
      return reportFailure(kCommand, Status(trace.status().code(), "'" + track.tagged.name + "': " +
                                                                       trace.status().message()));
    }
    const std::vector<GestureEvent> events = detectEvents(*trace, detector);
    nlohmann::json list = nlohmann::json::array();
    for (const GestureEvent& event : events) {
      const std::string& name =
          vocabulary->gestures()[static_cast<std::size_t>(event.gesture)].name;
      // The decision comes at `frame`; past the stream's end (a dip settled by its end) the last.
      const std::int64_t at = std::min(event.frame, skeleton.frameCount() - 1);
      const double time = skeleton.timestamp(at) - skeleton.timestamp(0);
      list.push_back({{"gesture", name},
                      {"frame", event.frame},
                      {"time", time},
                      {"matched_frame", event.matchedFrame},
                      {"distance", event.distance},
                      {"confidence", event.confidence}});
      if (o.out.empty()) {
        std::printf("%s  %8.3f s  frame %6lld  %-12s confidence %.2f\n", track.tagged.name.c_str(),
                    time, static_cast<long long>(event.frame), name.c_str(), event.confidence);
      }
      const auto clip = clipMap->find(name);
      if (clip == clipMap->end()) {
        ++unmapped;
      } else if (triggers.empty() || time > triggers.back().time) {
        triggers.push_back({time, clip->second, 0.0});
      }
    }
    if (!track.tagged.actions.empty()) {
      scoreEvents(*vocabulary, events, track.tagged.actions, o.tolerance, scores);
    }
    captures.push_back({{"capture", track.tagged.name},
                        {"track", skeleton.name()},
                        {"frames", skeleton.frameCount()},
                        {"events", std::move(list)}});
  }
  if (!o.out.empty()) {
    const nlohmann::json report = {
        {"format", "segue.gesture_events"}, {"version", 1},
        {"vocabulary", o.vocabulary},       {"threshold", detector.threshold},
        {"margin", detector.margin},        {"latency_frames", detector.peakFrames},
        {"captures", std::move(captures)}};
    if (Status written = writeFileAtomically(o.out, report.dump(1) + "\n"); !written) {
      return reportFailure(kCommand, written);
    }
  }
  if (!o.script.empty()) {
    nlohmann::json script = nlohmann::json::array();
    for (const TriggerEvent& trigger : triggers)
      script.push_back({{"time", trigger.time}, {"clip", trigger.clip}});
    if (Status written = writeFileAtomically(o.script, script.dump(1) + "\n"); !written) {
      return reportFailure(kCommand, written);
    }
    std::fprintf(stderr, "segue %s: %zu triggers written to %s (%d events of unmapped gestures)\n",
                 kCommand, triggers.size(), o.script.c_str(), unmapped);
  }
  if (!scores.empty() && !o.quiet) {
    std::printf("against the recordings' markers (+-%d frames):\n", o.tolerance);
    printScoreTable(scores, frameRateOf(*inputs));
  }
  return kExitOk;
}

int runCommand(const RecognizeCommandOptions& o) {
  const ProgressReporter progress = stderrProgress(o.quiet);
  GestureFeatureSpec spec;
  spec.metric = o.metric == "landmark" ? GestureMetric::Landmark : GestureMetric::Discriminant;
  if (o.build) return runBuild(o, spec, progress);
  if (o.evaluate) return runEvaluate(o, spec, progress);
  return runRecognize(o, progress);
}

Command makeRecognizeCommand(CLI::App& parent) {
  auto options = std::make_shared<RecognizeCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      kCommand, "Gestures by example: build a vocabulary, recognise, or evaluate on tagged people");
  app->add_option("inputs", options->inputs,
                  "Captures or sessions (MSRC-12 .csv with .tagstream, native captures with "
                  "markers, any importer's skeletons)")
      ->required();
  app->add_option("--vocabulary", options->vocabulary,
                  "Gesture vocabulary file (JSON): read, or written by --build");
  auto* build = app->add_flag("--build", options->build,
                              "Build the vocabulary from the inputs' markers and write it");
  auto* evaluate = app->add_flag(
      "--evaluate", options->evaluate,
      "Measure on the inputs' markers: leave-one-person-out, or the --vocabulary given");
  build->excludes(evaluate);
  app->add_option("--track", options->track,
                  "Track by role (sensor, reestimated, truth) or name; default: the sensor's");
  app->add_option("--metric", options->metric, "For --build and --evaluate: how windows compare")
      ->check(CLI::IsMember({"discriminant", "landmark"}));
  app->add_option("--threshold", options->threshold,
                  "Loose gate on a gesture's score; default: the metric's (discriminant 2.0 "
                  "spreads, landmark 0.5 torso lengths)")
      ->check(CLI::PositiveNumber);
  app->add_option("--margin", options->margin,
                  "The precision knob: a detection's score at most this times the runner-up's "
                  "(next gesture, background, near miss); default: the metric's (0.8, 0.9)")
      ->check(CLI::Range(0.01, 1.0));
  app->add_option("--refractory", options->refractory, "Frames without events after one")
      ->check(CLI::Range(0, 10000));
  app->add_option("--tolerance", options->tolerance,
                  "Frames either side of an action point a detection may be (MSRC-12: 10)")
      ->check(CLI::Range(0, 1000));
  app->add_option("--min-precision", options->minPrecision,
                  "--evaluate: the precision the suggested operating point must reach")
      ->check(CLI::Range(0.0, 1.0));
  app->add_option("--out", options->out, "Write the events as JSON (segue.gesture_events)");
  app->add_option("--script", options->script,
                  "Write a trigger script for `segue transition --script` from the events");
  app->add_option("--map", options->clipMap,
                  "GESTURE=CLIP: the clip a gesture triggers in the script (repeatable)");
  app->add_flag("-q,--quiet", options->quiet, "No progress on stderr");
  app->callback([options] {
    if ((options->build || !options->evaluate) && options->vocabulary.empty()) {
      throw CLI::ValidationError("--vocabulary", options->build ? "--build needs the file to write"
                                                                : "recognising needs a vocabulary");
    }
    if (!options->script.empty() && options->clipMap.empty()) {
      throw CLI::ValidationError("--script", "needs --map GESTURE=CLIP for each gesture to use");
    }
  });
  return {app, [options] { return runCommand(*options); }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeRecognizeCommand);

}  // namespace segue::cli
