// segue transition <captures|session> --script events.json --start <clip> --out anim.bvh:
// plays a trigger script (the user motions a sensor recognised, as timed clip names) from a
// start clip with one transition method and writes the animation (BVH, optional CSV) and the
// metrics of every transition (JSON). Deterministic: the same inputs give identical files.

#include <iostream>

#include "AnimationInputs.h"
#include "CliSupport.h"
#include "segue/animation/Bvh.h"
#include "segue/animation/TransitionScript.h"

namespace segue::cli {
namespace {

constexpr const char* kCommand = "transition";

struct TransitionCommandOptions {
  ClipInputOptions clips;
  std::string script;
  std::string start;
  std::string method = "policy";
  std::string poseSpace = "rotations";
  std::string rotationBlend = "nlerp";
  TransitionParameters transition;
  bool unitySourceEnd = false;
  double fps = 0.0;
  double duration = 0.0;
  std::string out;
  std::string csv;
  std::string metrics;
  double bvhUnits = 1.0;
  std::string rotationOrder = "ZXY";
  bool quiet = false;
};

int runTransition(const TransitionCommandOptions& o, const CLI::App& app) {
  const ProgressReporter progress = stderrProgress(o.quiet);
  ScriptOptions options;
  options.startClip = o.start;
  options.method = *transitionMethodFromString(o.method);
  options.transition = o.transition;
  options.transition.fadeSourceOverRemainder = !o.unitySourceEnd;
  options.animator.poseSpace =
      o.poseSpace == "positions" ? PoseSpace::Positions : PoseSpace::LocalRotations;
  options.animator.rotationBlend =
      o.rotationBlend == "slerp" ? RotationBlend::Slerp : RotationBlend::Nlerp;
  options.sampleRate = o.fps;
  options.duration = o.duration;
  if (Status valid = options.validate(); !valid.isOk()) return reportFailure(kCommand, valid);
  const BvhWriteOptions bvhOptions{.rotationOrder = *eulerOrderFromString(o.rotationOrder),
                                   .unitsPerMetre = o.bvhUnits};
  if (Status valid = bvhOptions.validate(); !valid.isOk()) return reportFailure(kCommand, valid);

  auto events = readTriggerScript(o.script);
  if (!events) return reportFailure(kCommand, events.status());
  std::vector<std::string> notes;
  std::optional<ParameterSet> sessionParameters;
  auto library = buildClipLibrary(o.clips, progress, notes, &sessionParameters);
  if (!library) return reportFailure(kCommand, library.status());
  applySessionPolicy(sessionParameters, app, options.transition);
  if (Status valid = options.validate(); !valid.isOk()) return reportFailure(kCommand, valid);
  for (const std::string& note : notes)
    std::cerr << "segue " << kCommand << ": " << note << "\n";
  if (Status valid = validateTriggerEvents(*events, **library, o.script); !valid.isOk()) {
    return reportFailure(kCommand, valid);
  }
  auto similarity = ClipSimilarity::compute(**library);
  if (!similarity) return reportFailure(kCommand, similarity.status());
  auto result = runTriggerScript(
      *library, std::make_shared<const ClipSimilarity>(std::move(similarity).value()), *events,
      options);
  if (!result) return reportFailure(kCommand, result.status());

  // Every file or none.
  const ScriptOutputs outputs{
      .bvh = o.out, .csv = o.csv, .metrics = o.metrics, .bvhOptions = bvhOptions};
  if (Status written = writeScriptOutputs(*result, **library, options, outputs); !written.isOk()) {
    return reportFailure(kCommand, written);
  }
  if (!o.quiet) {
    std::cout << "played " << events->size() << " trigger(s) from '" << o.start << "' with "
              << toString(options.method) << ": " << result->frameCount() << " frames at "
              << result->sampleRate << " fps\n";
    for (const ScriptTransition& t : result->transitions) {
      const TransitionDecision& d = t.decision;
      std::cout << "  t=" << d.time << " s  "
                << (d.sourceClip >= 0 ? (*library)->clip(d.sourceClip).name() : std::string("-"))
                << " -> " << (*library)->clip(d.targetClip).name() << "  s=" << d.normalizedTime
                << "  " << toString(d.applied) << "  fade " << d.fadeLength << " s  bounce "
                << t.metrics.bounce << " m/s\n";
    }
  }
  return kExitOk;
}

Command makeTransitionCommand(CLI::App& parent) {
  auto options = std::make_shared<TransitionCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      kCommand, "Play a trigger script with a transition method; write BVH, CSV and metrics");
  addClipInputOptions(*app, options->clips);
  app->add_option("--script", options->script, "JSON list of {\"time\": s, \"clip\": name} events")
      ->required();
  app->add_option("--start", options->start, "Clip playing from t = 0")->required();
  app->add_option("--method", options->method,
                  "policy, crossfade, blend, spline, inertialization, immediate")
      ->check(CLI::IsMember(
          {"policy", "crossfade", "blend", "spline", "inertialization", "immediate"}));
  addTransitionOptions(*app, options->transition, options->unitySourceEnd);
  app->add_option("--pose-space", options->poseSpace,
                  "rotations: blend local rotations on the rig; positions: blend joint positions")
      ->check(CLI::IsMember({"rotations", "positions"}));
  app->add_option("--rotation-blend", options->rotationBlend, "nlerp or slerp")
      ->check(CLI::IsMember({"nlerp", "slerp"}));
  app->add_option("--fps", options->fps, "Output frame rate; default: the start clip's");
  app->add_option("--duration", options->duration,
                  "Output length in s; default: until the last clip has played through");
  app->add_option("--out", options->out, "BVH file to write")->required();
  app->add_option("--csv", options->csv, "CSV of joint positions and clip weights per frame");
  app->add_option("--metrics", options->metrics, "JSON of every transition's decision and metrics");
  app->add_option("--bvh-units", options->bvhUnits,
                  "BVH length units per metre (100: centimetres)");
  app->add_option("--rotation-order", options->rotationOrder, "BVH rotation channel order")
      ->check(CLI::IsMember({"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}));
  app->add_flag("-q,--quiet", options->quiet, "No progress or summary");
  app->footer(kSessionParametersFooter);
  return {app, [options, app] { return runTransition(*options, *app); }};
}

}  // namespace

SEGUE_REGISTER_COMMAND(makeTransitionCommand);

}  // namespace segue::cli
