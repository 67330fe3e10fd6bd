#include "segue/animation/Clip.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_set>

namespace segue {
namespace {

// Per-sample states travel as numbers that Rig::estimate reads as its usable mask directly.
std::uint8_t stateValue(TrackingState state) {
  return static_cast<std::uint8_t>(state);
}
static_assert(static_cast<std::uint8_t>(TrackingState::Tracked) == Rig::kPreferredSample &&
              static_cast<std::uint8_t>(TrackingState::Inferred) == Rig::kFallbackSample &&
              static_cast<std::uint8_t>(TrackingState::NotTracked) == 0);

}  // namespace

const char* toString(WrapMode mode) {
  switch (mode) {
    case WrapMode::Once:
      return "once";
    case WrapMode::Loop:
      return "loop";
    case WrapMode::Clamp:
      return "clamp";
  }
  return "clamp";
}

std::optional<WrapMode> wrapModeFromString(std::string_view text) {
  for (WrapMode mode : {WrapMode::Once, WrapMode::Loop, WrapMode::Clamp}) {
    if (text == toString(mode)) return mode;
  }
  return std::nullopt;
}

Result<Clip> Clip::fromPoses(std::string name, std::shared_ptr<const Rig> rig, double fps,
                             std::span<const LocalPose> poses, WrapMode wrap) {
  if (!rig) return Status(StatusCode::InvalidArgument, "clip '" + name + "' needs a rig");
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    return Status(StatusCode::InvalidArgument,
                  "clip '" + name + "': frame rate must be positive, got " + std::to_string(fps));
  }
  if (poses.size() < 2) {
    return Status(StatusCode::InvalidArgument,
                  "clip '" + name + "' has " + std::to_string(poses.size()) +
                      " frame(s); a clip needs at least 2 (a positive length)");
  }
  const int joints = rig->jointCount();
  Clip clip;
  clip.name_ = std::move(name);
  clip.rig_ = std::move(rig);
  clip.fps_ = fps;
  clip.frames_ = static_cast<std::int64_t>(poses.size());
  clip.joints_ = joints;
  clip.wrap_ = wrap;
  clip.roots_.reserve(poses.size());
  clip.rotations_.reserve(poses.size() * static_cast<std::size_t>(joints));
  for (std::size_t f = 0; f < poses.size(); ++f) {
    const LocalPose& pose = poses[f];
    if (static_cast<int>(pose.localRotations.size()) != joints) {
      return Status(StatusCode::InvalidArgument,
                    "pose has " + std::to_string(pose.localRotations.size()) +
                        " rotations, rig has " + std::to_string(joints) + " joints",
                    Location{.frame = static_cast<std::int64_t>(f), .field = "clip " + clip.name_});
    }
    if (!pose.rootTranslation.allFinite()) {
      return Status(StatusCode::InvalidArgument, "root translation is not finite",
                    Location{.frame = static_cast<std::int64_t>(f), .field = "clip " + clip.name_});
    }
    clip.roots_.push_back(pose.rootTranslation);
    for (int j = 0; j < joints; ++j) {
      Eigen::Quaternionf q = pose.localRotations[static_cast<std::size_t>(j)];
      if (!q.coeffs().allFinite() || q.norm() < 1e-6F) {
        return Status(StatusCode::InvalidArgument, "rotation is not a finite non-zero quaternion",
                      Location{.frame = static_cast<std::int64_t>(f),
                               .field = clip.rig_->jointSet().joint(j).name});
      }
      q.normalize();
      // Same hemisphere as the previous frame, so that sampling can lerp components.
      if (f > 0 &&
          clip.rotations_[(f - 1) * static_cast<std::size_t>(joints) + static_cast<std::size_t>(j)]
                  .dot(q) < 0.0F) {
        q.coeffs() = -q.coeffs();
      }
      clip.rotations_.push_back(q);
    }
  }
  return clip;
}

