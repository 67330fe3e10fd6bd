#include "segue/synth/SynthRecipe.h"

#include <omp.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include "segue/capture/NativeFormat.h"
#include "segue/util/AtomicFile.h"
#include "segue/util/JsonErrors.h"

namespace segue {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

Status malformed(const fs::path& file, const std::string& field, const std::string& message,
                 std::int64_t line = -1) {
  return Status(StatusCode::Malformed, message,
                Location{.file = file.string(), .line = line, .field = field});
}

// 1-based line of a byte offset, for parse errors.
std::int64_t lineOf(std::string_view text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n');
}

bool validName(const std::string& name) {
  return !name.empty() && name.size() <= 100 && name.front() != '.' &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '_' || c == '-' || c == '.';
         });
}

// One entry of "occluders": {"shape": "box" | "cylinder", "distance", "lateral", "bottom",
// "height", and "width", "depth" (boxes) or "radius" (cylinders), metres}.
Status parseOccluder(const Json& value, const fs::path& file, const std::string& where,
                     Occluder& occluder) {
  if (!value.is_object()) return malformed(file, where, "expected an object");
  if (!value.contains("shape") || !value["shape"].is_string()) {
    return malformed(file, where + ".shape", "expected \"box\" or \"cylinder\"");
  }
  const std::string shape = value["shape"].get<std::string>();
  if (shape != "box" && shape != "cylinder") {
    return malformed(file, where + ".shape",
                     "unknown shape '" + shape + "'; expected \"box\" or \"cylinder\"");
  }
  occluder.shape = shape == "box" ? Occluder::Shape::Box : Occluder::Shape::Cylinder;
  const bool box = occluder.shape == Occluder::Shape::Box;
  struct NumberKey {
    const char* name;
    double* target;
    bool applies;
  };
  const NumberKey numbers[] = {
      {"distance", &occluder.distanceMetres, true}, {"lateral", &occluder.lateralMetres, true},
      {"bottom", &occluder.bottomMetres, true},     {"height", &occluder.heightMetres, true},
      {"width", &occluder.widthMetres, box},        {"depth", &occluder.depthMetres, box},
      {"radius", &occluder.radiusMetres, !box},
  };
  for (const auto& [key, entry] : value.items()) {
    if (key == "shape") continue;
    const std::string field = where + "." + key;
    const NumberKey* match = nullptr;
    for (const NumberKey& n : numbers) {
      if (key == n.name) match = &n;
    }
    if (match == nullptr) return malformed(file, field, "unknown key '" + key + "'");
    if (!match->applies) {
      return malformed(file, field, "'" + key + "' does not apply to a " + shape);
    }
    if (!entry.is_number() || !std::isfinite(entry.get<double>())) {
      return malformed(file, field, "expected a number (metres)");
    }
    *match->target = entry.get<double>();
  }
  return Status::ok();
}

// Applies one recipe key to a spec. `where` names the entry for messages ("captures[2]").
Status applyKey(SynthSpec& spec, const std::string& key, const Json& value, const fs::path& file,
                const std::string& where) {
  const std::string field = where + "." + key;
  auto number = [&](double& target) -> Status {
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      return malformed(file, field, "expected a number");
    }
    target = value.get<double>();
    return Status::ok();
  };
  if (key == "name" || key == "motion") {
    if (!value.is_string()) return malformed(file, field, "expected a string");
    (key == "name" ? spec.name : spec.motion) = value.get<std::string>();
    return Status::ok();
  }
  if (key == "seed") {
    if (!value.is_number_unsigned() &&
        !(value.is_number_integer() && value.get<std::int64_t>() >= 0)) {
      return malformed(file, field, "expected a non-negative integer");
    }
    spec.seed = value.get<std::uint64_t>();
    return Status::ok();
  }
  if (key == "noise") {
    if (!value.is_boolean()) return malformed(file, field, "expected true or false");
    spec.depthNoise.enabled = value.get<bool>();
    return Status::ok();
  }
  if (key == "colour") {
    if (!value.is_boolean()) return malformed(file, field, "expected true or false");
    spec.colour = value.get<bool>();
    return Status::ok();
  }
  if (key == "occluders") {
    if (!value.is_array()) return malformed(file, field, "expected an array of occluders");
    std::vector<Occluder> occluders(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) {
      SEGUE_RETURN_IF_ERROR(
          parseOccluder(value[i], file, field + "[" + std::to_string(i) + "]", occluders[i]));
    }
    spec.occluders = std::move(occluders);
    return Status::ok();
  }
  if (key == "width" || key == "height") {
    if (!value.is_number_integer()) return malformed(file, field, "expected an integer");
    const auto pixels = value.get<std::int64_t>();
    if (pixels < 16 || pixels > 4096) return malformed(file, field, "expected 16..4096 pixels");
    const Intrinsics& k = spec.camera.intrinsics;
    spec.camera.intrinsics = key == "width" ? kinectV1At(static_cast<int>(pixels), k.height)
                                            : kinectV1At(k.width, static_cast<int>(pixels));
    return Status::ok();
  }
  struct NumberKey {
    const char* name;
    double* target;
  };
  const NumberKey numbers[] = {
      {"duration", &spec.durationSeconds},
      {"severity", &spec.sensorErrors.severity},
      {"body_height", &spec.body.heightMetres},
      {"girth", &spec.body.girth},
      {"camera_height", &spec.camera.heightMetres},
      {"camera_pitch_deg", &spec.camera.pitchDegrees},
      {"person_distance", &spec.stage.personDistanceMetres},
      {"person_lateral", &spec.stage.personLateralMetres},
      {"person_yaw_deg", &spec.stage.personYawDegrees},
      {"wall_distance", &spec.stage.wallDistanceMetres},
  };
  for (const NumberKey& n : numbers) {
    if (key == n.name) return number(*n.target);
  }
  return malformed(file, field, "unknown key '" + key + "'");
}

