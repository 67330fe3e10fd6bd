#include "segue/animation/TransitionScript.h"
#include "segue/util/AtomicFile.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "segue/util/JsonErrors.h"
#include "segue/util/NumberText.h"

namespace segue {
namespace {

using nlohmann::json;

Status eventError(const std::string& file, std::size_t index, const std::string& message) {
  return Status(StatusCode::Malformed, message,
                Location{.file = file, .field = "event " + std::to_string(index)});
}

json decisionJson(const TransitionDecision& d, const ClipLibrary& library) {
  return json{{"time", d.time},
              {"source", d.sourceClip >= 0 ? library.clip(d.sourceClip).name() : ""},
              {"target", library.clip(d.targetClip).name()},
              {"method", toString(d.method)},
              {"applied", toString(d.applied)},
              {"sourceTime", d.sourceTime},
              {"sourceLength", d.sourceLength},
              {"targetLength", d.targetLength},
              {"targetClipTime", d.targetClipTime},
              {"s", d.normalizedTime},
              {"fadeLength", d.fadeLength},
              {"similarity", d.similarity},
              {"targetWeight", d.targetWeight},
              {"sourceFadeLength", d.sourceFadeLength}};
}

json metricsJson(const ArtifactMetrics& m) {
  return json{{"windowStart", m.windowStart},
              {"windowEnd", m.windowEnd},
              {"samples", m.samples},
              {"bounce", m.bounce},
              {"jerkEnergy", m.jerkEnergy},
              {"boneLengthError", m.boneLengthError},
              {"footSliding", m.footSliding},
              {"plantedSamples", m.plantedSamples},
              {"naturalnessMean", m.naturalnessMean},
              {"naturalnessMax", m.naturalnessMax}};
}

}  // namespace

Result<std::vector<TriggerEvent>> parseTriggerScript(std::string_view text,
                                                     const std::string& fileName) {
  json document;
  try {
    document = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& error) {
    return Status(
        StatusCode::Malformed, std::string("not valid JSON: ") + error.what(),
        Location{.file = fileName, .line = lineOfByte(text, error.byte > 0 ? error.byte - 1 : 0)});
  } catch (const json::out_of_range& error) {
    const JsonNumberRangeError range = describeJsonNumberRange(text, error.what());
    return Status(StatusCode::Malformed, "not valid JSON: " + range.reason,
                  Location{.file = fileName, .line = range.line});
  }
  if (!document.is_array()) {
    return Status(
        StatusCode::Malformed,
        "a trigger script is a JSON list of events like {\"time\": 1.2, \"clip\": \"hurray\"}",
        Location{.file = fileName});
  }
  std::vector<TriggerEvent> events;
  events.reserve(document.size());
  for (std::size_t i = 0; i < document.size(); ++i) {
    const json& item = document[i];
    if (!item.is_object())
      return eventError(fileName, i, "an event is an object with \"time\" and \"clip\"");
    for (const auto& [key, value] : item.items()) {
      if (key != "time" && key != "clip" && key != "clipTime") {
        return eventError(fileName, i,
                          "unknown key \"" + key +
                              "\" (an event has \"time\", \"clip\" and optionally \"clipTime\")");
      }
    }
    if (!item.contains("time") || !item["time"].is_number()) {
      return eventError(fileName, i, "\"time\" must be a number of seconds");
    }
    if (!item.contains("clip") || !item["clip"].is_string()) {
      return eventError(fileName, i, "\"clip\" must be the name of a clip");
    }
    if (item.contains("clipTime") && !item["clipTime"].is_number()) {
      return eventError(fileName, i, "\"clipTime\" must be a number of seconds into the clip");
    }
    events.push_back(
        {item["time"].get<double>(), item["clip"].get<std::string>(), item.value("clipTime", 0.0)});
  }
  return events;
}

Result<std::vector<TriggerEvent>> readTriggerScript(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    return Status(StatusCode::NotFound, "cannot open trigger script",
                  Location{.file = file.string()});
  std::ostringstream content;
  content << in.rdbuf();
  return parseTriggerScript(content.str(), file.string());
}

Status validateTriggerEvents(std::span<const TriggerEvent> events, const ClipLibrary& library,
                             const std::string& fileName) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    const TriggerEvent& event = events[i];
    if (!std::isfinite(event.time) || event.time < 0.0) {
      return Status(StatusCode::InvalidArgument,
                    "time must be finite and >= 0, got " + std::to_string(event.time),
                    Location{.file = fileName, .field = "event " + std::to_string(i)});
    }
    if (i > 0 && !(event.time > events[i - 1].time)) {
      return Status(StatusCode::InvalidArgument,
                    "events must come in increasing time order: t = " + std::to_string(event.time) +
                        " s follows t = " + std::to_string(events[i - 1].time) + " s",
                    Location{.file = fileName, .field = "event " + std::to_string(i)});
    }
    const auto clip = library.find(event.clip);
    if (!clip) {
      return Status(StatusCode::NotFound,
                    "unknown clip '" + event.clip + "'; the clips are " + library.names(),
                    Location{.file = fileName, .field = "event " + std::to_string(i)});
    }
    const double length = library.clip(*clip).length();
    if (!(event.clipTime >= 0.0 && event.clipTime <= length)) {
      return Status(StatusCode::InvalidArgument,
                    "clipTime " + std::to_string(event.clipTime) + " s is outside clip '" +
                        event.clip + "' (0.." + std::to_string(length) + " s)",
                    Location{.file = fileName, .field = "event " + std::to_string(i)});
    }
  }
  return Status::ok();
}

