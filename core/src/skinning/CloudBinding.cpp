#include "segue/skinning/CloudBinding.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "segue/util/AtomicFile.h"
#include "segue/util/CacheFolder.h"
#include "segue/util/NumberText.h"

namespace segue {
namespace {

constexpr char kMagic[8] = {'S', 'E', 'G', 'U', 'E', 'C', 'B', 'D'};
constexpr std::uint64_t kFixedHeader = 8 + 4 + 4;  // magic, version, key length
constexpr std::uint64_t kMaxKeyBytes = 1U << 16U;
constexpr std::uint64_t kBytesPerFrame = 1 + 4 + 8;  // status, point count, dropped count
constexpr std::uint64_t kBytesPerPoint = sizeof(PointInfluence);
static_assert(sizeof(PointInfluence) == 12);

template <typename T>
void put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
bool get(std::ifstream& in, T& value) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&value), sizeof(T)));
}

struct Segment {
  Eigen::Vector3f start;
  Eigen::Vector3f axis;  // end - start
  float inverseLengthSquared = 0.0F;
};

float distanceToSegment(const Segment& s, const Eigen::Vector3f& p) {
  const Eigen::Vector3f d = p - s.start;
  const float t = std::clamp(d.dot(s.axis) * s.inverseLengthSquared, 0.0F, 1.0F);
  return (d - t * s.axis).norm();
}

// The influences of one point given its distance to every bone.
PointInfluence influenceFrom(std::span<const float> distances, const CloudBindingOptions& options) {
  PointInfluence out;
  const int bones = static_cast<int>(distances.size());
  std::array<int, kMaxBoneInfluences> nearest{};
  int kept = 0;
  // The `influences` nearest bones, nearest first (insertion into a short sorted list).
  for (int b = 0; b < bones; ++b) {
    int slot = kept;
    while (slot > 0 &&
           distances[static_cast<std::size_t>(nearest[static_cast<std::size_t>(slot - 1)])] >
               distances[static_cast<std::size_t>(b)]) {
      if (slot < options.influences) {
        nearest[static_cast<std::size_t>(slot)] = nearest[static_cast<std::size_t>(slot - 1)];
      }
      --slot;
    }
    if (slot < options.influences) {
      nearest[static_cast<std::size_t>(slot)] = b;
      kept = std::min(kept + 1, options.influences);
    }
  }
  const float closest = distances[static_cast<std::size_t>(nearest[0])];
  if (kept == 0 || !(closest <= static_cast<float>(options.maxBoneDistanceMetres))) return out;
  std::array<float, kMaxBoneInfluences> weights{};
  float sum = 0.0F;
  const float falloff = static_cast<float>(options.falloffMetres);
  for (int i = 0; i < kept; ++i) {
    const float excess =
        (distances[static_cast<std::size_t>(nearest[static_cast<std::size_t>(i)])] - closest) /
        falloff;
    const float w = std::exp(-excess * excess);
    weights[static_cast<std::size_t>(i)] = w >= 1e-3F ? w : 0.0F;
    sum += weights[static_cast<std::size_t>(i)];
  }
  int total = 0;
  for (int i = 0; i < kMaxBoneInfluences; ++i) {
    const auto s = static_cast<std::size_t>(i);
    out.bones[s] = i < kept ? static_cast<std::uint8_t>(nearest[s]) : 0;
    out.weights[s] =
        i < kept ? static_cast<std::uint16_t>(std::lround(65535.0F * weights[s] / sum)) : 0;
    total += out.weights[s];
  }
  // Rounding leftovers go to the nearest bone, so the weights sum to exactly 1.
  out.weights[0] = static_cast<std::uint16_t>(out.weights[0] + (65535 - total));
  return out;
}

struct DualQuaternion {
  Eigen::Vector4f real;  // x, y, z, w
  Eigen::Vector4f dual;
};

DualQuaternion toDualQuaternion(const BoneMotion& m) {
  const Eigen::Quaternionf& q = m.rotation;
  const Eigen::Quaternionf t(0.0F, m.translation.x(), m.translation.y(), m.translation.z());
  const Eigen::Quaternionf d = t * q;
  return {Eigen::Vector4f(q.x(), q.y(), q.z(), q.w()),
          0.5F * Eigen::Vector4f(d.x(), d.y(), d.z(), d.w())};
}