Status applyObject(SynthSpec& spec, const Json& object, const fs::path& file,
                   const std::string& where) {
  if (!object.is_object()) return malformed(file, where, "expected an object");
  for (const auto& [key, value] : object.items()) {
    SEGUE_RETURN_IF_ERROR(applyKey(spec, key, value, file, where));
  }
  return Status::ok();
}

std::string hex(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

Json stampFor(const SynthRecipe& recipe) {
  Json stamp;
  stamp["format"] = "segue-synth-stamp";
  stamp["synth_format_version"] = kSynthFormatVersion;
  stamp["native_format_version"] = kNativeFormatVersion;
  stamp["recipe_fnv1a64"] = hex(recipeFingerprint(recipe.content));
  Json names = Json::array();
  for (const SynthSpec& spec : recipe.captures)
    names.push_back(spec.captureName());
  stamp["captures"] = names;
  return stamp;
}

// The stamp in `folder`, or null when absent or unreadable.
Json readStamp(const fs::path& folder) {
  std::ifstream in(folder / kSynthStampFile, std::ios::binary);
  if (!in) return nullptr;
  std::stringstream buffer;
  buffer << in.rdbuf();
  Json stamp = Json::parse(buffer.str(), nullptr, false);
  return stamp.is_discarded() || !stamp.is_object() ? Json(nullptr) : stamp;
}

Status writeStamp(const fs::path& folder, const Json& stamp) {
  return writeFileAtomically(folder / kSynthStampFile, stamp.dump(2) + "\n");
}

}  // namespace

Intrinsics kinectV1At(int width, int height) {
  Intrinsics k = Intrinsics::kinectV1();
  const double scale = static_cast<double>(width) / 640.0;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 525.0 * scale;
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

std::uint64_t recipeFingerprint(std::string_view content) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (char c : content) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

Result<SynthRecipe> parseSynthRecipe(std::string_view text, const fs::path& file) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& error) {
    return malformed(file, "", std::string("not valid JSON: ") + error.what(),
                     lineOf(text, error.byte));
  } catch (const Json::out_of_range& error) {
    const JsonNumberRangeError range = describeJsonNumberRange(text, error.what());
    return malformed(file, "", "not valid JSON: " + range.reason, range.line);
  }
  if (!root.is_object()) return malformed(file, "", "expected a JSON object");
  if (root.value("format", "") != "segue-synth-recipe") {
    return malformed(file, "format", "expected \"format\": \"segue-synth-recipe\"");
  }
  if (!root.contains("version") || !root["version"].is_number_integer()) {
    return malformed(file, "version", "expected an integer version");
  }
  if (root["version"].get<std::int64_t>() != kSynthRecipeVersion) {
    return Status(StatusCode::Unsupported,
                  "recipe version " + root["version"].dump() + " is not supported; expected " +
                      std::to_string(kSynthRecipeVersion),
                  Location{.file = file.string(), .field = "version"});
  }
  for (const auto& [key, value] : root.items()) {
    if (key != "format" && key != "version" && key != "defaults" && key != "captures" &&
        key != "description") {
      return malformed(file, key, "unknown key '" + key + "'");
    }
  }
  SynthSpec defaults;
  if (root.contains("defaults"))
    SEGUE_RETURN_IF_ERROR(applyObject(defaults, root["defaults"], file, "defaults"));
  if (!root.contains("captures") || !root["captures"].is_array() || root["captures"].empty()) {
    return malformed(file, "captures", "expected a non-empty array of captures");
  }

  SynthRecipe recipe;
  recipe.file = file;
  recipe.content = std::string(text);
  std::set<std::string> names;
  const Json& captures = root["captures"];
  for (std::size_t i = 0; i < captures.size(); ++i) {
    const std::string where = "captures[" + std::to_string(i) + "]";
    SynthSpec spec = defaults;
    spec.name.clear();
    SEGUE_RETURN_IF_ERROR(applyObject(spec, captures[i], file, where));
    if (!validName(spec.captureName())) {
      return malformed(file, where + ".name",
                       "capture names are folder names: letters, digits, '_', '-', '.'");
    }
    if (!names.insert(spec.captureName()).second) {
      return malformed(file, where + ".name", "capture '" + spec.captureName() + "' appears twice");
    }
    Status valid = spec.validate();
    if (!valid) {
      return Status(
          valid.code(), valid.message(),
          Location{
              .file = file.string(),
              .field = where + (valid.where().field.empty() ? "" : "." + valid.where().field)});
    }
    recipe.captures.push_back(std::move(spec));
  }
  return recipe;
}

