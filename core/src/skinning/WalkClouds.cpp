#include "segue/skinning/WalkClouds.h"

#include <cmath>

#include "NearestPoints.h"

namespace segue {
namespace {

// Which points of a side a blend keeps: a share `keep` of them, spread evenly over the cloud
// (golden-ratio sequence), the same points from frame to frame, complementary between the sides.
float pointRank(std::size_t index) {
  const double value = static_cast<double>(index) * 0.6180339887498949;
  return static_cast<float>(value - std::floor(value));
}

void appendKept(const PersonCloudSequence& clouds, std::span<const PointInfluence> influences,
                std::int64_t frame, std::vector<Eigen::Vector3f>& out,
                std::vector<std::uint32_t>& origins) {
  const auto xs = clouds.xs(frame), ys = clouds.ys(frame), zs = clouds.zs(frame);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (influences[i].dropped()) continue;
    out.emplace_back(xs[i], ys[i], zs[i]);
    origins.push_back(static_cast<std::uint32_t>(i));
  }
}

void appendKeptOrigins(std::span<const PointInfluence> influences,
                       std::vector<std::uint32_t>& origins) {
  for (std::size_t i = 0; i < influences.size(); ++i) {
    if (!influences[i].dropped()) origins.push_back(static_cast<std::uint32_t>(i));
  }
}

struct Side {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint32_t> origins;  // already marked with the side
};

// `before` and `after` posed onto one skeleton, blended with `after` weighing `share`.
void blendSides(const Side& before, const Side& after, float share, SeamBlend blend,
                WalkCloudFrame& out) {
  using skinning_detail::NearestPoints;
  std::optional<NearestPoints> nearBefore, nearAfter;
  if (blend == SeamBlend::Morph) {
    nearBefore.emplace(before.points);
    nearAfter.emplace(after.points);
  }
  float squared = 0.0F;
  for (std::size_t i = 0; i < before.points.size(); ++i) {
    if (pointRank(i) < share) continue;
    Eigen::Vector3f p = before.points[i];
    if (nearAfter && !nearAfter->empty()) {
      p += share * (nearAfter->point(nearAfter->nearest(p, squared)) - p);
    }
    out.points.push_back(p);
    out.origins.push_back(before.origins[i]);
  }
  for (std::size_t i = 0; i < after.points.size(); ++i) {
    if (pointRank(i) >= share) continue;
    Eigen::Vector3f p = after.points[i];
    if (nearBefore && !nearBefore->empty()) {
      p += (1.0F - share) * (nearBefore->point(nearBefore->nearest(p, squared)) - p);
    }
    out.points.push_back(p);
    out.origins.push_back(after.origins[i]);
  }
}

}  // namespace

const char* toString(SeamBlend blend) {
  switch (blend) {
    case SeamBlend::None:
      return "none";
    case SeamBlend::Dissolve:
      return "dissolve";
    case SeamBlend::Morph:
      return "morph";
  }
  return "none";
}

std::optional<SeamBlend> seamBlendFromString(std::string_view text) {
  if (text == "none") return SeamBlend::None;
  if (text == "dissolve") return SeamBlend::Dissolve;
  if (text == "morph") return SeamBlend::Morph;
  return std::nullopt;
}

const char* toString(WalkFrameKind kind) {
  switch (kind) {
    case WalkFrameKind::Captured:
      return "captured";
    case WalkFrameKind::Posed:
      return "posed";
    case WalkFrameKind::Blended:
      return "blended";
    case WalkFrameKind::Held:
      return "held";
    case WalkFrameKind::Empty:
      return "empty";
  }
  return "captured";
}