// The kept points of one frame and where their skinned positions go.
struct SkinnedPoints {
  std::span<const float> xs, ys, zs;
  std::span<const PointInfluence> influences;
  std::span<const std::uint32_t> slots;  // the kept points' indices; empty when all are kept
  Eigen::Vector3f* target = nullptr;
  std::int64_t count = 0;
  std::size_t source(std::int64_t k) const {
    return slots.empty() ? static_cast<std::size_t>(k) : slots[static_cast<std::size_t>(k)];
  }
};

// A bone's stretch (BoneMotion) in the form the point loop wants: u = p.axis - offset.
struct BoneStretch {
  Eigen::Vector3f axis;
  float offset = 0.0F;
  Eigen::Vector3f stretch;
};

std::vector<BoneStretch> boneStretches(std::span<const BoneMotion> motions) {
  std::vector<BoneStretch> out(motions.size());
  for (std::size_t b = 0; b < motions.size(); ++b) {
    out[b] = {motions[b].stretchAxis, motions[b].stretchStart.dot(motions[b].stretchAxis),
              motions[b].stretch};
  }
  return out;
}

// How far a point of a bone with weight `w` moves along the bone beyond its rigid motion.
Eigen::Vector3f stretchShift(const BoneStretch& s, float w, const Eigen::Vector3f& p) {
  const float u = std::clamp(p.dot(s.axis) - s.offset, 0.0F, 1.0F);
  return (w * (u - 0.5F)) * s.stretch;
}

template <bool kStretch>
void skinLinear(const SkinnedPoints& points, std::span<const BoneMotion> motions) {
  std::vector<Eigen::Matrix3f> rotations(motions.size());
  for (std::size_t b = 0; b < motions.size(); ++b)
    rotations[b] = motions[b].rotation.toRotationMatrix();
  const std::vector<BoneStretch> stretches =
      kStretch ? boneStretches(motions) : std::vector<BoneStretch>();
#pragma omp parallel for schedule(static) if (points.count > 8192)
  for (std::int64_t k = 0; k < points.count; ++k) {
    const std::size_t i = points.source(k);
    const PointInfluence& influence = points.influences[i];
    const Eigen::Vector3f p(points.xs[i], points.ys[i], points.zs[i]);
    Eigen::Matrix3f rotation = Eigen::Matrix3f::Zero();
    Eigen::Vector3f translation = Eigen::Vector3f::Zero();
    for (int n = 0; n < kMaxBoneInfluences; ++n) {
      const float w = influence.weight(n);
      if (w == 0.0F) continue;
      const std::size_t b = influence.bones[static_cast<std::size_t>(n)];
      rotation += w * rotations[b];
      translation += w * motions[b].translation;
      if constexpr (kStretch) translation += stretchShift(stretches[b], w, p);
    }
    points.target[k] = rotation * p + translation;
  }
}

template <bool kStretch>
void skinDualQuaternion(const SkinnedPoints& points, std::span<const BoneMotion> motions) {
  std::vector<DualQuaternion> dual(motions.size());
  for (std::size_t b = 0; b < motions.size(); ++b)
    dual[b] = toDualQuaternion(motions[b]);
  const std::vector<BoneStretch> stretches =
      kStretch ? boneStretches(motions) : std::vector<BoneStretch>();
#pragma omp parallel for schedule(static) if (points.count > 8192)
  for (std::int64_t k = 0; k < points.count; ++k) {
    const std::size_t i = points.source(k);
    const PointInfluence& influence = points.influences[i];
    const Eigen::Vector3f p(points.xs[i], points.ys[i], points.zs[i]);
    const DualQuaternion& pivot = dual[influence.bones[0]];
    Eigen::Vector4f real = Eigen::Vector4f::Zero(), dualPart = Eigen::Vector4f::Zero();
    for (int n = 0; n < kMaxBoneInfluences; ++n) {
      const float w = influence.weight(n);
      if (w == 0.0F) continue;
      const DualQuaternion& q = dual[influence.bones[static_cast<std::size_t>(n)]];
      // q and -q are one rotation: blend each in the pivot's hemisphere (shortest path).
      const float signedWeight = q.real.dot(pivot.real) < 0.0F ? -w : w;
      real += signedWeight * q.real;
      dualPart += signedWeight * q.dual;
    }
    const float norm = real.norm();
    real /= norm;
    dualPart /= norm;
    const Eigen::Quaternionf rotation(real.w(), real.x(), real.y(), real.z());
    const Eigen::Vector3f r = real.head<3>(), d = dualPart.head<3>();
    Eigen::Vector3f translation = 2.0F * (real.w() * d - dualPart.w() * r + r.cross(d));
    if constexpr (kStretch) {
      for (int n = 0; n < kMaxBoneInfluences; ++n) {
        const float w = influence.weight(n);
        if (w != 0.0F)
          translation +=
              stretchShift(stretches[influence.bones[static_cast<std::size_t>(n)]], w, p);
      }
    }
    points.target[k] = rotation * p + translation;
  }
}

}  // namespace

