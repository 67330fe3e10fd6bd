#include "segue/corpus/MotionSearch.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>
#include <tuple>

#include "ByteIo.h"
#include "segue/analysis/SimilarityMatrix.h"
#include "segue/util/AtomicFile.h"
#include "segue/util/CacheFolder.h"

namespace segue {
namespace {

constexpr char kMagic[8] = {'S', 'E', 'G', 'S', 'I', 'D', 'X', '1'};

// Appends to the file and to its running checksum at once.
class HashedWriter {
 public:
  explicit HashedWriter(AtomicFileWriter& out) : out_(out) {}
  Status bytes(const void* data, std::size_t size) {
    const std::string_view view(static_cast<const char*>(data), size);
    hash_ = stableHash(view, hash_);
    return out_.append(view);
  }
  template <typename T>
  Status value(T v) {
    return bytes(&v, sizeof(T));
  }
  Status text(const std::string& s) {
    SEGUE_RETURN_IF_ERROR(value(static_cast<std::uint32_t>(s.size())));
    return bytes(s.data(), s.size());
  }
  std::uint64_t hash() const { return hash_; }

 private:
  AtomicFileWriter& out_;
  std::uint64_t hash_ = kStableHashStart;
};

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names)
    text += (text.empty() ? "" : ",") + name;
  return text;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ','))
    parts.push_back(part);
  return parts;
}

// The best windows of one clip: lowest first, each at least `separation` frames from a better
// one, at most `count`.
std::vector<MotionMatch> bestWindows(const std::vector<float>& costs, int clip, int window,
                                     std::int64_t separation, int count) {
  std::vector<std::int64_t> order;
  for (std::int64_t q = 0; q < static_cast<std::int64_t>(costs.size()); ++q) {
    if (!std::isnan(costs[static_cast<std::size_t>(q)])) order.push_back(q);
  }
  std::sort(order.begin(), order.end(), [&costs](std::int64_t x, std::int64_t y) {
    const float a = costs[static_cast<std::size_t>(x)];
    const float b = costs[static_cast<std::size_t>(y)];
    return a < b || (a == b && x < y);
  });
  std::vector<MotionMatch> kept;
  std::vector<std::int64_t> centres;
  for (const std::int64_t q : order) {
    if (static_cast<int>(kept.size()) == count) break;
    const bool apart = std::all_of(centres.begin(), centres.end(),
                                   [&](std::int64_t c) { return std::abs(c - q) >= separation; });
    if (!apart) continue;
    centres.push_back(q);
    kept.push_back({clip, q + 1 - window, q + window, costs[static_cast<std::size_t>(q)]});
  }
  return kept;
}

}  // namespace

std::int64_t MotionSearchIndex::frames() const {
  std::int64_t total = 0;
  for (const PoseFeatures& clip : clips)
    total += clip.frameCount();
  return total;
}

Status MotionSearchOptions::validate() const {
  if (count < 1 || count > 100000) {
    return Status(StatusCode::InvalidArgument,
                  "the number of matches must be in 1 .. 100000, got " + std::to_string(count));
  }
  if (!(separation >= 0.0 && separation <= 10.0)) {
    return Status(StatusCode::InvalidArgument, "the separation of matches must be in 0 .. 10");
  }
  return SimilarityOptions{.tileSize = tileSize}.validate();
}

