#include "WalkAnimation.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "CliSupport.h"
#include "PersonClouds.h"
#include "SegmentationFlags.h"
#include "segue/analysis/TemporalSmoothing.h"
#include "segue/cloud/PointCloudFile.h"
#include "segue/render/AnimationExport.h"
#include "segue/render/CharacterScene.h"
#include "segue/render/ScenePolyData.h"
#include "segue/render/WalkAnimationExport.h"
#include "segue/skinning/WalkCloudMetrics.h"
#include "segue/synth/SynthRecipe.h"
#include "segue/util/AtomicFile.h"

namespace segue::cli {
namespace {

using Json = nlohmann::ordered_json;

// The recipe that made a session's synthetic captures: --truth-recipe, else recipe.json beside
// the first input (a session folder or file).
std::optional<SynthRecipe> findRecipe(const WalkAnimationOptions& options,
                                      const std::vector<std::string>& inputs) {
  std::filesystem::path file = options.recipe;
  if (file.empty() && !inputs.empty()) file = render::recipeBeside(inputs.front());
  if (file.empty()) return std::nullopt;
  auto recipe = readSynthRecipe(file);
  if (!recipe) {
    std::cerr << "segue: --truth-recipe: " << recipe.status().describe() << "\n";
    return std::nullopt;
  }
  return std::move(*recipe);
}

}  // namespace

void addWalkAnimationFlags(CLI::App* app, WalkAnimationOptions& options, bool withFolder) {
  if (withFolder) {
    app->add_option("--animate", options.folder,
                    "Play the person's clouds along the walk into this folder: a PLY per frame "
                    "and report.json");
  }
  app->add_flag("!--no-pose", options.pose,
                "Naive cut: show every frame's captured cloud, no posing at seams");
  app->add_option("--blend", options.blend,
                  "How the two sides of a seam mix once posed: none (each frame its own side), "
                  "dissolve or morph")
      ->capture_default_str();
  app->add_option("--skinning", options.skinning, "dqs (dual quaternion) or linear")
      ->capture_default_str();
  app->add_flag("--stretch-bones", options.stretchBones,
                "Stretch limb bones to the smoothed skeleton's lengths when posing (measured: "
                "no better than rigid bones, docs/cloud-animation.md)");
  app->add_option("--pose-smoothing", options.poseSmoothingFrames,
                  "Sigma, frames, of the Gaussian that smooths the skeletons posing reads (0: "
                  "the skeletons as they are)")
      ->capture_default_str();
  app->add_option("--video", options.video,
                  "Also a video of the clouds, in the camera's colours where a capture's colour "
                  "is registered (else by depth), from a camera orbiting the person: .mp4 "
                  "(H.264) or .ogv (Theora) (needs a display; Xvfb will do)");
  app->add_flag("--video-by-depth", options.videoByDepth,
                "Colour the video and PNGs by depth even where the camera's colours exist");
  app->add_option("--png", options.pngFolder,
                  "Also a PNG per frame (frame_NNNNN.png) into this folder, from the video's "
                  "camera (needs a display)");
  app->add_option("--orbit", options.orbitDegrees,
                  "Degrees the video's camera turns about the person over the walk")
      ->capture_default_str();
  app->add_option("--truth-recipe", options.recipe,
                  "Synthetic recipe of the captures, for truth errors [default: recipe.json "
                  "beside the session]");
  app->add_flag("--no-cache", options.noCache,
                "Neither read nor write the person-cloud and binding caches");
  addSegmentationFlags(app, options.segmentation);
}

Status validate(const WalkAnimationOptions& options) {
  if (!seamBlendFromString(options.blend)) {
    return Status(StatusCode::InvalidArgument,
                  "--blend must be none, dissolve or morph, got '" + options.blend + "'");
  }
  if (!skinningMethodFromString(options.skinning)) {
    return Status(StatusCode::InvalidArgument,
                  "--skinning must be dqs or linear, got '" + options.skinning + "'");
  }
  if (const std::string extension = std::filesystem::path(options.video).extension().string();
      !options.video.empty() && extension != ".mp4" && extension != ".ogv") {
    return Status(StatusCode::InvalidArgument,
                  "--video writes H.264 (.mp4) or Theora (.ogv): the file must end in one of "
                  "them, got '" +
                      options.video + "'");
  }
  if (!(std::isfinite(options.orbitDegrees) && std::abs(options.orbitDegrees) <= 3600.0)) {
    return Status(StatusCode::InvalidArgument, "--orbit must be within +-3600 degrees");
  }
  if (!(options.poseSmoothingFrames >= 0.0 && options.poseSmoothingFrames <= 100.0)) {
    return Status(StatusCode::InvalidArgument, "--pose-smoothing must be 0 to 100 frames");
  }
  return options.segmentation.validate();
}

int runWalkAnimation(const WalkAnimationOptions& options, const std::vector<std::string>& inputs,
                     const GraphWalk& walk, const MotionGraph& graph, const StitchOptions& stitch,
                     const std::vector<WalkAnimationClip>& clips) {
  constexpr const char* kCommand = "animate";
  const ProgressReporter progress = stderrProgress(options.quiet);
  // Clouds and bindings of the clips the walk visits.
  std::vector<std::unique_ptr<PersonCloudSequence>> clouds(clips.size());
  std::vector<std::unique_ptr<CloudBinding>> bindings(clips.size());
  // The skeletons posing reads: the graph's tracks smoothed over time.
  std::vector<std::unique_ptr<SkeletonTrack>> poseTracks(clips.size());
  std::vector<WalkCloudClip> cloudClips(clips.size());
  std::vector<char> visited(clips.size(), 0);
  for (const WalkSegment& s : walk.segments)
    visited[static_cast<std::size_t>(s.clip)] = 1;
  Json bindingReport = Json::array();
  for (std::size_t c = 0; c < clips.size(); ++c) {
    cloudClips[c].name = clips[c].name;
    if (!visited[c]) continue;
    const WalkAnimationClip& clip = clips[c];
    const Capture& capture = *clip.entry.capture;
    if (!capture.hasDepth()) {
      return reportFailure(kCommand, Status(StatusCode::InvalidArgument,
                                            "capture '" + clip.name +
                                                "' has no depth frames: there is no cloud to "
                                                "animate"));
    }
    // Seeded by the sensor's skeleton where there is one: the cache reestimate uses.
    const SkeletonTrack* seeds = capture.track(TrackRole::Sensor);
    if (seeds == nullptr) seeds = clip.track;
    auto sequence = loadPersonCloudSequence(clip.entry, *seeds, options.segmentation,
                                            !options.noCache, options.quiet, progress);
    if (!sequence) return reportFailure(kCommand, sequence.status());
    clouds[c] = std::make_unique<PersonCloudSequence>(std::move(*sequence));
    auto smoothed = smoothTrackOverTime(*clip.track, options.poseSmoothingFrames);
    if (!smoothed) return reportFailure(kCommand, smoothed.status());
    poseTracks[c] = std::make_unique<SkeletonTrack>(std::move(*smoothed));
    const SkeletonTrack& poseTrack = *poseTracks[c];
    const CloudBindingOptions bindingOptions;
    const std::filesystem::path cacheFile =
        options.noCache || clip.entry.folder.empty()
            ? std::filesystem::path()
            : cloudBindingCachePath(clip.entry.folder,
                                    cloudBindingKey(*clouds[c], poseTrack, bindingOptions));
    bool fromCache = false;
    auto bound = loadOrBindCloudSequence(*clouds[c], poseTrack, bindingOptions, cacheFile, progress,
                                         &fromCache);
    if (!bound) {
      Status status = bound.status();
      return reportFailure(kCommand, status.within(Location{.file = clip.name}));
    }
    bindings[c] = std::make_unique<CloudBinding>(std::move(*bound));
    cloudClips[c] = {clip.name, clouds[c].get(), bindings[c].get(), &poseTrack};
    const std::int64_t frames = bindings[c]->frameCount();
    if (!options.quiet) {
      std::fprintf(stderr, "%s: %lld of %lld frames bound to '%s'%s, %lld points dropped\n",
                   clip.name.c_str(), static_cast<long long>(bindings[c]->boundFrames()),
                   static_cast<long long>(frames), clip.track->name().c_str(),
                   fromCache ? " (cached)" : "",
                   static_cast<long long>(bindings[c]->droppedPoints()));
    }
    bindingReport.push_back({{"clip", clip.name},
                             {"track", clip.track->name()},
                             {"pose_smoothing_frames", options.poseSmoothingFrames},
                             {"frames", frames},
                             {"bound_frames", bindings[c]->boundFrames()},
                             {"points", clouds[c]->pointCount()},
                             {"dropped_points", bindings[c]->droppedPoints()}});
  }
  // The walk posing aims at: the same walk stitched from the smoothed skeletons.
  std::vector<const SkeletonTrack*> poseTrackPointers(clips.size(), nullptr);
  for (std::size_t c = 0; c < clips.size(); ++c)
    poseTrackPointers[c] = poseTracks[c] ? poseTracks[c].get() : clips[c].track;
  auto poseWalk = stitchGraphWalk(walk, graph, poseTrackPointers, stitch);
  if (!poseWalk) return reportFailure(kCommand, poseWalk.status());
  WalkCloudOptions animation;
  animation.warp = options.pose;
  animation.blend = *seamBlendFromString(options.blend);
  animation.skinning = *skinningMethodFromString(options.skinning);
  animation.stretchBones = options.stretchBones;
  auto created = WalkCloudAnimation::create(walk, *poseWalk, cloudClips, animation);
  if (!created) return reportFailure(kCommand, created.status());
  const auto animated = std::make_shared<const WalkCloudAnimation>(std::move(*created));
  auto naive = WalkCloudAnimation::create(walk, *poseWalk, cloudClips, {.warp = false});
  if (!naive) return reportFailure(kCommand, naive.status());

  std::vector<render::WalkExportClip> exportClips(clips.size());
  for (std::size_t c = 0; c < clips.size(); ++c)
    exportClips[c] = {clips[c].name, clips[c].entry.capture.get(), clouds[c].get()};
  // The truth, for synthetic captures.
  render::WalkTruth truth{.source = {}, .note = "no synthetic recipe found"};
  if (auto recipe = findRecipe(options, inputs)) {
    truth = render::walkTruth(*recipe, exportClips, walk, graph, stitch,
                              options.segmentation.voxelLeafMetres, animated);
  }
  render::WalkPointColours colours(exportClips);
  render::WalkExportSettings settings;
  settings.folder = options.folder;
  settings.report = std::filesystem::path(options.folder) / "report.json";
  settings.about = {{"format", "segue-walk-animation"},
                    {"version", 1},
                    {"walk", walk.describe(graph)},
                    {"pose", options.pose},
                    {"blend", options.blend},
                    {"skinning", options.skinning},
                    {"stretch_bones", options.stretchBones},
                    {"pose_smoothing_frames", options.poseSmoothingFrames},
                    {"bindings", bindingReport}};
  const bool drawn = !options.video.empty() || !options.pngFolder.empty();
  auto exported = render::exportWalkAnimation(walk, *animated, *naive, colours, truth, settings,
                                              progress.stage(0.0, drawn ? 0.8 : 1.0));
  if (!exported) return reportFailure(kCommand, exported.status());
  const std::int64_t frames = animated->frameCount();
  std::error_code error;
  if (!options.video.empty() || !options.pngFolder.empty()) {
    auto frameSource = render::walkCloudRenderer(
        animated, options.orbitDegrees,
        options.videoByDepth ? nullptr : std::make_shared<render::WalkPointColours>(exportClips));
    if (!frameSource) return reportFailure(kCommand, frameSource.status());
    const double fps = graph.clips()[static_cast<std::size_t>(walk.segments.front().clip)].fps;
    std::unique_ptr<render::AnimationVideoWriter> video;
    if (!options.video.empty()) {
      auto opened = render::AnimationVideoWriter::open(**frameSource, options.video, fps);
      if (!opened) return reportFailure(kCommand, opened.status());
      video = std::move(*opened);
    }
    if (!options.pngFolder.empty()) {
      std::filesystem::create_directories(options.pngFolder, error);
      if (error) {
        return reportFailure(
            kCommand, Status(StatusCode::IoError, "cannot create the folder: " + error.message(),
                             Location{.file = options.pngFolder}));
      }
    }
    for (std::int64_t t = 0; t < frames; ++t) {
      if (progress.cancelled()) {
        return reportFailure(kCommand, Status(StatusCode::Cancelled, "interrupted"));
      }
      if (video) {
        if (Status s = video->writeFrame(t); !s) return reportFailure(kCommand, s);
      }
      if (!options.pngFolder.empty()) {
        if (Status s = render::writeAnimationFramePng(
                **frameSource, t, render::sequenceFramePath(options.pngFolder, "frame", t));
            !s) {
          return reportFailure(kCommand, s);
        }
      }
      if (t % 16 == 0) {
        progress.report(0.8 + 0.2 * static_cast<double>(t + 1) / static_cast<double>(frames),
                        "drawing the walk");
      }
    }
    if (video) {
      if (Status s = video->finish(); !s) return reportFailure(kCommand, s);
    }
  }
  const render::WalkExportResult& result = *exported;
  std::printf("animation: %lld frames (%lld held), posing %s, blend %s, skinning %s\n",
              static_cast<long long>(frames), static_cast<long long>(result.heldFrames),
              options.pose ? "on" : "off", options.blend.c_str(), options.skinning.c_str());
  std::printf("  within-clip jump: median %.4f m, 95th percentile %.4f m\n",
              result.animation.withinClipMedian, result.animation.withinClipP95);
  for (std::size_t s = 0; s < result.animation.seams.size(); ++s) {
    const SeamCloudMeasure& m = result.animation.seams[s];
    const SeamCloudMeasure& c = result.naive.seams[s];
    const StitchedSeam& seam = animated->seams()[s];
    const WalkConnection& connection = walk.connections[static_cast<std::size_t>(seam.connection)];
    std::printf("  seam after frame %lld (%s, %d smoothed each side): jump %.4f m (naive %.4f)",
                static_cast<long long>(m.frame), toString(connection.kind), seam.replacedEachSide,
                m.jump, c.jump);
    if (truth) {
      std::printf("; from the true body %.4f m (naive %.4f), Chamfer %.4f m (naive %.4f)",
                  m.surfaceMean, c.surfaceMean, m.truthMean, c.truthMean);
    }
    std::printf("\n");
  }
  if (!truth && !options.quiet)
    std::fprintf(stderr, "segue animate: no truth errors: %s\n", truth.note.c_str());
  return kExitOk;
}

}  // namespace segue::cli
