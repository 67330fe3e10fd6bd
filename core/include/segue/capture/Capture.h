#pragma once
// One recorded motion: skeleton tracks held in memory, depth frames read lazily through a
// bounded cache so that a capture longer than memory opens and seeks in constant memory.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "segue/capture/ColourFrame.h"
#include "segue/capture/DepthFrame.h"
#include "segue/capture/SkeletonTrack.h"
#include "segue/util/Status.h"

namespace segue {

// Where depth frames come from (a folder of PNGs, an ONI file, a renderer). read() is called
// from several threads at once and must be safe for that.
class DepthSource {
 public:
  virtual ~DepthSource() = default;
  virtual std::int64_t frameCount() const = 0;
  virtual Intrinsics intrinsics() const = 0;
  virtual Result<DepthFrame> read(std::int64_t frame) const = 0;
  // For messages: "depth/ of captures/stretching_arms".
  virtual std::string describe() const = 0;
};

// Least-recently-used frames up to a byte budget; thread-safe.
class DepthFrameCache {
 public:
  explicit DepthFrameCache(std::size_t budgetBytes);
  ~DepthFrameCache();
  DepthFrameCache(const DepthFrameCache&) = delete;
  DepthFrameCache& operator=(const DepthFrameCache&) = delete;

  std::shared_ptr<const DepthFrame> find(std::int64_t frame) const;
  void insert(std::int64_t frame, std::shared_ptr<const DepthFrame> depth);
  void clear();
  std::size_t bytesHeld() const;
  std::size_t framesHeld() const;
  std::size_t budgetBytes() const { return budgetBytes_; }

 private:
  struct State;
  std::size_t budgetBytes_;
  std::unique_ptr<State> state_;
};

// A labelled moment (an MSRC-12 tag, a user bookmark).
struct FrameMarker {
  std::int64_t frame = 0;
  std::string label;
  bool operator==(const FrameMarker&) const = default;
};

// A labelled frame range, inclusive (a UTKinect action).
struct FrameSegment {
  std::int64_t first = 0;
  std::int64_t last = 0;
  std::string label;
  bool operator==(const FrameSegment&) const = default;
};

// No depth camera or skeleton tracker records faster than this; a file giving a higher rate (or
// a shorter frame time) is broken, and sizes derived from it (loop periods in frames, walk
// lengths) would not fit in memory.
inline constexpr double kMaxFrameRate = 10000.0;

// A frame rate a capture can have: positive, finite and at most kMaxFrameRate.
inline bool plausibleFrameRate(double fps) {
  return fps > 0.0 && fps <= kMaxFrameRate;
}

class Capture {
 public:
  static constexpr std::size_t kDefaultCacheBytes = 256U << 20U;  // ~400 VGA frames

  Capture(std::string name, double fps);
  Capture(Capture&&) noexcept;
  Capture& operator=(Capture&&) noexcept;
  ~Capture();

  const std::string& name() const { return name_; }
  void setName(std::string name) { name_ = std::move(name); }
  double fps() const { return fps_; }
  // Frames of the capture: the longest of its streams.
  std::int64_t frameCount() const;
  double durationSeconds() const { return static_cast<double>(frameCount()) / fps_; }

  // Where it was read from, when it was (empty for captures made in memory).
  const std::filesystem::path& sourcePath() const { return sourcePath_; }
  void setSourcePath(std::filesystem::path path) { sourcePath_ = std::move(path); }

  // --- skeleton tracks
  const std::vector<SkeletonTrack>& tracks() const { return tracks_; }
  std::vector<SkeletonTrack>& tracks() { return tracks_; }
  void addTrack(SkeletonTrack track) { tracks_.push_back(std::move(track)); }
  const SkeletonTrack* track(TrackRole role) const;
  const SkeletonTrack* track(std::string_view name) const;
  SkeletonTrack* track(TrackRole role);

  // --- depth stream
  bool hasDepth() const { return depth_ != nullptr; }
  const DepthSource* depthSource() const { return depth_.get(); }
  const std::shared_ptr<const DepthSource>& sharedDepthSource() const { return depth_; }
  void setDepthSource(std::shared_ptr<const DepthSource> source,
                      std::size_t cacheBytes = kDefaultCacheBytes);
  std::optional<Intrinsics> intrinsics() const;
  // The frame, from the cache or read from the source (and cached).
  Result<std::shared_ptr<const DepthFrame>> depthFrame(std::int64_t frame) const;
  const DepthFrameCache* cache() const { return cache_.get(); }

  // --- colour stream (optional; one image per frame, its own size)
  bool hasColour() const { return colour_ != nullptr; }
  const ColourSource* colourSource() const { return colour_.get(); }
  const std::shared_ptr<const ColourSource>& sharedColourSource() const { return colour_; }
  // `registeredToDepth`: colour pixel ColourFrame::pixelRegisteredTo(u, v, ...) sees what depth
  // pixel (u, v) sees, because the device registered the streams while recording or the
  // capture was rendered so. Only then can
  // a cloud take its colours from the image; a Kinect's two cameras otherwise sit 2.5 cm apart.
  void setColourSource(std::shared_ptr<const ColourSource> source, bool registeredToDepth = false) {
    colour_ = std::move(source);
    colourRegistered_ = colour_ != nullptr && registeredToDepth;
  }
  bool colourRegisteredToDepth() const { return colourRegistered_; }
  // Read from the source each time: colour is looked at, not computed on, so it is not cached.
  Result<ColourFrame> colourFrame(std::int64_t frame) const;

  // --- annotations
  std::vector<FrameMarker>& markers() { return markers_; }
  const std::vector<FrameMarker>& markers() const { return markers_; }
  std::vector<FrameSegment>& segments() { return segments_; }
  const std::vector<FrameSegment>& segments() const { return segments_; }

  // --- what the reader assumed where the file did not say (a default camera, frames it left
  // out), shown by `segue info` and said when a capture is imported; not written to files.
  const std::vector<std::string>& notes() const { return notes_; }
  void addNote(std::string note) { notes_.push_back(std::move(note)); }

  // Streams agree in frame count, tracks valid, fps plausible (plausibleFrameRate).
  Status validate() const;

 private:
  std::string name_;
  double fps_;
  std::filesystem::path sourcePath_;
  std::vector<SkeletonTrack> tracks_;
  std::shared_ptr<const DepthSource> depth_;
  std::unique_ptr<DepthFrameCache> cache_;
  std::shared_ptr<const ColourSource> colour_;
  bool colourRegistered_ = false;
  std::vector<FrameMarker> markers_;
  std::vector<FrameSegment> segments_;
  std::vector<std::string> notes_;
};

// Depth frames held in memory (small captures, tests, freshly synthesised data).
class InMemoryDepthSource final : public DepthSource {
 public:
  InMemoryDepthSource(Intrinsics intrinsics, std::vector<DepthFrame> frames);
  std::int64_t frameCount() const override { return static_cast<std::int64_t>(frames_.size()); }
  Intrinsics intrinsics() const override { return intrinsics_; }
  Result<DepthFrame> read(std::int64_t frame) const override;
  std::string describe() const override { return "depth frames in memory"; }

 private:
  Intrinsics intrinsics_;
  std::vector<DepthFrame> frames_;
};

}  // namespace segue