Status writeMotionSearchIndex(const std::filesystem::path& file,
                              std::span<const PoseFeatures> clips, std::span<const double> fps) {
  if (clips.empty() || clips.size() != fps.size()) {
    return Status(StatusCode::InvalidArgument, "a search index needs clips and their rates",
                  Location{.file = file.string()});
  }
  AtomicFileWriter out(file);
  HashedWriter w(out);
  const FeatureSpec& spec = clips.front().spec();
  SEGUE_RETURN_IF_ERROR(w.bytes(kMagic, sizeof(kMagic)));
  SEGUE_RETURN_IF_ERROR(w.text(joined(spec.landmarkNames())));
  SEGUE_RETURN_IF_ERROR(w.text(toString(spec.frame)));
  SEGUE_RETURN_IF_ERROR(w.value(static_cast<std::uint32_t>(clips.size())));
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const PoseFeatures& clip = clips[c];
    const auto frames = static_cast<std::size_t>(clip.frameCount());
    SEGUE_RETURN_IF_ERROR(w.text(clip.name()));
    SEGUE_RETURN_IF_ERROR(w.value(fps[c]));
    SEGUE_RETURN_IF_ERROR(w.value(clip.frameCount()));
    std::vector<std::uint8_t> valid(frames);
    for (std::size_t f = 0; f < frames; ++f)
      valid[f] = clip.frameValid(static_cast<std::int64_t>(f)) ? 1 : 0;
    SEGUE_RETURN_IF_ERROR(w.bytes(valid.data(), valid.size()));
    SEGUE_RETURN_IF_ERROR(
        w.bytes(clip.coordinate(0, 0),
                frames * static_cast<std::size_t>(clip.featureCount()) * 3 * sizeof(float)));
  }
  const std::uint64_t checksum = w.hash();
  SEGUE_RETURN_IF_ERROR(
      out.append(std::string_view(reinterpret_cast<const char*>(&checksum), sizeof(checksum))));
  return out.commit();
}

Result<MotionSearchIndex> readMotionSearchIndex(const std::filesystem::path& file) {
  const Location where{.file = file.string()};
  auto read = detail::readFileBytes(file, "the search index");
  if (!read) return read.status();
  const std::string bytes = std::move(read).value();
  const auto damaged = [&where](const std::string& what) {
    return Status(StatusCode::Malformed, "search index " + what, where);
  };
  if (bytes.size() < sizeof(kMagic) + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return damaged("file: not a Segue search index (written by segue corpus)");
  }
  std::uint64_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + bytes.size() - sizeof(checksum), sizeof(checksum));
  const std::string_view body(bytes.data(), bytes.size() - sizeof(checksum));
  if (stableHash(body) != checksum) return damaged("checksum mismatch (damaged or cut short)");
  detail::ByteReader r(body.substr(sizeof(kMagic)));
  std::string landmarks;
  std::string frame;
  std::uint32_t clipCount = 0;
  if (!r.getString(landmarks) || !r.getString(frame) || !r.get(clipCount))
    return damaged("header cut short");
  auto spec = FeatureSpec::fromNames(split(landmarks), frame);
  if (!spec) return damaged("feature points: " + spec.status().message());
  MotionSearchIndex index;
  index.spec = *spec;
  const std::size_t perFrame = spec->joints.size() * 3 * sizeof(float) + 1;
  for (std::uint32_t c = 0; c < clipCount; ++c) {
    std::string name;
    double fps = 0.0;
    std::int64_t frames = 0;
    if (!r.getString(name) || !r.get(fps) || !r.get(frames) || frames <= 0 ||
        static_cast<std::uint64_t>(frames) > r.remaining() / perFrame) {
      return damaged("clip " + std::to_string(c) + " cut short");
    }
    std::vector<std::uint8_t> valid(static_cast<std::size_t>(frames));
    std::vector<float> coordinates(static_cast<std::size_t>(frames) * spec->joints.size() * 3);
    r.bytes(valid.data(), valid.size());
    r.bytes(coordinates.data(), coordinates.size() * sizeof(float));
    auto clip = PoseFeatures::fromCoordinates(name, *spec, frames, std::move(coordinates),
                                              std::move(valid));
    if (!clip) return damaged(clip.status().message());
    index.clips.push_back(std::move(clip).value());
    index.fps.push_back(fps);
  }
  if (r.remaining() != 0) return damaged("file: bytes after the last clip");
  return index;
}

