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
#include "segue/skinning/WalkCloudMetrics.h"
#include "segue/synth/SynthRecipe.h"
#include "segue/util/AtomicFile.h"

namespace segue::cli {
namespace {

using Json = nlohmann::ordered_json;
constexpr int kMaxReportedHolds = 50;

Json number(double value) {
  return std::isfinite(value) ? Json(value) : Json(nullptr);
}

// The camera's colour of every point of a source frame's cloud, for captures whose colour is
// registered to the depth: the last few frames asked for are kept (a seam asks for two).
class SourceColours {
 public:
  SourceColours(const std::vector<WalkAnimationClip>& clips,
                const std::vector<std::unique_ptr<PersonCloudSequence>>& clouds)
      : clips_(clips), clouds_(clouds) {}

  bool hasColour(int clip) const {
    const Capture& capture = *clips_[static_cast<std::size_t>(clip)].entry.capture;
    return capture.hasColour() && capture.colourRegisteredToDepth() &&
           capture.intrinsics().has_value() && clouds_[static_cast<std::size_t>(clip)] != nullptr;
  }

  // Null when the frame has no colour (the capture has none, or its image cannot be read).
  const std::vector<render::Rgb>* of(int clip, std::int64_t frame) {
    for (const Entry& entry : kept_) {
      if (entry.clip == clip && entry.frame == frame) return entry.ok ? &entry.colours : nullptr;
    }
    Entry entry{clip, frame, {}, false};
    if (clip >= 0 && hasColour(clip)) {
      const Capture& capture = *clips_[static_cast<std::size_t>(clip)].entry.capture;
      auto image = capture.colourSource()->read(frame);
      if (image) {
        const auto points = clouds_[static_cast<std::size_t>(clip)]->points(frame);
        entry.colours = render::colourByImage(points, *capture.intrinsics(), *image);
        entry.ok = true;
      }
    }
    if (kept_.size() >= 4) kept_.erase(kept_.begin());
    kept_.push_back(std::move(entry));
    return kept_.back().ok ? &kept_.back().colours : nullptr;
  }

