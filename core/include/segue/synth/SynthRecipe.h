#pragma once
// A recipe lists synthetic captures to generate (docs/synthetic-captures.md). Generating a
// recipe into a folder leaves a stamp there recording the recipe's content and the synth
// format version, so a second run with the same recipe does nothing: the sample sessions are
// generated at build time this way and cost nothing when current.
//
//   {
//     "format": "segue-synth-recipe", "version": 1,
//     "defaults": {"duration": 20, "severity": 1.0},
//     "captures": [{"name": "stretching_arms", "motion": "stretching_arms", "seed": 101}, ...]
//   }
//
// Keys of "defaults" and of each capture: name, motion, duration (s), seed, severity, noise
// (bool), colour (bool), width, height (pixels; the Kinect v1 field of view is kept),
// body_height (m), girth, camera_height (m), camera_pitch_deg, person_distance (m),
// person_lateral (m), person_yaw_deg, wall_distance (m), occluders (an array of
// {"shape": "box" | "cylinder", distance, lateral, bottom, height, and width, depth for a box or
// radius for a cylinder, metres on the floor from the camera}; none by default).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "segue/synth/SyntheticCapture.h"
#include "segue/util/Progress.h"
#include "segue/util/Status.h"

namespace segue {

inline constexpr int kSynthRecipeVersion = 1;
inline constexpr const char* kSynthStampFile = ".synth-stamp.json";

struct SynthRecipe {
  std::filesystem::path file;  // where it came from, for messages
  std::string content;         // the recipe's bytes: what the stamp fingerprints
  std::vector<SynthSpec> captures;
};

// Parses and validates every entry; errors name the file, line, entry and key.
Result<SynthRecipe> parseSynthRecipe(std::string_view text, const std::filesystem::path& file);
Result<SynthRecipe> readSynthRecipe(const std::filesystem::path& file);

// The Kinect v1 camera at another resolution: same field of view, square pixels.
Intrinsics kinectV1At(int width, int height);

// FNV-1a 64 of the bytes.
std::uint64_t recipeFingerprint(std::string_view content);

struct RecipeOptions {
  bool force = false;  // regenerate even when the stamp says up to date
  int pngCompressionLevel = 3;
  // Captures written at once (0: one per hardware thread). Each renders on one thread then,
  // which keeps every core busy through PNG encoding too.
  int parallelCaptures = 0;
};

struct RecipeOutcome {
  bool upToDate = false;             // nothing was done
  std::vector<std::string> written;  // capture names, in recipe order
};

// True when `folder` holds a stamp for this recipe's content and the current synth and native
// format versions, and every capture it lists is present.
bool recipeIsUpToDate(const SynthRecipe& recipe, const std::filesystem::path& folder);

// Writes every capture to folder/<name> (each atomically) and then the stamp. Captures an
// earlier stamp listed that the recipe no longer has are removed. Progress covers the whole
// recipe; cancellation stops between frames and leaves no half capture and no stamp.
Result<RecipeOutcome> generateRecipe(const SynthRecipe& recipe, const std::filesystem::path& folder,
                                     const RecipeOptions& options = {},
                                     const ProgressReporter& progress = {});

}  // namespace segue