Result<PoseFeatures> sliceFeatures(const PoseFeatures& clip, std::int64_t first,
                                   std::int64_t count) {
  if (first < 0 || count <= 0 || first + count > clip.frameCount()) {
    return Status(StatusCode::InvalidArgument, "frames " + std::to_string(first) + " .. " +
                                                   std::to_string(first + count - 1) +
                                                   " are not all in '" + clip.name() + "' (" +
                                                   std::to_string(clip.frameCount()) + " frames)");
  }
  const auto frames = static_cast<std::size_t>(count);
  const auto total = static_cast<std::size_t>(clip.frameCount());
  std::vector<float> coordinates(frames * static_cast<std::size_t>(clip.featureCount()) * 3);
  std::vector<std::uint8_t> valid(frames);
  for (std::size_t c = 0; c < static_cast<std::size_t>(clip.featureCount()) * 3; ++c) {
    const float* source = clip.coordinate(0, 0) + c * total + static_cast<std::size_t>(first);
    std::copy(source, source + frames,
              coordinates.begin() + static_cast<std::ptrdiff_t>(c * frames));
  }
  for (std::size_t f = 0; f < frames; ++f)
    valid[f] = clip.frameValid(first + static_cast<std::int64_t>(f)) ? 1 : 0;
  return PoseFeatures::fromCoordinates(clip.name(), clip.spec(), count, std::move(coordinates),
                                       std::move(valid));
}

Result<std::vector<MotionMatch>> searchMotion(const MotionSearchIndex& index,
                                              const PoseFeatures& query,
                                              const MotionSearchOptions& options,
                                              const ProgressReporter& progress) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  if (query.frameCount() < 2 || query.frameCount() % 2 != 0) {
    return Status(StatusCode::InvalidArgument,
                  "a query needs an even number of frames (2N for window N), got " +
                      std::to_string(query.frameCount()));
  }
  if (!(query.spec() == index.spec)) {
    return Status(StatusCode::InvalidArgument,
                  "the query's feature points (" + query.spec().describe() +
                      ") are not the index's (" + index.spec.describe() + ")");
  }
  const int window = static_cast<int>(query.frameCount() / 2);
  const std::int64_t separation = std::max<std::int64_t>(
      1, std::llround(options.separation * static_cast<double>(query.frameCount())));
  const SimilarityOptions similarity{.window = window, .tileSize = options.tileSize};
  const ProgressReporter quiet({}, progress.token());
  const auto clipCount = static_cast<std::int64_t>(index.clips.size());
  std::vector<std::vector<MotionMatch>> perClip(static_cast<std::size_t>(clipCount));
  std::vector<Status> status(static_cast<std::size_t>(clipCount));
  std::mutex reporting;
  std::int64_t done = 0;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t c = 0; c < clipCount; ++c) {
    const PoseFeatures& clip = index.clips[static_cast<std::size_t>(c)];
    if (clip.frameCount() < query.frameCount() || progress.cancelled()) continue;
    // Only the query's middle row is defined: the whole query window against each clip window.
    std::vector<float> costs(static_cast<std::size_t>(clip.frameCount()),
                             std::numeric_limits<float>::quiet_NaN());
    status[static_cast<std::size_t>(c)] = visitSimilarityTiles(
        query, clip, similarity, false,
        [&costs, window](const SimilarityTile& tile) {
          const std::int64_t row = window - 1;
          if (row < tile.rowBegin || row >= tile.rowBegin + tile.rowCount) return;
          const float* values = tile.values + (row - tile.rowBegin) * tile.colCount;
          std::copy(values, values + tile.colCount, costs.begin() + tile.colBegin);
        },
        quiet);
    perClip[static_cast<std::size_t>(c)] =
        bestWindows(costs, static_cast<int>(c), window, separation, options.count);
    const std::lock_guard lock(reporting);
    ++done;
    if (omp_get_thread_num() == 0) {
      progress.report(static_cast<double>(done) / static_cast<double>(clipCount), "searching");
    }
  }
  if (progress.cancelled()) return Status(StatusCode::Cancelled, "motion search cancelled");
  for (const Status& s : status)
    SEGUE_RETURN_IF_ERROR(s);
  std::vector<MotionMatch> all;
  for (auto& matches : perClip)
    all.insert(all.end(), matches.begin(), matches.end());
  std::sort(all.begin(), all.end(), [](const MotionMatch& a, const MotionMatch& b) {
    return std::tie(a.cost, a.clip, a.firstFrame) < std::tie(b.cost, b.clip, b.firstFrame);
  });
  if (static_cast<int>(all.size()) > options.count)
    all.resize(static_cast<std::size_t>(options.count));
  return all;
}

}  // namespace segue