Result<Clip> Clip::fromPositions(std::string name, std::shared_ptr<const Rig> rig, double fps,
                                 std::vector<Eigen::Vector3f> positions, WrapMode wrap) {
  if (!rig) return Status(StatusCode::InvalidArgument, "clip '" + name + "' needs a rig");
  const auto joints = static_cast<std::size_t>(rig->jointCount());
  if (positions.size() % joints != 0) {
    return Status(StatusCode::InvalidArgument, "clip '" + name +
                                                   "': positions are not whole frames of " +
                                                   std::to_string(joints) + " joints");
  }
  const std::size_t frames = positions.size() / joints;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!positions[i].allFinite()) {
      return Status(StatusCode::InvalidArgument, "position is not finite",
                    Location{.frame = static_cast<std::int64_t>(i / joints),
                             .field = rig->jointSet().joint(static_cast<int>(i % joints)).name});
    }
  }
  std::vector<LocalPose> poses(frames);
  std::vector<Eigen::Quaternionf> globals(joints);
  for (std::size_t f = 0; f < frames; ++f) {
    rig->toLocalPose(std::span<const Eigen::Vector3f>(positions.data() + f * joints, joints),
                     poses[f], globals);
  }
  auto clip = fromPoses(std::move(name), std::move(rig), fps, poses, wrap);
  if (!clip.isOk()) return clip;
  clip->sourcePositions_ = std::move(positions);
  return clip;
}

std::span<const Eigen::Vector3f> Clip::sourcePositions(std::int64_t frame) const {
  if (sourcePositions_.empty()) return {};
  return {
      sourcePositions_.data() + static_cast<std::size_t>(frame) * static_cast<std::size_t>(joints_),
      static_cast<std::size_t>(joints_)};
}

double Clip::wrapTime(double time) const {
  const double end = length();
  if (!(time > 0.0)) return 0.0;
  if (wrap_ == WrapMode::Loop) {
    const double wrapped = std::fmod(time, end);
    return wrapped < 0.0 ? 0.0 : wrapped;
  }
  return std::min(time, end);
}

void Clip::sample(double time, LocalPose& out) const {
  sampleClamped(wrapTime(time), out);
}

void Clip::sampleClamped(double clipTime, LocalPose& out) const {
  out.resize(joints_);
  const double position = std::clamp(clipTime, 0.0, length()) * fps_;
  auto frame = static_cast<std::int64_t>(std::floor(position));
  frame = std::clamp<std::int64_t>(frame, 0, frames_ - 2);
  const float alpha =
      static_cast<float>(std::clamp(position - static_cast<double>(frame), 0.0, 1.0));
  const float keep = 1.0F - alpha;
  out.rootTranslation = keep * roots_[static_cast<std::size_t>(frame)] +
                        alpha * roots_[static_cast<std::size_t>(frame) + 1];
  const Eigen::Quaternionf* a =
      rotations_.data() + static_cast<std::size_t>(frame) * static_cast<std::size_t>(joints_);
  const Eigen::Quaternionf* b = a + joints_;
  for (int j = 0; j < joints_; ++j) {
    Eigen::Quaternionf q;
    q.coeffs() = keep * a[j].coeffs() + alpha * b[j].coeffs();
    q.normalize();
    out.localRotations[static_cast<std::size_t>(j)] = q;
  }
}

std::optional<int> ClipLibrary::find(std::string_view name) const {
  for (int i = 0; i < size(); ++i) {
    if (clip(i).name() == name) return i;
  }
  return std::nullopt;
}

std::string ClipLibrary::names() const {
  std::string text;
  for (int i = 0; i < size(); ++i)
    text += (i > 0 ? ", " : "") + clip(i).name();
  return text;
}

Result<ClipLibrary> ClipLibrary::fromClips(std::shared_ptr<const Rig> rig,
                                           std::vector<std::shared_ptr<const Clip>> clips) {
  if (!rig) return Status(StatusCode::InvalidArgument, "a clip library needs a rig");
  std::unordered_set<std::string> names;
  for (const auto& clip : clips) {
    if (!clip) return Status(StatusCode::InvalidArgument, "a clip library cannot hold a null clip");
    if (clip->rigPtr() != rig) {
      return Status(StatusCode::InvalidArgument,
                    "clip '" + clip->name() +
                        "' was solved on another rig; clips of a library "
                        "share one rig so that their rotations blend");
    }
    if (!names.insert(clip->name()).second) {
      return Status(StatusCode::InvalidArgument, "clip name '" + clip->name() + "' appears twice");
    }
  }
  ClipLibrary library;
  library.rig_ = std::move(rig);
  library.clips_ = std::move(clips);
  return library;
}