Result<SynthRecipe> readSynthRecipe(const fs::path& file) {
  std::error_code error;
  const auto size = fs::file_size(file, error);
  if (error) {
    return Status(StatusCode::NotFound, "cannot read the recipe: " + error.message(),
                  Location{.file = file.string()});
  }
  if (size > (16U << 20U))
    return malformed(file, "", "a recipe is a small JSON file; this is over 16 MiB");
  std::ifstream in(file, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in)
    return Status(StatusCode::IoError, "cannot read the recipe", Location{.file = file.string()});
  return parseSynthRecipe(text, file);
}

bool recipeIsUpToDate(const SynthRecipe& recipe, const fs::path& folder) {
  const Json stamp = readStamp(folder);
  if (stamp.is_null() || stamp != stampFor(recipe)) return false;
  for (const SynthSpec& spec : recipe.captures) {
    if (!isNativeCapture(folder / spec.captureName())) return false;
  }
  return true;
}

Result<RecipeOutcome> generateRecipe(const SynthRecipe& recipe, const fs::path& folder,
                                     const RecipeOptions& options,
                                     const ProgressReporter& progress) {
  RecipeOutcome outcome;
  if (!options.force && recipeIsUpToDate(recipe, folder)) {
    outcome.upToDate = true;
    progress.report(1.0, "up to date");
    return outcome;
  }
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) {
    return Status(StatusCode::IoError, "cannot create the output folder: " + error.message(),
                  Location{.file = folder.string()});
  }
  // The stamp goes first so an interrupted run is never mistaken for a finished one.
  const Json previous = readStamp(folder);
  fs::remove(folder / kSynthStampFile, error);

  // Captures are written side by side; each one's progress is a share of the whole. A failure
  // or the caller's cancellation stops the others at their next frame.
  const std::size_t count = recipe.captures.size();
  std::vector<double> fractions(count, 0.0);
  std::vector<Status> results(count);
  std::mutex mutex;
  const CancellationToken stop;
  const int threads =
      std::clamp(options.parallelCaptures > 0 ? options.parallelCaptures : omp_get_max_threads(), 1,
                 static_cast<int>(count));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::size_t i = 0; i < count; ++i) {
    const SynthSpec& spec = recipe.captures[i];
    const std::string name = spec.captureName();
    ProgressReporter part(
        [&, i](double fraction, std::string_view message) {
          if (progress.cancelled()) stop.cancel();
          std::lock_guard lock(mutex);
          fractions[i] = fraction;
          double done = 0.0;
          for (double f : fractions)
            done += f;
          // 100% is kept for the end, so a log shows "done" once.
          progress.report(std::min(0.99, done / static_cast<double>(count)),
                          name + ": " + std::string(message));
        },
        stop);
    Status status;
    if (progress.cancelled() || stop.isCancelled()) {
      status = Status(StatusCode::Cancelled, "recipe generation cancelled");
    } else if (auto made = makeSyntheticCapture(spec); !made) {
      status = made.status();
      status.within(Location{.file = recipe.file.string(), .field = name});
    } else {
      NativeWriteOptions write;
      write.pngCompressionLevel = options.pngCompressionLevel;
      write.overwrite = true;
      status = writeNativeCapture(made->capture, folder / name, write, part);
    }
    if (!status) stop.cancel();
    results[i] = std::move(status);
  }
  // Report the first real failure; "cancelled" only when nothing else went wrong.
  const Status* cancelled = nullptr;
  for (const Status& status : results) {
    if (status.isOk()) continue;
    if (status.code() != StatusCode::Cancelled) return status;
    if (cancelled == nullptr) cancelled = &status;
  }
  if (cancelled != nullptr) return *cancelled;
  for (const SynthSpec& spec : recipe.captures)
    outcome.written.push_back(spec.captureName());

  // Captures this folder held for an earlier version of the recipe.
  if (previous.is_object() && previous.contains("captures") && previous["captures"].is_array()) {
    for (const Json& old : previous["captures"]) {
      if (!old.is_string()) continue;
      const std::string name = old.get<std::string>();
      const bool kept = std::any_of(recipe.captures.begin(), recipe.captures.end(),
                                    [&](const SynthSpec& s) { return s.captureName() == name; });
      if (!kept && validName(name) && isNativeCapture(folder / name))
        fs::remove_all(folder / name, error);
    }
  }
  SEGUE_RETURN_IF_ERROR(writeStamp(folder, stampFor(recipe)));
  progress.report(1.0, "recipe written");
  return outcome;
}

}  // namespace segue
