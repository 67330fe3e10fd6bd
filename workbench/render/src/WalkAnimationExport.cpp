#include "segue/render/WalkAnimationExport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "segue/cloud/PointCloudFile.h"
#include "segue/render/CharacterScene.h"
#include "segue/util/AtomicFile.h"

namespace segue::render {
namespace {

using Json = nlohmann::ordered_json;
constexpr int kMaxReportedHolds = 50;
constexpr std::size_t kKeptColourFrames = 4;

Json number(double value) {
  return std::isfinite(value) ? Json(value) : Json(nullptr);
}

Json measuresJson(const WalkCloudMeasures& m) {
  return {{"within_clip_jump_median_m", number(m.withinClipMedian)},
          {"within_clip_jump_p95_m", number(m.withinClipP95)},
          {"within_clip_pairs", m.withinClipJumps.size()},
          {"captured_truth_chamfer_m", number(m.capturedTruthMean)},
          {"captured_truth_surface_m", number(m.capturedSurfaceMean)}};
}

Json seamsJson(const WalkCloudAnimation& animation, const WalkCloudMeasures& measured,
               const WalkCloudMeasures& cut, const std::vector<WalkConnection>& connections) {
  Json seams = Json::array();
  for (std::size_t s = 0; s < measured.seams.size(); ++s) {
    const SeamCloudMeasure& m = measured.seams[s];
    const SeamCloudMeasure& c = cut.seams[s];
    const StitchedSeam& seam = animation.seams()[s];
    const WalkConnection& connection = connections[static_cast<std::size_t>(seam.connection)];
    seams.push_back({{"frame", m.frame},
                     {"kind", toString(connection.kind)},
                     {"smoothed_each_side", seam.replacedEachSide},
                     {"jump_m", number(m.jump)},
                     {"jump_naive_m", number(c.jump)},
                     {"within_clip_p95", m.jump <= measured.withinClipP95},
                     {"truth_chamfer_m", number(m.truthMean)},
                     {"truth_chamfer_naive_m", number(c.truthMean)},
                     {"truth_chamfer_p95_m", number(m.truthP95)},
                     {"truth_surface_m", number(m.surfaceMean)},
                     {"truth_surface_naive_m", number(c.surfaceMean)}});
  }
  return seams;
}

}  // namespace

bool WalkPointColours::hasColour(int clip) const {
  if (clip < 0 || clip >= static_cast<int>(clips_.size())) return false;
  const WalkExportClip& c = clips_[static_cast<std::size_t>(clip)];
  return c.capture != nullptr && c.clouds != nullptr && c.capture->hasColour() &&
         c.capture->colourRegisteredToDepth() && c.capture->intrinsics().has_value();
}

const std::vector<Rgb>* WalkPointColours::ofFrame(int clip, std::int64_t frame) {
  for (const Entry& entry : kept_) {
    if (entry.clip == clip && entry.frame == frame) return entry.ok ? &entry.colours : nullptr;
  }
  Entry entry{clip, frame, {}, false};
  if (hasColour(clip)) {
    const WalkExportClip& c = clips_[static_cast<std::size_t>(clip)];
    if (frame >= 0 && frame < c.clouds->frameCount()) {
      auto image = c.capture->colourSource()->read(frame);
      if (image) {
        entry.colours = colourByImage(c.clouds->points(frame), *c.capture->intrinsics(), *image);
        entry.ok = true;
      }
    }
  }
  if (kept_.size() >= kKeptColourFrames) kept_.erase(kept_.begin());
  kept_.push_back(std::move(entry));
  return kept_.back().ok ? &kept_.back().colours : nullptr;
}

bool WalkPointColours::colour(const WalkCloudFrame& frame,
                              std::vector<std::array<std::uint8_t, 3>>& out) {
  out.clear();
  std::array<const std::vector<Rgb>*, 2> colours{};
  for (std::size_t side = 0; side < 2; ++side) {
    const auto& source = frame.sources[side];
    if (source.clip >= 0) colours[side] = ofFrame(source.clip, source.frame);
  }
  out.reserve(frame.points.size());
  for (const std::uint32_t origin : frame.origins) {
    const std::size_t side = (origin & WalkCloudFrame::kOtherSide) != 0 ? 1 : 0;
    const std::uint32_t index = origin & ~WalkCloudFrame::kOtherSide;
    const std::vector<Rgb>* c = colours[side];
    if (c == nullptr || index >= c->size()) return false;
    const Rgb& rgb = (*c)[index];
    out.push_back({rgb.r, rgb.g, rgb.b});
  }
  return !out.empty() && out.size() == frame.points.size();
}

std::filesystem::path recipeBeside(const std::filesystem::path& sessionOrFolder) {
  if (sessionOrFolder.empty()) return {};
  std::error_code error;
  const std::filesystem::path folder = std::filesystem::is_directory(sessionOrFolder, error)
                                           ? sessionOrFolder
                                           : sessionOrFolder.parent_path();
  std::filesystem::path file = folder / "recipe.json";
  return std::filesystem::exists(file, error) ? file : std::filesystem::path();
}

WalkTruth walkTruth(const SynthRecipe& recipe, const std::vector<WalkExportClip>& clips,
                    const GraphWalk& walk, const MotionGraph& graph, const StitchOptions& stitch,
                    double voxelLeafMetres, std::shared_ptr<const WalkCloudAnimation> animation) {
  WalkTruth out;
  // Owned by the source, which may outlive the caller's copies.
  struct Bodies {
    std::vector<std::unique_ptr<SyntheticBodyClouds>> byClip;
    std::optional<StitchedWalk> walk;
    std::shared_ptr<const WalkCloudAnimation> animation;
  };
  auto bodies = std::make_shared<Bodies>();
  bodies->byClip.resize(clips.size());
  std::vector<const SkeletonTrack*> truthTracks(clips.size(), nullptr);
  std::vector<char> visited(clips.size(), 0);
  for (const WalkSegment& s : walk.segments) {
    if (s.clip >= 0 && s.clip < static_cast<int>(clips.size()))
      visited[static_cast<std::size_t>(s.clip)] = 1;
  }
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const Capture* capture = clips[c].capture;
    if (capture == nullptr) continue;
    truthTracks[c] = capture->track(TrackRole::GroundTruth);
    if (!visited[c]) continue;
    const SynthSpec* spec = nullptr;
    for (const SynthSpec& s : recipe.captures) {
      if (s.captureName() == capture->name()) spec = &s;
    }
    if (truthTracks[c] == nullptr || spec == nullptr) {
      out.note = "capture '" + clips[c].name + "' has no truth track or recipe entry";
      return out;
    }
    auto body = BodyModel::create(spec->body);
    if (!body || !capture->intrinsics()) {
      out.note = "capture '" + clips[c].name + "': no body model or intrinsics";
      return out;
    }
    bodies->byClip[c] =
        std::make_unique<SyntheticBodyClouds>(*body, *capture->intrinsics(), voxelLeafMetres);
  }
  auto stitched = stitchGraphWalk(walk, graph, truthTracks, stitch);
  if (!stitched) {
    out.note = stitched.status().describe();
    return out;
  }
  bodies->walk = std::move(*stitched);
  bodies->animation = std::move(animation);
  out.source = [bodies](std::int64_t t) -> Result<TruthAt> {
    const int clip = bodies->animation->plan(t).clip;
    return bodies->byClip[static_cast<std::size_t>(clip)]->truthAt(
        bodies->walk->smoothed.positions(t));
  };
  return out;
}