Status ScriptOptions::validate() const {
  SEGUE_RETURN_IF_ERROR(transition.validate());
  SEGUE_RETURN_IF_ERROR(animator.validate());
  SEGUE_RETURN_IF_ERROR(artifacts.validate());
  if (!(sampleRate >= 0.0) || !std::isfinite(sampleRate)) {
    return Status(StatusCode::InvalidArgument, "sample rate must be >= 0 (0: the start clip's)");
  }
  if (!std::isfinite(duration))
    return Status(StatusCode::InvalidArgument, "duration must be finite");
  if (animator.poseSpace == PoseSpace::Positions &&
      (method == TransitionMethod::Spline || method == TransitionMethod::Inertialization)) {
    return Status(
        StatusCode::InvalidArgument,
        std::string("the ") + toString(method) + " method works on local rotations, not positions");
  }
  return Status::ok();
}

double transitionLength(const TransitionDecision& decision, const TransitionParameters& transition,
                        const ArtifactParameters& artifacts) {
  switch (decision.applied) {
    case AppliedTransition::CrossFade:
      return decision.fadeLength;
    case AppliedTransition::Blend:
      return std::max(decision.fadeLength, decision.sourceFadeLength);
    case AppliedTransition::Spline:
      return 4.0 * transition.splineKnotSpacing;
    case AppliedTransition::Inertialization:
      return artifacts.inertializationHalfLives * transition.inertializationHalfLife;
    case AppliedTransition::Immediate:
    case AppliedTransition::Start:
      return 0.0;
  }
  return 0.0;
}

std::vector<std::uint8_t> plantedFlags(const ClipLibrary& library, const FootContact& feet,
                                       const TransitionDecision& decision,
                                       std::span<const double> times) {
  const auto footCount = static_cast<std::size_t>(feet.footCount());
  std::vector<std::uint8_t> flags(times.size() * footCount, 0);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double elapsed = times[k] - decision.time;
    for (std::size_t f = 0; f < footCount; ++f) {
      const int foot = static_cast<int>(f);
      bool planted = true;
      if (decision.sourceClip >= 0) {
        // The source as if it had gone on (or as it was, before the trigger).
        const Clip& source = library.clip(decision.sourceClip);
        planted =
            feet.planted(decision.sourceClip, source.wrapTime(decision.sourceTime + elapsed), foot);
      }
      if (elapsed >= 0.0) {
        planted =
            planted && feet.planted(decision.targetClip, decision.targetClipTime + elapsed, foot);
      }
      flags[k * footCount + f] = planted ? 1 : 0;
    }
  }
  return flags;
}