const char* toString(SkinningMethod method) {
  return method == SkinningMethod::Linear ? "linear" : "dqs";
}

std::optional<SkinningMethod> skinningMethodFromString(std::string_view text) {
  if (text == "linear" || text == "lbs") return SkinningMethod::Linear;
  if (text == "dqs" || text == "dual-quaternion") return SkinningMethod::DualQuaternion;
  return std::nullopt;
}

const char* toString(FrameBinding status) {
  switch (status) {
    case FrameBinding::Bound:
      return "bound";
    case FrameBinding::NoPoints:
      return "no person points";
    case FrameBinding::NoSkeleton:
      return "no skeleton (a joint without a position)";
    case FrameBinding::Unbindable:
      return "no point near the skeleton";
  }
  return "bound";
}

Status CloudBindingOptions::validate() const {
  if (influences < 1 || influences > kMaxBoneInfluences) {
    return Status(StatusCode::InvalidArgument, "bone influences must be 1 to 4");
  }
  if (!(falloffMetres > 0.0 && falloffMetres <= 1.0)) {
    return Status(StatusCode::InvalidArgument, "skinning falloff must be in (0, 1] m");
  }
  if (!(maxBoneDistanceMetres > 0.0 && maxBoneDistanceMetres <= 2.0)) {
    return Status(StatusCode::InvalidArgument, "maximum bone distance must be in (0, 2] m");
  }
  return Status::ok();
}

std::string CloudBindingOptions::key() const {
  return "influences=" + std::to_string(influences) + ";falloff=" + shortestText(falloffMetres) +
         ";max-distance=" + shortestText(maxBoneDistanceMetres);
}

std::span<const PointInfluence> CloudBinding::influences(std::int64_t frame) const {
  const auto begin = offsets_[static_cast<std::size_t>(frame)];
  const auto end = offsets_[static_cast<std::size_t>(frame) + 1];
  return {influences_.data() + begin, static_cast<std::size_t>(end - begin)};
}

std::int64_t CloudBinding::droppedPoints() const {
  std::int64_t total = 0;
  for (const std::int64_t d : dropped_)
    total += d;
  return total;
}

std::int64_t CloudBinding::boundFrames() const {
  return std::count(statuses_.begin(), statuses_.end(), FrameBinding::Bound);
}

bool skeletonCanPose(const SkeletonTrack& track, std::int64_t frame) {
  const auto positions = track.positions(frame);
  const auto states = track.states(frame);
  for (const auto& [child, parent] : track.jointSet().bones()) {
    for (const int j : {child, parent}) {
      if (states[static_cast<std::size_t>(j)] == TrackingState::NotTracked ||
          !positions[static_cast<std::size_t>(j)].allFinite()) {
        return false;
      }
    }
  }
  return true;
}

