#pragma once
// A small session of synthetic captures written to disk, for tests that must not depend on
// the generated sample sessions: a few seconds of two of the motion-graph paper's motions, with
// ground truth.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "segue/capture/NativeFormat.h"
#include "segue/session/Session.h"
#include "segue/synth/SyntheticCapture.h"

namespace segue::test {

struct SyntheticClip {
  std::string motion;
  double seconds = 3.0;
  std::uint64_t seed = 1;
  int width = 160;      // depth image size (4:3); small keeps rendering fast in debug builds
  bool colour = false;  // also a colour stream registered to the depth
  double fps = 30.0;    // the camera's frame rate
};

// Writes each clip as a native capture folder beside `folder`/session.segue.json, and the
// recipe that made them (recipe.json, what truth measures read: the default body), and returns
// the session file, or the Status that stopped it.
inline Result<std::filesystem::path> writeSyntheticSession(
    const std::filesystem::path& folder, const std::vector<SyntheticClip>& clips) {
  Session session("synthetic");
  std::string recipe = R"({"format": "segue-synth-recipe", "version": 1, "captures": [)";
  for (const SyntheticClip& clip : clips) {
    SynthSpec spec;
    spec.motion = clip.motion;
    spec.durationSeconds = clip.seconds;
    spec.seed = clip.seed;
    spec.colour = clip.colour;
    spec.camera.fps = clip.fps;
    const double scale = clip.width / 640.0;
    spec.camera.intrinsics = Intrinsics{.width = clip.width,
                                        .height = clip.width * 3 / 4,
                                        .fx = 525.0 * scale,
                                        .fy = 525.0 * scale,
                                        .cx = (clip.width - 1) / 2.0,
                                        .cy = (clip.width * 3 / 4 - 1) / 2.0};
    Result<SyntheticCapture> made = makeSyntheticCapture(spec);
    if (!made) return made.status();
    const std::filesystem::path captureFolder = folder / spec.captureName();
    NativeWriteOptions options;
    options.pngCompressionLevel = 1;
    SEGUE_RETURN_IF_ERROR(writeNativeCapture(made->capture, captureFolder, options));
    auto capture = std::make_shared<Capture>(std::move(made->capture));
    SEGUE_RETURN_IF_ERROR(session.addCapture(std::move(capture), captureFolder));
    recipe += (&clip == &clips.front() ? "\n  " : ",\n  ");
    recipe += R"({"motion": ")" + clip.motion + R"(", "duration": )" +
              std::to_string(clip.seconds) + R"(, "seed": )" + std::to_string(clip.seed) + "}";
  }
  std::ofstream(folder / "recipe.json") << recipe << "\n]}\n";
  const std::filesystem::path file = folder / "session.segue.json";
  SEGUE_RETURN_IF_ERROR(writeSession(session, file));
  return file;
}

// The same session kept in the build tree between test runs (synthesising frames is the slow
// part of a GUI test). `name` plus the synth format version name the folder; it is written to a
// temporary folder and renamed, so parallel tests never see half a session.
inline Result<std::filesystem::path> cachedSyntheticSession(
    const std::string& name, const std::vector<SyntheticClip>& clips) {
  const std::filesystem::path root = std::filesystem::path(SEGUE_BINARY_DIR) / "test-sessions";
  const std::filesystem::path folder =
      root / (name + "-synth" + std::to_string(kSynthFormatVersion) + "-recipe");
  const std::filesystem::path file = folder / "session.segue.json";
  if (std::filesystem::exists(folder / "complete")) return file;
  const std::filesystem::path partial = root / (name + ".partial-" + std::to_string(::getpid()));
  std::error_code error;
  std::filesystem::remove_all(partial, error);
  std::filesystem::create_directories(partial, error);
  Result<std::filesystem::path> written = writeSyntheticSession(partial, clips);
  if (!written) return written.status();
  std::ofstream(partial / "complete") << "written by the GUI tests\n";
  std::filesystem::rename(partial, folder, error);
  if (error) std::filesystem::remove_all(partial, error);  // another test got there first
  if (!std::filesystem::exists(folder / "complete")) {
    return Status(StatusCode::IoError, "cannot keep the test session", {.file = folder.string()});
  }
  return file;
}

}  // namespace segue::test