Result<ScriptResult> runTriggerScript(std::shared_ptr<const ClipLibrary> library,
                                      std::shared_ptr<const ClipSimilarity> similarity,
                                      std::span<const TriggerEvent> events,
                                      const ScriptOptions& options) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  const auto start = library->find(options.startClip);
  if (!start) {
    return Status(StatusCode::NotFound, "unknown start clip '" + options.startClip +
                                            "'; the clips are " + library->names());
  }
  SEGUE_RETURN_IF_ERROR(validateTriggerEvents(events, *library));

  // Every command first (the animator is a timeline), then the frames.
  Result<Animator> made = Animator::create(library, options.animator);
  if (!made) return made.status();
  Animator& animator = *made;
  const TransitionPolicy policy(options.transition, similarity);
  SEGUE_RETURN_IF_ERROR(animator.play(0.0, *start));
  ScriptResult result;
  for (std::size_t i = 0; i < events.size(); ++i) {
    auto decision = policy.trigger(animator, events[i].time, *library->find(events[i].clip),
                                   options.method, PlayOptions{.clipTime = events[i].clipTime});
    if (!decision.isOk()) {
      Status status = decision.status();
      return status.within(Location{.field = "event " + std::to_string(i)});
    }
    result.transitions.push_back({*decision, {}});
  }
  const double rate = options.sampleRate > 0.0 ? options.sampleRate : library->clip(*start).fps();
  double end = library->clip(*start).length();
  if (!events.empty())
    end = events.back().time + library->clip(*library->find(events.back().clip)).length();
  if (options.duration > 0.0) end = options.duration;
  const auto frames = static_cast<std::int64_t>(std::floor(end * rate + 1e-9)) + 1;

  const Rig& rig = library->rig();
  const auto n = static_cast<std::size_t>(rig.jointCount());
  const auto clips = static_cast<std::size_t>(library->size());
  result.sampleRate = rate;
  result.times.resize(static_cast<std::size_t>(frames));
  result.poses.resize(static_cast<std::size_t>(frames));
  result.positions.resize(static_cast<std::size_t>(frames) * n);
  result.clipWeights.assign(static_cast<std::size_t>(frames) * clips, 0.0F);
  AnimatorScratch scratch = animator.makeScratch();
  std::vector<Eigen::Quaternionf> globals(n);
  std::vector<LayerState> layers(static_cast<std::size_t>(animator.instanceCount()) + 1);
  for (std::int64_t f = 0; f < frames; ++f) {
    const auto fu = static_cast<std::size_t>(f);
    const double t = static_cast<double>(f) / rate;
    result.times[fu] = t;
    const std::span<Eigen::Vector3f> positions(result.positions.data() + fu * n, n);
    animator.samplePositions(t, positions, scratch);
    if (options.animator.poseSpace == PoseSpace::Positions) {
      rig.toLocalPose(positions, result.poses[fu], globals);
    } else {
      animator.sample(t, result.poses[fu], scratch);
    }
    const int count = animator.layers(t, layers);
    for (int k = 0; k < count; ++k) {
      const LayerState& layer = layers[static_cast<std::size_t>(k)];
      result.clipWeights[fu * clips + static_cast<std::size_t>(layer.clip)] +=
          layer.normalizedWeight;
    }
  }

  // Metrics per transition over its window, cut short by the next trigger.
  const PoseDatabase database(*library);
  const FootContact feet(*library, options.artifacts);
  for (std::size_t i = 0; i < result.transitions.size(); ++i) {
    const TransitionDecision& decision = result.transitions[i].decision;
    double windowEnd = decision.time +
                       transitionLength(decision, options.transition, options.artifacts) +
                       options.artifacts.postMargin;
    if (i + 1 < events.size()) windowEnd = std::min(windowEnd, events[i + 1].time);
    const double windowStart = std::max(0.0, decision.time - options.artifacts.preWindow);
    // Frames inside the window; a window past the end of the output (--duration) is empty.
    const auto first =
        std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(windowStart * rate - 1e-9)));
    const auto last = std::min<std::int64_t>(
        frames - 1, static_cast<std::int64_t>(std::floor(windowEnd * rate + 1e-9)));
    if (last < first) continue;
    const std::span<const double> times(result.times.data() + first,
                                        static_cast<std::size_t>(last - first + 1));
    const auto planted = plantedFlags(*library, feet, decision, times);
    result.transitions[i].metrics = measureArtifacts(
        std::span<const Eigen::Vector3f>(
            result.positions.data() + static_cast<std::size_t>(first) * n, times.size() * n),
        rate, times.front(), rig, planted, feet, database);
  }
  return result;
}

