// segue synth: synthetic captures with ground truth. One capture from a motion name, or every
// capture of a recipe (skipped when the folder's stamp says it is current).

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "CliSupport.h"
#include "segue/capture/NativeFormat.h"
#include "segue/synth/SynthRecipe.h"
#include "segue/synth/SyntheticCapture.h"

namespace segue::cli {
namespace {

struct SynthOptions {
  std::string motion;
  std::string recipe;
  std::string out;
  std::string name;
  double duration = 20.0;
  std::uint64_t seed = 1;
  double severity = SensorErrorParameters{}.severity;
  int width = 640;
  int height = 480;
  bool noNoise = false;
  bool colour = false;
  double bodyHeight = BodyParameters{}.heightMetres;
  double girth = BodyParameters{}.girth;
  double personDistance = StageLayout{}.personDistanceMetres;
  double wallDistance = StageLayout{}.wallDistanceMetres;
  double cameraHeight = CameraRig{}.heightMetres;
  double cameraPitch = CameraRig{}.pitchDegrees;
  int compression = NativeWriteOptions{}.pngCompressionLevel;
  bool force = false;
  bool listMotions = false;
  bool quiet = false;
};

int listMotions() {
  std::printf("%-27s %-6s %-9s %s\n", "motion", "paper", "period_s", "description");
  for (const MotionInfo& info : motionCatalogue()) {
    std::printf("%-27s %-6s %-9.1f %s\n", info.name, info.paper, info.periodSeconds,
                info.description);
  }
  return kExitOk;
}

int runRecipe(const SynthOptions& options) {
  auto recipe = readSynthRecipe(options.recipe);
  if (!recipe) return reportFailure("synth", recipe.status());
  RecipeOptions recipeOptions;
  recipeOptions.force = options.force;
  recipeOptions.pngCompressionLevel = options.compression;
  auto outcome = generateRecipe(*recipe, options.out, recipeOptions, stderrProgress(options.quiet));
  if (!outcome) return reportFailure("synth", outcome.status());
  if (outcome->upToDate) {
    std::printf("%s is up to date (%zu captures)\n", options.out.c_str(), recipe->captures.size());
  } else {
    std::printf("wrote %zu captures to %s\n", outcome->written.size(), options.out.c_str());
  }
  return kExitOk;
}

int runSingle(const SynthOptions& options) {
  SynthSpec spec;
  spec.motion = options.motion;
  spec.name = options.name;
  spec.durationSeconds = options.duration;
  spec.seed = options.seed;
  spec.sensorErrors.severity = options.severity;
  spec.camera.intrinsics = kinectV1At(options.width, options.height);
  spec.camera.heightMetres = options.cameraHeight;
  spec.camera.pitchDegrees = options.cameraPitch;
  spec.depthNoise.enabled = !options.noNoise;
  spec.colour = options.colour;
  spec.body.heightMetres = options.bodyHeight;
  spec.body.girth = options.girth;
  spec.stage.personDistanceMetres = options.personDistance;
  spec.stage.wallDistanceMetres = options.wallDistance;
  if (Status valid = spec.validate(); !valid) {
    std::cerr << "segue synth: " << valid.describe() << "\n";
    return kExitUsageError;
  }
  if (!options.force && std::filesystem::exists(options.out)) {
    std::cerr << "segue synth: " << options.out << " already exists (use --force to replace it)\n";
    return kExitDataError;
  }
  auto made = makeSyntheticCapture(spec);
  if (!made) return reportFailure("synth", made.status());
  NativeWriteOptions write;
  write.pngCompressionLevel = options.compression;
  write.overwrite = options.force;
  const Status written =
      writeNativeCapture(made->capture, options.out, write, stderrProgress(options.quiet));
  if (!written) return reportFailure("synth", written);
  std::printf("wrote %s: %lld frames, %zu repetitions, %zu bad sensor runs\n", options.out.c_str(),
              static_cast<long long>(made->capture.frameCount()), made->capture.markers().size(),
              made->sensorErrorRuns.size());
  return kExitOk;
}

int runSynth(const SynthOptions& options) {
  if (options.listMotions) return listMotions();
  if (options.out.empty()) {
    std::cerr << "segue synth: --out is required\n";
    return kExitUsageError;
  }
  if (!options.recipe.empty()) return runRecipe(options);
  if (options.motion.empty()) {
    std::cerr << "segue synth: give --motion <name> or --recipe <file> (see --list-motions)\n";
    return kExitUsageError;
  }
  return runSingle(options);
}

Command makeSynthCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "synth",
      "Generate synthetic captures with ground truth: a person performing one of the papers' "
      "motions in front of a Kinect v1-like camera (depth, truth and sensor skeletons)");
  auto o = std::make_shared<SynthOptions>();
  auto* motion = app->add_option("--motion", o->motion, "Motion to perform (see --list-motions)");
  auto* recipe = app->add_option("--recipe", o->recipe,
                                 "Generate every capture a recipe lists into --out, unless the "
                                 "folder's stamp shows it is already current");
  motion->excludes(recipe);
  app->add_option("--out", o->out,
                  "Output: the capture folder (--motion) or the folder of captures (--recipe)");
  app->add_option("--name", o->name, "Capture name (default: the motion's name)");
  app->add_option("--duration", o->duration, "Length in seconds")->capture_default_str();
  app->add_option("--seed", o->seed, "Seed: the same seed gives the same capture")
      ->capture_default_str();
  app->add_option("--severity", o->severity,
                  "Sensor skeleton error severity (0 = the truth, 1 = a typical Kinect v1)")
      ->capture_default_str();
  app->add_option("--width", o->width, "Depth image width (the field of view is kept)")
      ->capture_default_str();
  app->add_option("--height", o->height, "Depth image height")->capture_default_str();
  app->add_flag("--no-noise", o->noNoise, "Exact depth: no sensor noise or missing readings");
  app->add_flag("--colour", o->colour,
                "Also a colour stream, registered to the depth (skin and clothes by body part)");
  app->add_option("--body-height", o->bodyHeight, "Person's height in metres")
      ->capture_default_str();
  app->add_option("--girth", o->girth, "Person's build (1 = average)")->capture_default_str();
  app->add_option("--person-distance", o->personDistance, "Camera to person, metres")
      ->capture_default_str();
  app->add_option("--wall-distance", o->wallDistance, "Camera to wall, metres")
      ->capture_default_str();
  app->add_option("--camera-height", o->cameraHeight, "Camera above the floor, metres")
      ->capture_default_str();
  app->add_option("--camera-pitch", o->cameraPitch, "Camera tilt down, degrees")
      ->capture_default_str();
  app->add_option("--compression", o->compression, "PNG compression level 0-9")
      ->check(CLI::Range(0, 9))
      ->capture_default_str();
  app->add_flag("--force", o->force, "Replace an existing capture / regenerate a current recipe");
  app->add_flag("--list-motions", o->listMotions, "List the motions and exit");
  app->add_flag("-q,--quiet", o->quiet, "No progress on stderr");
  app->footer(
      "Exit codes: 0 success, 1 unwritable output or bad recipe, 2 bad command line, "
      "130 interrupted (nothing half-written is left).");
  return {app, [o] { return runSynth(*o); }};
}

SEGUE_REGISTER_COMMAND(makeSynthCommand);

}  // namespace
}  // namespace segue::cli