Result<WalkCloudAnimation> WalkCloudAnimation::create(const GraphWalk& walk,
                                                      const StitchedWalk& stitched,
                                                      std::vector<WalkCloudClip> clips,
                                                      const WalkCloudOptions& options) {
  WalkCloudAnimation animation;
  animation.options_ = options;
  for (const WalkSegment& segment : walk.segments) {
    if (segment.clip < 0 || segment.clip >= static_cast<int>(clips.size())) {
      return Status(StatusCode::InvalidArgument, "the walk names clip " +
                                                     std::to_string(segment.clip) + "; there are " +
                                                     std::to_string(clips.size()));
    }
    const WalkCloudClip& clip = clips[static_cast<std::size_t>(segment.clip)];
    if (clip.clouds == nullptr || clip.binding == nullptr || clip.skeleton == nullptr) {
      return Status(StatusCode::InvalidArgument,
                    "capture '" + clip.name + "' has no person clouds to animate");
    }
    if (clip.clouds->frameCount() != clip.skeleton->frameCount() ||
        clip.binding->frameCount() != clip.skeleton->frameCount()) {
      return Status(StatusCode::InvalidArgument,
                    "capture '" + clip.name + "': clouds, binding and skeleton differ in frames");
    }
    if (segment.lastFrame >= clip.skeleton->frameCount() || segment.firstFrame < 0) {
      return Status(StatusCode::InvalidArgument,
                    "the walk runs past the frames of capture '" + clip.name + "'",
                    Location{.frame = segment.lastFrame});
    }
    for (std::int64_t f = segment.firstFrame; f <= segment.lastFrame; ++f)
      animation.plans_.push_back({.clip = segment.clip, .frame = f});
  }
  if (animation.frameCount() != stitched.smoothed.frameCount()) {
    return Status(StatusCode::InvalidArgument,
                  "the stitched walk has " + std::to_string(stitched.smoothed.frameCount()) +
                      " frames, the walk " + std::to_string(animation.frameCount()));
  }
  animation.jointCount_ = stitched.smoothed.jointCount();
  for (const WalkCloudClip& clip : clips) {
    if (clip.skeleton != nullptr && clip.skeleton->jointCount() != animation.jointCount_) {
      return Status(StatusCode::InvalidArgument,
                    "capture '" + clip.name + "' has another joint set than the stitched walk");
    }
  }
  animation.target_ = stitched.smoothed.allPositions();
  animation.seams_ = stitched.seams;

  for (std::size_t s = 0; s < stitched.seams.size(); ++s) {
    const StitchedSeam& seam = stitched.seams[s];
    const int n = seam.replacedEachSide;
    if (n <= 0 || seam.connection < 0 ||
        seam.connection + 1 >= static_cast<int>(walk.segments.size())) {
      continue;
    }
    const WalkSegment& before = walk.segments[static_cast<std::size_t>(seam.connection)];
    const WalkSegment& after = walk.segments[static_cast<std::size_t>(seam.connection) + 1];
    const std::int64_t beforeFrames =
        clips[static_cast<std::size_t>(before.clip)].skeleton->frameCount();
    for (std::int64_t t = seam.frame - n + 1; t <= seam.frame + n; ++t) {
      if (t < 0 || t >= animation.frameCount()) continue;
      WalkFramePlan& plan = animation.plans_[static_cast<std::size_t>(t)];
      plan.seam = static_cast<int>(s);
      plan.after = static_cast<float>((static_cast<double>(t - (seam.frame - n)) - 0.5) /
                                      (2.0 * static_cast<double>(n)));
      plan.ownSideAfter = t > seam.frame;
      if (plan.ownSideAfter) {
        const std::int64_t continued = before.lastFrame + (t - seam.frame);
        if (continued < beforeFrames) {
          plan.otherClip = before.clip;
          plan.otherFrame = continued;
        }
      } else {
        const std::int64_t earlier = after.firstFrame - (seam.frame + 1 - t);
        if (earlier >= 0) {
          plan.otherClip = after.clip;
          plan.otherFrame = earlier;
        }
      }
    }
  }
  animation.clips_ = std::move(clips);
  return animation;
}

bool WalkCloudAnimation::sideUsable(int clip, std::int64_t clipFrame) const {
  if (clip < 0) return false;
  const WalkCloudClip& c = clips_[static_cast<std::size_t>(clip)];
  return c.binding->status(clipFrame) == FrameBinding::Bound;
}