std::string formatAnimationCsv(const ScriptResult& result, const ClipLibrary& library) {
  const JointSet& set = library.rig().jointSet();
  std::string text = "time";
  for (const Joint& joint : set.joints()) {
    for (const char* axis : {"_x", "_y", "_z"})
      text += "," + joint.name + axis;
  }
  for (int c = 0; c < library.size(); ++c)
    text += ",weight_" + library.clip(c).name();
  text += '\n';
  const auto n = static_cast<std::size_t>(set.size());
  const auto clips = static_cast<std::size_t>(library.size());
  for (std::size_t f = 0; f < result.times.size(); ++f) {
    detail::appendFixed(text, result.times[f], 6);
    for (std::size_t j = 0; j < n; ++j) {
      for (int axis = 0; axis < 3; ++axis) {
        text += ',';
        detail::appendFixed(text, result.positions[f * n + j][axis], 6);
      }
    }
    for (std::size_t c = 0; c < clips; ++c) {
      text += ',';
      detail::appendFixed(text, result.clipWeights[f * clips + c], 6);
    }
    text += '\n';
  }
  return text;
}

std::string formatTransitionMetricsJson(const ScriptResult& result, const ClipLibrary& library,
                                        const ScriptOptions& options) {
  json clips = json::array();
  for (int c = 0; c < library.size(); ++c) {
    const Clip& clip = library.clip(c);
    clips.push_back({{"name", clip.name()},
                     {"length", clip.length()},
                     {"frames", clip.frameCount()},
                     {"fps", clip.fps()},
                     {"wrap", toString(clip.wrapMode())}});
  }
  const TransitionParameters& p = options.transition;
  json transitions = json::array();
  for (const ScriptTransition& t : result.transitions) {
    json entry = decisionJson(t.decision, library);
    entry["metrics"] = metricsJson(t.metrics);
    transitions.push_back(entry);
  }
  json document{{"format", "segue-transition-metrics"},
                {"version", 1},
                {"startClip", options.startClip},
                {"method", toString(options.method)},
                {"poseSpace", toString(options.animator.poseSpace)},
                {"sampleRate", result.sampleRate},
                {"frames", result.frameCount()},
                {"parameters",
                 {{"threshold", p.threshold},
                  {"minimumFadeLength", p.minimumFadeLength},
                  {"fixedFadeLength", p.fixedFadeLength},
                  {"fadeSourceOverRemainder", p.fadeSourceOverRemainder},
                  {"minimumBlendWeight", p.minimumBlendWeight},
                  {"maximumBlendWeight", p.maximumBlendWeight},
                  {"splineKnotSpacing", p.splineKnotSpacing},
                  {"inertializationHalfLife", p.inertializationHalfLife},
                  {"preWindow", options.artifacts.preWindow},
                  {"postMargin", options.artifacts.postMargin},
                  {"footHeightTolerance", options.artifacts.footHeightTolerance},
                  {"footSpeedTolerance", options.artifacts.footSpeedTolerance}}},
                {"clips", clips},
                {"transitions", transitions}};
  return document.dump(2) + "\n";
}

Status writeScriptOutputs(const ScriptResult& result, const ClipLibrary& library,
                          const ScriptOptions& options, const ScriptOutputs& outputs) {
  auto bvh = formatBvh(library.rig(), result.poses, result.sampleRate, outputs.bvhOptions);
  if (!bvh.isOk()) return bvh.status();
  std::vector<PendingFile> files;
  files.push_back({outputs.bvh, std::move(bvh).value()});
  if (!outputs.csv.empty()) files.push_back({outputs.csv, formatAnimationCsv(result, library)});
  if (!outputs.metrics.empty()) {
    files.push_back({outputs.metrics, formatTransitionMetricsJson(result, library, options)});
  }
  return writeFilesAtomically(files);
}

}  // namespace segue