Result<std::unique_ptr<CloudAnimationRenderer>> walkCloudRenderer(
    std::shared_ptr<const WalkCloudAnimation> animation, double orbitDegrees,
    std::shared_ptr<WalkPointColours> colours, const AnimationRenderOptions& options) {
  const std::int64_t frames = animation->frameCount();
  // Framed on the clouds themselves (the skeleton lies inside the flesh the camera saw).
  std::vector<Eigen::Vector3f> sample;
  WalkCloudFrame sampled;
  for (std::int64_t t = 0; t < frames; t += std::max<std::int64_t>(1, frames / 30)) {
    animation->render(t, sampled);
    sample.insert(sample.end(), sampled.points.begin(), sampled.points.end());
  }
  Eigen::Vector3f low, high;
  animationBounds(sample, 0.05F, low, high);
  // The frame last drawn, whose points' origins the colours are looked up by.
  struct Drawn {
    std::int64_t frame = -1;
    WalkCloudFrame cloud;
  };
  auto drawn = std::make_shared<Drawn>();
  CloudAnimationRenderer::ColoursOf coloursOf;
  if (colours) {
    coloursOf = [drawn, colours](std::int64_t t, std::vector<Rgb>& out) {
      std::vector<std::array<std::uint8_t, 3>> rgb;
      if (drawn->frame != t || !colours->colour(drawn->cloud, rgb)) return false;
      out.reserve(rgb.size());
      for (const auto& c : rgb)
        out.push_back({c[0], c[1], c[2]});
      return true;
    };
  }
  return CloudAnimationRenderer::create(
      frames,
      [animation, drawn](std::int64_t t, std::vector<Eigen::Vector3f>& points) {
        animation->render(t, drawn->cloud);
        drawn->frame = t;
        points = drawn->cloud.points;
      },
      low, high, options, orbitDegrees, std::move(coloursOf));
}

