#include "segue/capture/Capture.h"

#include <cassert>
#include <cmath>
#include <list>
#include <mutex>
#include <unordered_map>

#include "segue/util/NumberText.h"

namespace segue {

struct DepthFrameCache::State {
  using Entry = std::pair<std::int64_t, std::shared_ptr<const DepthFrame>>;
  mutable std::mutex mutex;
  mutable std::list<Entry> recency;  // front = most recently used
  std::unordered_map<std::int64_t, std::list<Entry>::iterator> index;
  std::size_t bytes = 0;
};

DepthFrameCache::DepthFrameCache(std::size_t budgetBytes)
    : budgetBytes_(budgetBytes), state_(std::make_unique<State>()) {}
DepthFrameCache::~DepthFrameCache() = default;

std::shared_ptr<const DepthFrame> DepthFrameCache::find(std::int64_t frame) const {
  std::lock_guard lock(state_->mutex);
  const auto it = state_->index.find(frame);
  if (it == state_->index.end()) return nullptr;
  state_->recency.splice(state_->recency.begin(), state_->recency, it->second);
  return it->second->second;
}

void DepthFrameCache::insert(std::int64_t frame, std::shared_ptr<const DepthFrame> depth) {
  std::lock_guard lock(state_->mutex);
  if (state_->index.count(frame) != 0) return;
  const std::size_t size = depth->byteSize();
  state_->recency.emplace_front(frame, std::move(depth));
  state_->index[frame] = state_->recency.begin();
  state_->bytes += size;
  // Keep at least the frame just inserted, even when one frame exceeds the budget.
  while (state_->bytes > budgetBytes_ && state_->recency.size() > 1) {
    const auto& oldest = state_->recency.back();
    state_->bytes -= oldest.second->byteSize();
    state_->index.erase(oldest.first);
    state_->recency.pop_back();
  }
}

void DepthFrameCache::clear() {
  std::lock_guard lock(state_->mutex);
  state_->recency.clear();
  state_->index.clear();
  state_->bytes = 0;
}

std::size_t DepthFrameCache::bytesHeld() const {
  std::lock_guard lock(state_->mutex);
  return state_->bytes;
}

std::size_t DepthFrameCache::framesHeld() const {
  std::lock_guard lock(state_->mutex);
  return state_->recency.size();
}

Capture::Capture(std::string name, double fps) : name_(std::move(name)), fps_(fps) {}
Capture::Capture(Capture&&) noexcept = default;
Capture& Capture::operator=(Capture&&) noexcept = default;
Capture::~Capture() = default;

std::int64_t Capture::frameCount() const {
  std::int64_t frames = depth_ ? depth_->frameCount() : 0;
  if (colour_) frames = std::max(frames, colour_->frameCount());
  for (const auto& t : tracks_)
    frames = std::max(frames, t.frameCount());
  return frames;
}

const SkeletonTrack* Capture::track(TrackRole role) const {
  for (const auto& t : tracks_) {
    if (t.role() == role) return &t;
  }
  return nullptr;
}

SkeletonTrack* Capture::track(TrackRole role) {
  for (auto& t : tracks_) {
    if (t.role() == role) return &t;
  }
  return nullptr;
}

const SkeletonTrack* Capture::track(std::string_view name) const {
  for (const auto& t : tracks_) {
    if (t.name() == name) return &t;
  }
  return nullptr;
}

void Capture::setDepthSource(std::shared_ptr<const DepthSource> source, std::size_t cacheBytes) {
  depth_ = std::move(source);
  cache_ = depth_ ? std::make_unique<DepthFrameCache>(cacheBytes) : nullptr;
}

std::optional<Intrinsics> Capture::intrinsics() const {
  if (!depth_) return std::nullopt;
  return depth_->intrinsics();
}

Result<std::shared_ptr<const DepthFrame>> Capture::depthFrame(std::int64_t frame) const {
  if (!depth_) {
    return Status(StatusCode::NotFound, "capture '" + name_ + "' has no depth stream");
  }
  if (frame < 0 || frame >= depth_->frameCount()) {
    return Status(StatusCode::InvalidArgument,
                  "frame " + std::to_string(frame) + " is outside 0.." +
                      std::to_string(depth_->frameCount() - 1) + " of capture '" + name_ + "'");
  }
  if (auto cached = cache_->find(frame)) return cached;
  auto read = depth_->read(frame);
  if (!read) return read.status();
  auto shared = std::make_shared<const DepthFrame>(std::move(read).value());
  cache_->insert(frame, shared);
  return shared;
}

Result<ColourFrame> Capture::colourFrame(std::int64_t frame) const {
  if (!colour_) {
    return Status(StatusCode::NotFound, "capture '" + name_ + "' has no colour stream");
  }
  if (frame < 0 || frame >= colour_->frameCount()) {
    return Status(StatusCode::InvalidArgument,
                  "frame " + std::to_string(frame) + " is outside 0.." +
                      std::to_string(colour_->frameCount() - 1) + " of capture '" + name_ + "'");
  }
  return colour_->read(frame);
}

Status Capture::validate() const {
  if (!plausibleFrameRate(fps_)) {
    return Status(StatusCode::Malformed, "fps must lie in (0, " + shortestText(kMaxFrameRate) +
                                             "], found " + shortestText(fps_));
  }
  const std::int64_t frames = frameCount();
  for (const auto& t : tracks_) {
    if (t.frameCount() != frames) {
      return Status(StatusCode::Malformed,
                    "track '" + t.name() + "' has " + std::to_string(t.frameCount()) +
                        " frames but the capture has " + std::to_string(frames));
    }
    SEGUE_RETURN_IF_ERROR(t.validate());
  }
  if (depth_ && depth_->frameCount() != frames) {
    return Status(StatusCode::Malformed,
                  "depth stream has " + std::to_string(depth_->frameCount()) +
                      " frames but the capture has " + std::to_string(frames));
  }
  if (colour_) {
    if (colour_->frameCount() != frames) {
      return Status(StatusCode::Malformed,
                    "colour stream has " + std::to_string(colour_->frameCount()) +
                        " frames but the capture has " + std::to_string(frames));
    }
    if (colour_->width() <= 0 || colour_->height() <= 0) {
      return Status(StatusCode::Malformed, "colour stream has no image size");
    }
  }
  return Status::ok();
}

InMemoryDepthSource::InMemoryDepthSource(Intrinsics intrinsics, std::vector<DepthFrame> frames)
    : intrinsics_(intrinsics), frames_(std::move(frames)) {}

Result<DepthFrame> InMemoryDepthSource::read(std::int64_t frame) const {
  if (frame < 0 || frame >= frameCount()) {
    return Status(StatusCode::InvalidArgument, "frame " + std::to_string(frame) + " out of range");
  }
  return frames_[static_cast<std::size_t>(frame)];
}

ColourFrame::ColourFrame(int width, int height, std::vector<std::uint8_t> rgb)
    : width_(width), height_(height), rgb_(std::move(rgb)) {
  assert(width >= 0 && height >= 0 &&
         rgb_.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3U);
}

ColourFrame::ColourFrame(int width, int height)
    : ColourFrame(width, height,
                  std::vector<std::uint8_t>(static_cast<std::size_t>(std::max(width, 0)) *
                                            static_cast<std::size_t>(std::max(height, 0)) * 3U)) {}

const std::uint8_t* ColourFrame::pixelRegisteredTo(int u, int v, int depthWidth,
                                                   int depthHeight) const {
  // Whole numbers: floor((u + 0.5) * w / dw) == (2u + 1) * w / (2 dw).
  const auto scaled = [](int index, int size, int depthSize) {
    return static_cast<int>((2 * std::int64_t{index} + 1) * size / (2 * std::int64_t{depthSize}));
  };
  return pixel(scaled(u, width_, depthWidth), scaled(v, height_, depthHeight));
}

InMemoryColourSource::InMemoryColourSource(std::vector<ColourFrame> frames)
    : frames_(std::move(frames)) {
  for ([[maybe_unused]] const ColourFrame& frame : frames_) {
    assert(frame.width() == width() && frame.height() == height());
  }
}

Result<ColourFrame> InMemoryColourSource::read(std::int64_t frame) const {
  if (frame < 0 || frame >= frameCount()) {
    return Status(StatusCode::InvalidArgument, "frame " + std::to_string(frame) + " out of range");
  }
  return frames_[static_cast<std::size_t>(frame)];
}

}  // namespace segue