 private:
  struct Entry {
    int clip;
    std::int64_t frame;
    std::vector<render::Rgb> colours;
    bool ok;
  };
  const std::vector<WalkAnimationClip>& clips_;
  const std::vector<std::unique_ptr<PersonCloudSequence>>& clouds_;
  std::vector<Entry> kept_;
};

// The colours of a shown frame's points from their sources; false when a source has none.
bool colourFrame(const WalkCloudFrame& frame, SourceColours& sources,
                 std::vector<std::array<std::uint8_t, 3>>& out) {
  out.clear();
  std::array<const std::vector<render::Rgb>*, 2> colours{};
  for (std::size_t side = 0; side < 2; ++side) {
    const auto& source = frame.sources[side];
    if (source.clip >= 0) colours[side] = sources.of(source.clip, source.frame);
  }
  out.reserve(frame.points.size());
  for (const std::uint32_t origin : frame.origins) {
    const std::size_t side = (origin & WalkCloudFrame::kOtherSide) != 0 ? 1 : 0;
    const std::uint32_t index = origin & ~WalkCloudFrame::kOtherSide;
    const std::vector<render::Rgb>* c = colours[side];
    if (c == nullptr || index >= c->size()) return false;
    const render::Rgb& rgb = (*c)[index];
    out.push_back({rgb.r, rgb.g, rgb.b});
  }
  return !out.empty() && out.size() == frame.points.size();
}

// The recipe that made a session's synthetic captures: --truth-recipe, else recipe.json beside
// the first input (a session folder or file).
std::optional<SynthRecipe> findRecipe(const WalkAnimationOptions& options,
                                      const std::vector<std::string>& inputs) {
  std::filesystem::path file = options.recipe;
  if (file.empty() && !inputs.empty()) {
    const std::filesystem::path first = inputs.front();
    const std::filesystem::path folder =
        std::filesystem::is_directory(first) ? first : first.parent_path();
    file = folder / "recipe.json";
    if (!std::filesystem::exists(file)) return std::nullopt;
  }
  if (file.empty()) return std::nullopt;
  auto recipe = readSynthRecipe(file);
  if (!recipe) {
    std::cerr << "segue: --truth-recipe: " << recipe.status().describe() << "\n";
    return std::nullopt;
  }
  return std::move(*recipe);
}

Json measuresJson(const WalkCloudMeasures& m) {
  return {{"within_clip_jump_median_m", number(m.withinClipMedian)},
          {"within_clip_jump_p95_m", number(m.withinClipP95)},
          {"within_clip_pairs", m.withinClipJumps.size()},
          {"captured_truth_chamfer_m", number(m.capturedTruthMean)},
          {"captured_truth_surface_m", number(m.capturedSurfaceMean)}};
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
  app->add_option("--pose-smoothing", options.poseSmoothingFrames,
                  "Sigma, frames, of the Gaussian that smooths the skeletons posing reads (0: "
                  "the skeletons as they are)")
      ->capture_default_str();
  app->add_option("--video", options.video,
                  "Also a video of the clouds, coloured by depth, from a camera orbiting the "
                  "person: .mp4 (H.264) or .ogv (Theora) (needs a display; Xvfb will do)");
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
  auto animated = WalkCloudAnimation::create(walk, *poseWalk, cloudClips, animation);
  if (!animated) return reportFailure(kCommand, animated.status());
  auto naive = WalkCloudAnimation::create(walk, *poseWalk, cloudClips, {.warp = false});
  if (!naive) return reportFailure(kCommand, naive.status());

  // The truth, for synthetic captures: the body of the recipe's entry, posed by the walk stitched
  // from the captures' true skeletons.
  TruthSource truth;
  std::optional<StitchedWalk> truthWalk;
  std::vector<std::unique_ptr<SyntheticBodyClouds>> bodies(clips.size());
  std::string truthNote = "no synthetic recipe found";
  if (auto recipe = findRecipe(options, inputs)) {
    std::vector<const SkeletonTrack*> truthTracks(clips.size(), nullptr);
    bool complete = true;
    for (std::size_t c = 0; c < clips.size() && complete; ++c) {
      const Capture& capture = *clips[c].entry.capture;
      truthTracks[c] = capture.track(TrackRole::GroundTruth);
      const SynthSpec* spec = nullptr;
      for (const SynthSpec& s : recipe->captures) {
        if (s.captureName() == capture.name()) spec = &s;
      }
      if (truthTracks[c] == nullptr || spec == nullptr) {
        complete = false;
        truthNote = "capture '" + clips[c].name + "' has no truth track or recipe entry";
        break;
      }
      auto body = BodyModel::create(spec->body);
      if (!body || !capture.intrinsics()) {
        complete = false;
        truthNote = "capture '" + clips[c].name + "': no body model or intrinsics";
        break;
      }
      bodies[c] = std::make_unique<SyntheticBodyClouds>(*body, *capture.intrinsics(),
                                                        options.segmentation.voxelLeafMetres);
    }
    if (complete) {
      auto stitchedTruth = stitchGraphWalk(walk, graph, truthTracks, stitch);
      if (stitchedTruth) {
        truthWalk = std::move(*stitchedTruth);
        truth = [&](std::int64_t t) {
          const int clip = animated->plan(t).clip;
          return bodies[static_cast<std::size_t>(clip)]->truthAt(truthWalk->smoothed.positions(t));
        };
        truthNote.clear();
      } else {
        truthNote = stitchedTruth.status().describe();
      }
    }
  }

  std::error_code error;
  std::filesystem::create_directories(options.folder, error);
  if (error) {
    return reportFailure(kCommand,
                         Status(StatusCode::IoError, "cannot create the folder: " + error.message(),
                                Location{.file = options.folder}));
  }
  // The frames, then the measures.
  SourceColours sourceColours(clips, clouds);
  std::vector<std::array<std::uint8_t, 3>> colours;
  std::int64_t colouredFrames = 0;
  Json holds = Json::array();
  std::int64_t heldFrames = 0;
  WalkCloudFrame frame;
  const std::int64_t frames = animated->frameCount();
  for (std::int64_t t = 0; t < frames; ++t) {
    if (progress.cancelled())
      return reportFailure(kCommand, Status(StatusCode::Cancelled, "interrupted"));
    animated->render(t, frame);
    if (frame.kind == WalkFrameKind::Held || frame.kind == WalkFrameKind::Empty) {
      ++heldFrames;
      if (holds.size() < kMaxReportedHolds) holds.push_back({{"frame", t}, {"note", frame.note}});
      if (frame.kind == WalkFrameKind::Empty) frame.points.clear();
    }
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06lld.ply", static_cast<long long>(t));
    const std::filesystem::path file = std::filesystem::path(options.folder) / name;
    Status written;
    if (frame.points.empty()) {
      // Nothing to show and nothing earlier to hold: an empty cloud, said in the report.
      written = writeFileAtomically(file,
                                    "ply\nformat binary_little_endian 1.0\nelement vertex 0\n"
                                    "property float x\nproperty float y\nproperty float z\n"
                                    "end_header\n");
    } else if (colourFrame(frame, sourceColours, colours)) {
      ++colouredFrames;
      written = writePointCloudFile(file, frame.points, colours);
    } else {
      written = writePointCloudFile(file, frame.points);
    }
    if (!written) return reportFailure(kCommand, written);
    if (t % 16 == 0 || t + 1 == frames) {
      progress.report(0.4 * static_cast<double>(t + 1) / static_cast<double>(frames),
                      "writing the walk's clouds");
    }
  }
  if (!options.video.empty() || !options.pngFolder.empty()) {
    // Framed on the clouds themselves (the skeleton lies inside the flesh the camera saw).
    std::vector<Eigen::Vector3f> sample;
    WalkCloudFrame sampled;
    for (std::int64_t t = 0; t < frames; t += std::max<std::int64_t>(1, frames / 30)) {
      animated->render(t, sampled);
      sample.insert(sample.end(), sampled.points.begin(), sampled.points.end());
    }
    Eigen::Vector3f low, high;
    render::animationBounds(sample, 0.05F, low, high);
    auto frameSource = render::CloudAnimationRenderer::create(
        frames,
        [&](std::int64_t t, std::vector<Eigen::Vector3f>& points) {
          WalkCloudFrame shown;
          animated->render(t, shown);
          points = std::move(shown.points);
        },
        low, high, render::AnimationRenderOptions{}, options.orbitDegrees);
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
        progress.report(0.4 + 0.2 * static_cast<double>(t + 1) / static_cast<double>(frames),
                        "drawing the walk");
      }
    }
    if (video) {
      if (Status s = video->finish(); !s) return reportFailure(kCommand, s);
    }
  }
  auto measured = measureWalkClouds(*animated, truth, {}, progress.stage(0.6, 0.8));
  if (!measured) return reportFailure(kCommand, measured.status());
  auto cut = measureWalkClouds(*naive, truth, {}, progress.stage(0.8, 1.0));
  if (!cut) return reportFailure(kCommand, cut.status());