Result<CloudBinding> bindCloudSequence(const PersonCloudSequence& clouds,
                                       const SkeletonTrack& skeleton,
                                       const CloudBindingOptions& options,
                                       const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (clouds.frameCount() != skeleton.frameCount()) {
    return Status(StatusCode::InvalidArgument, "the person clouds have " +
                                                   std::to_string(clouds.frameCount()) +
                                                   " frames, the skeleton '" + skeleton.name() +
                                                   "' " + std::to_string(skeleton.frameCount()));
  }
  const auto bones = skeleton.jointSet().bones();
  if (bones.empty() || bones.size() >= PointInfluence::kDroppedPoint) {
    return Status(StatusCode::InvalidArgument, "joint set '" + skeleton.jointSet().name() +
                                                   "' has " + std::to_string(bones.size()) +
                                                   " bones; skinning needs 1 to 254");
  }
  CloudBinding binding;
  const std::int64_t frames = clouds.frameCount();
  binding.statuses_.assign(static_cast<std::size_t>(frames), FrameBinding::Bound);
  binding.dropped_.assign(static_cast<std::size_t>(frames), 0);
  binding.offsets_.resize(static_cast<std::size_t>(frames) + 1);
  for (std::int64_t f = 0; f < frames; ++f) {
    binding.offsets_[static_cast<std::size_t>(f) + 1] =
        binding.offsets_[static_cast<std::size_t>(f)] + clouds.pointCount(f);
  }
  binding.influences_.resize(clouds.pointCount());
  binding.key_ = cloudBindingKey(clouds, skeleton, options);

  std::int64_t done = 0;
  bool cancelled = false;
#pragma omp parallel for schedule(dynamic, 8)
  for (std::int64_t f = 0; f < frames; ++f) {
    if (cancelled) continue;
    const auto slot = static_cast<std::size_t>(f);
    const auto xs = clouds.xs(f), ys = clouds.ys(f), zs = clouds.zs(f);
    if (clouds.outcome(f) != FrameSegmentation::Ok || xs.empty()) {
      binding.statuses_[slot] = FrameBinding::NoPoints;
      binding.dropped_[slot] = static_cast<std::int64_t>(xs.size());
    } else if (!skeletonCanPose(skeleton, f)) {
      binding.statuses_[slot] = FrameBinding::NoSkeleton;
      binding.dropped_[slot] = static_cast<std::int64_t>(xs.size());
    } else {
      const auto positions = skeleton.positions(f);
      std::vector<Segment> segments(bones.size());
      for (std::size_t b = 0; b < bones.size(); ++b) {
        const Eigen::Vector3f& start = positions[static_cast<std::size_t>(bones[b].second)];
        const Eigen::Vector3f axis = positions[static_cast<std::size_t>(bones[b].first)] - start;
        const float lengthSquared = axis.squaredNorm();
        segments[b] = {start, axis, lengthSquared > 1e-12F ? 1.0F / lengthSquared : 0.0F};
      }
      std::vector<float> distances(bones.size());
      PointInfluence* out = binding.influences_.data() + binding.offsets_[slot];
      std::int64_t dropped = 0;
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const Eigen::Vector3f p(xs[i], ys[i], zs[i]);
        for (std::size_t b = 0; b < segments.size(); ++b)
          distances[b] = distanceToSegment(segments[b], p);
        out[i] = influenceFrom(distances, options);
        if (out[i].dropped()) ++dropped;
      }
      binding.dropped_[slot] = dropped;
      if (dropped == static_cast<std::int64_t>(xs.size()))
        binding.statuses_[slot] = FrameBinding::Unbindable;
    }
#pragma omp critical(segue_cloud_binding_progress)
    {
      ++done;
      if (progress.cancelled()) cancelled = true;
      if (done % 32 == 0 || done == frames) {
        progress.report(static_cast<double>(done) / static_cast<double>(frames),
                        "binding points to the skeleton");
      }
    }
  }
  if (cancelled) return Status(StatusCode::Cancelled, "binding cancelled");
  return binding;
}

std::string cloudBindingKey(const PersonCloudSequence& clouds, const SkeletonTrack& skeleton,
                            const CloudBindingOptions& options) {
  // The skeleton's content: every position and state (a re-estimated track that changed makes
  // another binding).
  std::uint64_t hash = stableHash(skeleton.jointSet().name());
  const auto& positions = skeleton.allPositions();
  hash = stableHash(std::string_view(reinterpret_cast<const char*>(positions.data()),
                                     positions.size() * sizeof(Eigen::Vector3f)),
                    hash);
  for (std::int64_t f = 0; f < skeleton.frameCount(); ++f) {
    const auto states = skeleton.states(f);
    hash = stableHash(std::string_view(reinterpret_cast<const char*>(states.data()), states.size()),
                      hash);
  }
  char text[40];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(hash));
  return options.key() + ";skeleton=" + text + ";clouds=" + clouds.key();
}