Status resampleTrack(const SkeletonTrack& track, const JointSet& target, double fps,
                     std::int64_t first, std::int64_t last, std::vector<Eigen::Vector3f>& positions,
                     std::vector<std::uint8_t>& usable) {
  const Location where{.field = "track " + track.name()};
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    return Status(StatusCode::InvalidArgument, "frame rate must be positive", where);
  }
  if (last < 0) last = track.frameCount() - 1;
  if (first < 0 || first > last || last >= track.frameCount()) {
    return Status(StatusCode::InvalidArgument,
                  "frame range " + std::to_string(first) + ".." + std::to_string(last) +
                      " is not inside the track's " + std::to_string(track.frameCount()) +
                      " frames",
                  where);
  }
  // Target joint -> track joint, by name when the sets are equal, else by landmark.
  std::vector<int> source(static_cast<std::size_t>(target.size()), -1);
  if (track.jointSet() == target) {
    for (int j = 0; j < target.size(); ++j)
      source[static_cast<std::size_t>(j)] = j;
  } else {
    source = JointMapping::between(target, track.jointSet()).fromToTarget;
    std::string missing;
    for (int j = 0; j < target.size(); ++j) {
      if (source[static_cast<std::size_t>(j)] < 0) {
        missing += (missing.empty() ? "" : ", ") + target.joint(j).name;
      }
    }
    if (!missing.empty()) {
      return Status(StatusCode::Unsupported,
                    "joint set '" + track.jointSet().name() + "' cannot be mapped onto '" +
                        target.name() + "': no counterpart for " + missing,
                    where);
    }
  }

  // Fill gaps per joint over the source range: linear between tracked/inferred samples.
  const std::int64_t count = last - first + 1;
  const auto n = static_cast<std::size_t>(target.size());
  std::vector<Eigen::Vector3f> filled(static_cast<std::size_t>(count) * n);
  std::vector<std::uint8_t> states(filled.size(), 0);
  for (int j = 0; j < target.size(); ++j) {
    const int s = source[static_cast<std::size_t>(j)];
    auto at = [&](std::int64_t k) -> Eigen::Vector3f& {
      return filled[static_cast<std::size_t>(k) * n + static_cast<std::size_t>(j)];
    };
    std::int64_t previous = -1;
    for (std::int64_t k = 0; k < count; ++k) {
      const TrackingState state = track.states(first + k)[static_cast<std::size_t>(s)];
      const Eigen::Vector3f& p = track.position(first + k, s);
      if (state == TrackingState::NotTracked || !p.allFinite()) continue;
      at(k) = p;
      states[static_cast<std::size_t>(k) * n + static_cast<std::size_t>(j)] = stateValue(state);
      const std::int64_t from = previous < 0 ? 0 : previous + 1;
      for (std::int64_t g = from; g < k; ++g) {
        const float alpha =
            previous < 0 ? 1.0F
                         : static_cast<float>(g - previous) / static_cast<float>(k - previous);
        at(g) = previous < 0 ? p : Eigen::Vector3f((1.0F - alpha) * at(previous) + alpha * p);
      }
      previous = k;
    }
    for (std::int64_t g = previous + 1; g < count; ++g) {
      // Held after the last usable sample; a joint never seen sits on its parent.
      at(g) = previous >= 0 ? at(previous)
                            : filled[static_cast<std::size_t>(g) * n +
                                     static_cast<std::size_t>(std::max(0, target.parent(j)))];
    }
  }

  // Resample onto the clip's uniform clock from the track's timestamps.
  const double t0 = track.timestamp(first);
  const double t1 = track.timestamp(last);
  const auto frames = static_cast<std::int64_t>(std::floor((t1 - t0) * fps + 1e-6)) + 1;
  positions.assign(static_cast<std::size_t>(frames) * n, Eigen::Vector3f::Zero());
  usable.assign(positions.size(), 0);
  std::int64_t k = 0;
  for (std::int64_t f = 0; f < frames; ++f) {
    const double t = t0 + static_cast<double>(f) / fps;
    while (k + 1 < count && track.timestamp(first + k + 1) <= t + 1e-9)
      ++k;
    const std::int64_t next = std::min(k + 1, count - 1);
    const double span = track.timestamp(first + next) - track.timestamp(first + k);
    const float alpha =
        next == k || span <= 0.0
            ? 0.0F
            : static_cast<float>(std::clamp((t - track.timestamp(first + k)) / span, 0.0, 1.0));
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t a = static_cast<std::size_t>(k) * n + j;
      const std::size_t b = static_cast<std::size_t>(next) * n + j;
      positions[static_cast<std::size_t>(f) * n + j] =
          alpha == 0.0F ? filled[a]
                        : Eigen::Vector3f((1.0F - alpha) * filled[a] + alpha * filled[b]);
      usable[static_cast<std::size_t>(f) * n + j] =
          alpha == 0.0F ? states[a] : std::min(states[a], states[b]);
    }
  }
  return Status::ok();
}