  Json seams = Json::array();
  std::printf("animation: %lld frames (%lld held), posing %s, blend %s, skinning %s\n",
              static_cast<long long>(frames), static_cast<long long>(heldFrames),
              options.pose ? "on" : "off", options.blend.c_str(), options.skinning.c_str());
  std::printf("  within-clip jump: median %.4f m, 95th percentile %.4f m\n",
              measured->withinClipMedian, measured->withinClipP95);
  for (std::size_t s = 0; s < measured->seams.size(); ++s) {
    const SeamCloudMeasure& m = measured->seams[s];
    const SeamCloudMeasure& c = cut->seams[s];
    const StitchedSeam& seam = animated->seams()[s];
    const WalkConnection& connection = walk.connections[static_cast<std::size_t>(seam.connection)];
    seams.push_back({{"frame", m.frame},
                     {"kind", toString(connection.kind)},
                     {"smoothed_each_side", seam.replacedEachSide},
                     {"jump_m", number(m.jump)},
                     {"jump_naive_m", number(c.jump)},
                     {"within_clip_p95", m.jump <= measured->withinClipP95},
                     {"truth_chamfer_m", number(m.truthMean)},
                     {"truth_chamfer_naive_m", number(c.truthMean)},
                     {"truth_chamfer_p95_m", number(m.truthP95)},
                     {"truth_surface_m", number(m.surfaceMean)},
                     {"truth_surface_naive_m", number(c.surfaceMean)}});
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
    std::fprintf(stderr, "segue animate: no truth errors: %s\n", truthNote.c_str());
  const Json report = {{"format", "segue-walk-animation"},
                       {"version", 1},
                       {"walk", walk.describe(graph)},
                       {"frames", frames},
                       {"files", "frame_%06d.ply"},
                       {"pose", options.pose},
                       {"blend", options.blend},
                       {"skinning", options.skinning},
                       {"pose_smoothing_frames", options.poseSmoothingFrames},
                       {"bindings", bindingReport},
                       {"held_frames", heldFrames},
                       {"coloured_frames", colouredFrames},
                       {"holds", holds},
                       {"animation", measuresJson(*measured)},
                       {"naive", measuresJson(*cut)},
                       {"truth", truth ? Json("synthetic body") : Json(nullptr)},
                       {"truth_note", truthNote},
                       {"seams", seams}};
  if (Status s = writeFileAtomically(std::filesystem::path(options.folder) / "report.json",
                                     report.dump(2) + "\n");
      !s) {
    return reportFailure(kCommand, s);
  }
  return kExitOk;
}

}  // namespace segue::cli