std::filesystem::path cloudBindingCachePath(const std::filesystem::path& captureFolder,
                                            const std::string& key) {
  return captureCacheFile("cloud-bindings", captureFolder, key);
}

Status writeCloudBinding(const CloudBinding& binding, const std::filesystem::path& file) {
  std::ostringstream head(std::ios::binary);
  head.write(kMagic, sizeof(kMagic));
  put(head, kCloudBindingFileVersion);
  put(head, static_cast<std::uint32_t>(binding.key_.size()));
  head.write(binding.key_.data(), static_cast<std::streamsize>(binding.key_.size()));
  put(head, static_cast<std::uint64_t>(binding.frameCount()));
  put(head, static_cast<std::uint64_t>(binding.influences_.size()));
  for (std::int64_t f = 0; f < binding.frameCount(); ++f) {
    put(head, static_cast<std::uint8_t>(binding.status(f)));
    put(head, static_cast<std::uint32_t>(binding.influences(f).size()));
    put(head, binding.droppedPoints(f));
  }
  AtomicFileWriter out(file);
  Status written = out.append(head.view());
  if (written) {
    written = out.append(std::string_view(reinterpret_cast<const char*>(binding.influences_.data()),
                                          binding.influences_.size() * kBytesPerPoint));
  }
  if (written) written = out.commit();
  if (!written) {
    return Status(written.code(), "cannot write the cloud-binding cache: " + written.message(),
                  Location{.file = file.string()});
  }
  return Status::ok();
}

Result<CloudBinding> readCloudBinding(const std::filesystem::path& file) {
  const Location where{.file = file.string()};
  std::error_code error;
  const auto length = std::filesystem::file_size(file, error);
  if (error) return Status(StatusCode::NotFound, "no cloud-binding cache", where);
  std::ifstream in(file, std::ios::binary);
  if (!in) return Status(StatusCode::IoError, "cannot open the cloud-binding cache", where);
  const auto truncated = [&](const std::string& what) {
    return Status(StatusCode::Truncated, "file ends inside " + what, where);
  };
  char magic[8];
  if (length < kFixedHeader || !in.read(magic, sizeof(magic))) return truncated("the header");
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    return Status(StatusCode::Malformed, "not a cloud-binding cache (expected 'SEGUECBD')", where);
  }
  std::uint32_t version = 0, keyBytes = 0;
  get(in, version);
  get(in, keyBytes);
  if (version != kCloudBindingFileVersion) {
    return Status(StatusCode::Unsupported,
                  "cloud-binding cache version " + std::to_string(version) + ", expected " +
                      std::to_string(kCloudBindingFileVersion),
                  where);
  }
  if (keyBytes > kMaxKeyBytes || kFixedHeader + keyBytes + 16 > length) return truncated("the key");
  CloudBinding binding;
  binding.key_.resize(keyBytes);
  in.read(binding.key_.data(), keyBytes);
  std::uint64_t frames = 0, points = 0;
  if (!get(in, frames) || !get(in, points)) return truncated("the counts");
  const std::uint64_t body = length - (kFixedHeader + keyBytes + 16);
  // Exact size check before any allocation.
  if (frames > body / kBytesPerFrame || points > body / kBytesPerPoint ||
      frames * kBytesPerFrame + points * kBytesPerPoint != body) {
    return Status(StatusCode::Malformed,
                  "counts (" + std::to_string(frames) + " frames, " + std::to_string(points) +
                      " points) do not match the file's length of " + std::to_string(length) +
                      " bytes",
                  where);
  }
  binding.statuses_.resize(frames);
  binding.dropped_.resize(frames);
  binding.offsets_.assign(1, 0);
  binding.offsets_.reserve(frames + 1);
  for (std::uint64_t f = 0; f < frames; ++f) {
    std::uint8_t status = 0;
    std::uint32_t count = 0;
    std::int64_t dropped = 0;
    if (!get(in, status) || !get(in, count) || !get(in, dropped)) return truncated("the frames");
    if (status > static_cast<std::uint8_t>(FrameBinding::Unbindable) || dropped < 0 ||
        static_cast<std::uint64_t>(dropped) > count) {
      return Status(StatusCode::Malformed, "bad frame record",
                    Location{.file = file.string(), .frame = static_cast<std::int64_t>(f)});
    }
    binding.statuses_[f] = static_cast<FrameBinding>(status);
    binding.dropped_[f] = dropped;
    binding.offsets_.push_back(binding.offsets_.back() + count);
  }
  if (binding.offsets_.back() != points) {
    return Status(StatusCode::Malformed,
                  "per-frame point counts add up to " + std::to_string(binding.offsets_.back()) +
                      ", the header says " + std::to_string(points),
                  where);
  }
  binding.influences_.resize(points);
  if (!in.read(reinterpret_cast<char*>(binding.influences_.data()),
               static_cast<std::streamsize>(points * kBytesPerPoint))) {
    return truncated("the influences");
  }
  return binding;
}