std::string WalkCloudAnimation::whyNot(int clip, std::int64_t clipFrame) const {
  const WalkCloudClip& c = clips_[static_cast<std::size_t>(clip)];
  const FrameBinding status = c.binding->status(clipFrame);
  std::string why = toString(status);
  if (status == FrameBinding::NoPoints && c.clouds->outcome(clipFrame) != FrameSegmentation::Ok)
    why += std::string(": ") + toString(c.clouds->outcome(clipFrame));
  return "capture '" + c.name + "', frame " + std::to_string(clipFrame) + ": " + why;
}

bool WalkCloudAnimation::canShow(std::int64_t frame) const {
  const WalkFramePlan& p = plan(frame);
  return sideUsable(p.clip, p.frame) ||
         (options_.warp && p.seam >= 0 && sideUsable(p.otherClip, p.otherFrame));
}

void WalkCloudAnimation::pose(int clip, std::int64_t clipFrame, std::int64_t walkFrame,
                              std::vector<Eigen::Vector3f>& out,
                              std::vector<std::uint32_t>& origins) const {
  const WalkCloudClip& c = clips_[static_cast<std::size_t>(clip)];
  std::vector<BoneMotion> motions;
  const std::span<const Eigen::Vector3f> target(
      target_.data() + static_cast<std::size_t>(walkFrame) * static_cast<std::size_t>(jointCount_),
      static_cast<std::size_t>(jointCount_));
  boneMotions(c.skeleton->jointSet(), c.skeleton->positions(clipFrame), target, motions,
              options_.stretchBones);
  skinPoints(c.clouds->xs(clipFrame), c.clouds->ys(clipFrame), c.clouds->zs(clipFrame),
             c.binding->influences(clipFrame), motions, options_.skinning, out);
  appendKeptOrigins(c.binding->influences(clipFrame), origins);
}

void WalkCloudAnimation::render(std::int64_t frame, WalkCloudFrame& out) const {
  out.points.clear();
  out.origins.clear();
  out.note.clear();
  out.sources = {};
  if (!canShow(frame)) {
    const WalkFramePlan& p = plan(frame);
    const std::string why = whyNot(p.clip, p.frame);
    for (std::int64_t earlier = frame - 1; earlier >= 0; --earlier) {
      if (!canShow(earlier)) continue;
      render(earlier, out);
      out.kind = WalkFrameKind::Held;
      out.note = why + " (holding walk frame " + std::to_string(earlier) + ")";
      return;
    }
    out.kind = WalkFrameKind::Empty;
    out.note = why;
    return;
  }
  const WalkFramePlan& p = plan(frame);
  const WalkCloudClip& own = clips_[static_cast<std::size_t>(p.clip)];
  const bool ownUsable = sideUsable(p.clip, p.frame);
  out.sources[0] = {p.clip, p.frame};
  if (!options_.warp || p.seam < 0) {
    appendKept(*own.clouds, own.binding->influences(p.frame), p.frame, out.points, out.origins);
    out.kind = WalkFrameKind::Captured;
    return;
  }
  const bool otherUsable = sideUsable(p.otherClip, p.otherFrame);
  if (options_.blend == SeamBlend::None || !otherUsable || !ownUsable) {
    if (ownUsable) {
      pose(p.clip, p.frame, frame, out.points, out.origins);
    } else {
      out.sources[0] = {p.otherClip, p.otherFrame};
      pose(p.otherClip, p.otherFrame, frame, out.points, out.origins);
    }
    out.kind = WalkFrameKind::Posed;
    return;
  }
  out.sources[1] = {p.otherClip, p.otherFrame};
  Side ownSide, otherSide;
  pose(p.clip, p.frame, frame, ownSide.points, ownSide.origins);
  pose(p.otherClip, p.otherFrame, frame, otherSide.points, otherSide.origins);
  for (std::uint32_t& origin : otherSide.origins)
    origin |= WalkCloudFrame::kOtherSide;
  const Side& before = p.ownSideAfter ? otherSide : ownSide;
  const Side& after = p.ownSideAfter ? ownSide : otherSide;
  blendSides(before, after, p.after, options_.blend, out);
  out.kind = WalkFrameKind::Blended;
}

}  // namespace segue