Result<ClipLibrary> ClipLibrary::build(std::span<const ClipSource> sources,
                                       const ClipLibraryOptions& options) {
  if (sources.empty()) return Status(StatusCode::InvalidArgument, "a clip library needs clips");
  for (const ClipSource& source : sources) {
    if (source.track == nullptr) {
      return Status(StatusCode::InvalidArgument, "clip '" + source.name + "' has no track");
    }
  }
  std::shared_ptr<const JointSet> set =
      options.rig ? options.rig->jointSetPtr()
                  : (options.jointSet ? options.jointSet : sources.front().track->jointSetPtr());

  std::vector<std::vector<Eigen::Vector3f>> positions(sources.size());
  std::vector<std::vector<std::uint8_t>> states(sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const ClipSource& source = sources[i];
    Status status = resampleTrack(*source.track, *set, source.fps, source.firstFrame,
                                  source.lastFrame, positions[i], states[i]);
    if (!status.isOk()) {
      return Status(status.code(), "clip '" + source.name + "': " + status.message(),
                    status.where());
    }
  }

  std::shared_ptr<const Rig> rig = options.rig;
  if (!rig) {
    // Rest lengths from tracked samples; inferred ones (the sensor's guesses) only for a bone
    // with too few tracked ones.
    std::vector<Eigen::Vector3f> all;
    std::vector<std::uint8_t> allStates;
    for (std::size_t i = 0; i < sources.size(); ++i) {
      all.insert(all.end(), positions[i].begin(), positions[i].end());
      allStates.insert(allStates.end(), states[i].begin(), states[i].end());
    }
    auto estimated = Rig::estimate(set, all, allStates);
    rig = std::make_shared<const Rig>(std::move(estimated).value());
  }

  std::vector<std::shared_ptr<const Clip>> clips;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    auto clip = Clip::fromPositions(sources[i].name, rig, sources[i].fps, std::move(positions[i]),
                                    sources[i].wrap);
    if (!clip.isOk()) return clip.status();
    clips.push_back(std::make_shared<const Clip>(std::move(clip).value()));
  }
  return fromClips(std::move(rig), std::move(clips));
}

Result<TrackPoses> solveTrackPoses(const SkeletonTrack& track, double fps, const Rig* rig) {
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::uint8_t> states;
  const JointSet& set = rig != nullptr ? rig->jointSet() : track.jointSet();
  SEGUE_RETURN_IF_ERROR(resampleTrack(track, set, fps, 0, -1, positions, states));
  std::optional<Rig> estimated;
  if (rig == nullptr) {
    auto result = Rig::estimate(track.jointSetPtr(), positions, states);
    if (!result) return result.status();
    estimated.emplace(std::move(result).value());
  }
  TrackPoses solved{estimated ? std::move(*estimated) : *rig, {}};
  const auto n = static_cast<std::size_t>(solved.rig.jointCount());
  solved.poses.resize(positions.size() / n);
  std::vector<Eigen::Quaternionf> globals(n);
  for (std::size_t f = 0; f < solved.poses.size(); ++f) {
    solved.rig.toLocalPose(std::span<const Eigen::Vector3f>(positions.data() + f * n, n),
                           solved.poses[f], globals);
  }
  return solved;
}

}  // namespace segue