Result<CloudBinding> loadOrBindCloudSequence(const PersonCloudSequence& clouds,
                                             const SkeletonTrack& skeleton,
                                             const CloudBindingOptions& options,
                                             const std::filesystem::path& cacheFile,
                                             const ProgressReporter& progress, bool* fromCache) {
  if (fromCache != nullptr) *fromCache = false;
  const std::string key = cloudBindingKey(clouds, skeleton, options);
  if (!cacheFile.empty()) {
    auto cached = readCloudBinding(cacheFile);
    if (cached && cached->key() == key && cached->frameCount() == clouds.frameCount()) {
      bool matches = true;
      for (std::int64_t f = 0; f < clouds.frameCount() && matches; ++f)
        matches = cached->influences(f).size() == clouds.pointCount(f);
      if (matches) {
        if (fromCache != nullptr) *fromCache = true;
        return cached;
      }
    }
  }
  auto bound = bindCloudSequence(clouds, skeleton, options, progress);
  if (!bound) return bound;
  if (!cacheFile.empty()) {
    std::error_code error;
    std::filesystem::create_directories(cacheFile.parent_path(), error);
    if (!error && writeCloudBinding(*bound, cacheFile)) {
      pruneCacheFolder(cacheFile.parent_path(), kDefaultCacheBytes);
    }
  }
  return bound;
}