std::filesystem::path walkFramePath(const WalkExportSettings& settings, std::int64_t frame) {
  char suffix[32];
  std::snprintf(suffix, sizeof(suffix), "_%06lld.ply", static_cast<long long>(frame));
  return settings.folder / (settings.stem + suffix);
}

Result<WalkExportResult> exportWalkAnimation(const GraphWalk& walk,
                                             const WalkCloudAnimation& animation,
                                             const WalkCloudAnimation& naive,
                                             WalkPointColours& colours, const WalkTruth& truth,
                                             const WalkExportSettings& settings,
                                             const ProgressReporter& progress) {
  std::error_code error;
  std::filesystem::create_directories(settings.folder, error);
  if (error) {
    return Status(StatusCode::IoError, "cannot create the folder: " + error.message(),
                  Location{.file = settings.folder.string()});
  }
  const bool measure = !settings.report.empty();
  const ProgressReporter writing = progress.stage(0.0, measure ? 0.4 : 1.0);
  WalkExportResult result;
  result.frames = animation.frameCount();
  std::vector<std::array<std::uint8_t, 3>> pointColours;
  Json holds = Json::array();
  WalkCloudFrame frame;
  for (std::int64_t t = 0; t < result.frames; ++t) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "export cancelled");
    animation.render(t, frame);
    if (frame.kind == WalkFrameKind::Held || frame.kind == WalkFrameKind::Empty) {
      ++result.heldFrames;
      if (holds.size() < kMaxReportedHolds) holds.push_back({{"frame", t}, {"note", frame.note}});
      if (frame.kind == WalkFrameKind::Empty) frame.points.clear();
    }
    const std::filesystem::path file = walkFramePath(settings, t);
    Status written;
    if (frame.points.empty()) {
      // Nothing to show and nothing earlier to hold: an empty cloud, said in the report.
      written = writeFileAtomically(file,
                                    "ply\nformat binary_little_endian 1.0\nelement vertex 0\n"
                                    "property float x\nproperty float y\nproperty float z\n"
                                    "end_header\n");
    } else if (colours.colour(frame, pointColours)) {
      ++result.colouredFrames;
      written = writePointCloudFile(file, frame.points, pointColours);
    } else {
      written = writePointCloudFile(file, frame.points);
    }
    SEGUE_RETURN_IF_ERROR(written);
    if (t % 16 == 0 || t + 1 == result.frames) {
      writing.report(static_cast<double>(t + 1) / static_cast<double>(result.frames),
                     "writing the walk's clouds");
    }
  }
  result.report = settings.about;
  result.report["frames"] = result.frames;
  result.report["files"] = settings.stem + "_%06d.ply";
  result.report["held_frames"] = result.heldFrames;
  result.report["coloured_frames"] = result.colouredFrames;
  result.report["holds"] = holds;
  if (!measure) return result;

  auto measured = measureWalkClouds(animation, truth.source, {}, progress.stage(0.4, 0.7));
  if (!measured) return measured.status();
  auto cut = measureWalkClouds(naive, truth.source, {}, progress.stage(0.7, 1.0));
  if (!cut) return cut.status();
  result.measured = true;
  result.animation = std::move(*measured);
  result.naive = std::move(*cut);
  result.report["animation"] = measuresJson(result.animation);
  result.report["naive"] = measuresJson(result.naive);
  result.report["truth"] = truth ? Json("synthetic body") : Json(nullptr);
  result.report["truth_note"] = truth.note;
  result.report["seams"] = seamsJson(animation, result.animation, result.naive, walk.connections);
  SEGUE_RETURN_IF_ERROR(writeFileAtomically(settings.report, result.report.dump(2) + "\n"));
  return result;
}

}  // namespace segue::render