void boneMotions(const JointSet& joints, std::span<const Eigen::Vector3f> from,
                 std::span<const Eigen::Vector3f> to, std::vector<BoneMotion>& out,
                 bool stretchBones) {
  static constexpr Anatomy kTrunk[] = {
      Anatomy::Pelvis,       Anatomy::SpineMid,      Anatomy::SpineShoulder, Anatomy::Neck,
      Anatomy::ShoulderLeft, Anatomy::ShoulderRight, Anatomy::HipLeft,       Anatomy::HipRight};
  // The trunk's best-fit rotation (Kabsch) over whichever of its joints the set has.
  Eigen::Vector3f fromMean = Eigen::Vector3f::Zero(), toMean = Eigen::Vector3f::Zero();
  std::array<int, std::size(kTrunk)> trunk{};
  int trunkCount = 0;
  for (const Anatomy a : kTrunk) {
    if (const auto j = joints.indexOf(a)) {
      trunk[static_cast<std::size_t>(trunkCount++)] = *j;
      fromMean += from[static_cast<std::size_t>(*j)];
      toMean += to[static_cast<std::size_t>(*j)];
    }
  }
  Eigen::Matrix3f trunkRotation = Eigen::Matrix3f::Identity();
  if (trunkCount >= 3) {
    fromMean /= static_cast<float>(trunkCount);
    toMean /= static_cast<float>(trunkCount);
    Eigen::Matrix3f covariance = Eigen::Matrix3f::Zero();
    for (int i = 0; i < trunkCount; ++i) {
      const auto j = static_cast<std::size_t>(trunk[static_cast<std::size_t>(i)]);
      covariance += (from[j] - fromMean) * (to[j] - toMean).transpose();
    }
    const Eigen::JacobiSVD<Eigen::Matrix3f> svd(covariance,
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3f flip = Eigen::Matrix3f::Identity();
    flip(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0F ? -1.0F : 1.0F;
    trunkRotation = svd.matrixV() * flip * svd.matrixU().transpose();
  }
  const Eigen::Quaternionf trunkQuaternion(trunkRotation);
  const auto inTrunk = [&](int joint) {
    return std::find(trunk.begin(), trunk.begin() + trunkCount, joint) !=
           trunk.begin() + trunkCount;
  };
  const auto bones = joints.bones();
  out.resize(bones.size());
  for (std::size_t b = 0; b < bones.size(); ++b) {
    const auto child = static_cast<std::size_t>(bones[b].first);
    const auto parent = static_cast<std::size_t>(bones[b].second);
    if (trunkCount >= 3 && inTrunk(bones[b].first) && inTrunk(bones[b].second)) {
      // A bone inside the trunk moves with the trunk as a whole: its own direction, over a
      // short bone, would turn the sensor's joint jitter into a swing of the whole chest.
      out[b] = {.rotation = trunkQuaternion, .translation = toMean - trunkQuaternion * fromMean};
      continue;
    }
    const Eigen::Vector3f fromAxis = trunkQuaternion * (from[child] - from[parent]);
    const Eigen::Vector3f toAxis = to[child] - to[parent];
    Eigen::Quaternionf rotation = trunkQuaternion;
    if (fromAxis.squaredNorm() > 1e-12F && toAxis.squaredNorm() > 1e-12F) {
      rotation =
          (Eigen::Quaternionf::FromTwoVectors(fromAxis, toAxis) * trunkQuaternion).normalized();
    }
    const Eigen::Vector3f fromMid = 0.5F * (from[child] + from[parent]);
    const Eigen::Vector3f toMid = 0.5F * (to[child] + to[parent]);
    out[b] = {.rotation = rotation, .translation = toMid - rotation * fromMid};
    const Eigen::Vector3f fromBone = from[child] - from[parent];
    const float fromLength = fromBone.norm(), toLength = toAxis.norm();
    if (stretchBones && fromLength > 1e-6F && toLength > 1e-6F) {
      // The midpoint already lands on the new midpoint: the ends need half the change each.
      out[b].stretchStart = from[parent];
      out[b].stretchAxis = fromBone / (fromLength * fromLength);
      out[b].stretch = (toLength - fromLength) / toLength * toAxis;
    }
  }
}

void skinPoints(std::span<const float> xs, std::span<const float> ys, std::span<const float> zs,
                std::span<const PointInfluence> influences, std::span<const BoneMotion> motions,
                SkinningMethod method, std::vector<Eigen::Vector3f>& out) {
  // Where each kept point goes in `out`.
  const std::size_t first = out.size();
  std::size_t kept = 0;
  for (const PointInfluence& influence : influences)
    kept += influence.dropped() ? 0 : 1;
  out.resize(first + kept);
  std::vector<std::uint32_t> slots;
  if (kept != influences.size()) {
    slots.reserve(kept);
    for (std::size_t i = 0; i < influences.size(); ++i) {
      if (!influences[i].dropped()) slots.push_back(static_cast<std::uint32_t>(i));
    }
  }
  const SkinnedPoints points{
      xs, ys, zs, influences, slots, out.data() + first, static_cast<std::int64_t>(kept)};
  // Rigid motions take the kernels without the stretch term, so they cost what they did.
  const bool stretching = std::any_of(motions.begin(), motions.end(), [](const BoneMotion& m) {
    return m.stretch != Eigen::Vector3f::Zero();
  });
  if (method == SkinningMethod::Linear) {
    if (stretching) {
      skinLinear<true>(points, motions);
    } else {
      skinLinear<false>(points, motions);
    }
  } else if (stretching) {
    skinDualQuaternion<true>(points, motions);
  } else {
    skinDualQuaternion<false>(points, motions);
  }
}

}  // namespace segue
