#include "segue/cloud/PersonCloudSequence.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "segue/util/AtomicFile.h"

namespace segue {
namespace {

constexpr char kMagic[8] = {'S', 'E', 'G', 'U', 'E', 'P', 'C', 'S'};
constexpr std::uint64_t kFixedHeader = 8 + 4 + 4;  // magic, version, key length
constexpr std::uint64_t kMaxKeyBytes = 1U << 16U;

template <typename T>
void put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
bool get(std::ifstream& in, T& value) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&value), sizeof(T)));
}

}  // namespace

const char* toString(FrameSegmentation outcome) {
  switch (outcome) {
    case FrameSegmentation::Ok:
      return "ok";
    case FrameSegmentation::NoSeed:
      return "no tracked joint to find the person by";
    case FrameSegmentation::NoPerson:
      return "no person cluster near the skeleton";
    case FrameSegmentation::NoDepth:
      return "depth frame unreadable";
    case FrameSegmentation::Implausible:
      return "segmentation implausible against the neighbouring frames";
  }
  return "ok";
}

std::vector<Eigen::Vector3f> PersonCloudSequence::points(std::int64_t frame) const {
  const auto x = xs(frame), y = ys(frame), z = zs(frame);
  std::vector<Eigen::Vector3f> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    out[i] = {x[i], y[i], z[i]};
  return out;
}

void PersonCloudSequence::append(std::span<const Eigen::Vector3f> points,
                                 FrameSegmentation outcome) {
  for (const auto& p : points) {
    x_.push_back(p.x());
    y_.push_back(p.y());
    z_.push_back(p.z());
  }
  offsets_.push_back(x_.size());
  outcomes_.push_back(outcome);
}

void PersonCloudSequence::reserve(std::int64_t frames, std::size_t points) {
  offsets_.reserve(static_cast<std::size_t>(frames) + 1);
  outcomes_.reserve(static_cast<std::size_t>(frames));
  x_.reserve(points);
  y_.reserve(points);
  z_.reserve(points);
}

Status writePersonCloudSequence(const PersonCloudSequence& sequence,
                                const std::filesystem::path& file) {
  const Location where{.file = file.string()};
  // The header, outcomes and counts are formatted first (a few bytes per frame); the point
  // coordinates go straight from the sequence to the checked writer, never copied.
  std::ostringstream head(std::ios::binary);
  head.write(kMagic, sizeof(kMagic));
  put(head, kPersonCloudFileVersion);
  put(head, static_cast<std::uint32_t>(sequence.key().size()));
  head.write(sequence.key().data(), static_cast<std::streamsize>(sequence.key().size()));
  put(head, static_cast<std::uint64_t>(sequence.frameCount()));
  put(head, static_cast<std::uint64_t>(sequence.pointCount()));
  for (std::int64_t f = 0; f < sequence.frameCount(); ++f) {
    put(head, static_cast<std::uint8_t>(sequence.outcome(f)));
  }
  for (std::int64_t f = 0; f < sequence.frameCount(); ++f) {
    put(head, static_cast<std::uint32_t>(sequence.pointCount(f)));
  }
  AtomicFileWriter out(file);
  Status written = out.append(head.view());
  for (int axis = 0; axis < 3 && written; ++axis) {
    for (std::int64_t f = 0; f < sequence.frameCount() && written; ++f) {
      const auto values = axis == 0 ? sequence.xs(f) : axis == 1 ? sequence.ys(f) : sequence.zs(f);
      written = out.append(std::string_view(reinterpret_cast<const char*>(values.data()),
                                            values.size() * sizeof(float)));
    }
  }
  if (written) written = out.commit();
  if (!written) {
    return Status(written.code(), "cannot write the person-cloud cache: " + written.message(),
                  where);
  }
  return Status::ok();
}

Result<PersonCloudSequence> readPersonCloudSequence(const std::filesystem::path& file) {
  const Location where{.file = file.string()};
  std::error_code error;
  const auto length = std::filesystem::file_size(file, error);
  if (error) return Status(StatusCode::NotFound, "no person-cloud cache", where);
  std::ifstream in(file, std::ios::binary);
  if (!in) return Status(StatusCode::IoError, "cannot open the person-cloud cache", where);
  auto truncated = [&](const std::string& what) {
    return Status(StatusCode::Truncated, "file ends inside " + what, where);
  };
  char magic[8];
  if (length < kFixedHeader || !in.read(magic, sizeof(magic))) return truncated("the header");
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    return Status(StatusCode::Malformed, "not a person-cloud cache (expected 'SEGUEPCS')", where);
  }
  std::uint32_t version = 0, keyBytes = 0;
  get(in, version);
  get(in, keyBytes);
  if (version != kPersonCloudFileVersion) {
    return Status(StatusCode::Unsupported,
                  "person-cloud cache version " + std::to_string(version) + ", expected " +
                      std::to_string(kPersonCloudFileVersion),
                  where);
  }
  if (keyBytes > kMaxKeyBytes || kFixedHeader + keyBytes + 16 > length) return truncated("the key");
  PersonCloudSequence sequence;
  sequence.key_.resize(keyBytes);
  in.read(sequence.key_.data(), keyBytes);
  std::uint64_t frames = 0, points = 0;
  if (!get(in, frames) || !get(in, points)) return truncated("the counts");
  const std::uint64_t body = length - (kFixedHeader + keyBytes + 16);
  // Exact size check before any allocation: frames * 5 + points * 12 bytes follow.
  if (frames > body / 5 || points > body / 12 || frames * 5 + points * 12 != body) {
    return Status(StatusCode::Malformed,
                  "counts (" + std::to_string(frames) + " frames, " + std::to_string(points) +
                      " points) do not match the file's length of " + std::to_string(length) +
                      " bytes",
                  where);
  }
  sequence.outcomes_.resize(frames);
  for (std::uint64_t f = 0; f < frames; ++f) {
    std::uint8_t outcome = 0;
    if (!get(in, outcome)) return truncated("the frame outcomes");
    if (outcome > static_cast<std::uint8_t>(FrameSegmentation::Implausible)) {
      return Status(StatusCode::Malformed,
                    "unknown segmentation outcome " + std::to_string(outcome),
                    Location{.file = file.string(), .frame = static_cast<std::int64_t>(f)});
    }
    sequence.outcomes_[f] = static_cast<FrameSegmentation>(outcome);
  }
  sequence.offsets_.assign(1, 0);
  sequence.offsets_.reserve(frames + 1);
  for (std::uint64_t f = 0; f < frames; ++f) {
    std::uint32_t count = 0;
    if (!get(in, count)) return truncated("the point counts");
    sequence.offsets_.push_back(sequence.offsets_.back() + count);
  }
  if (sequence.offsets_.back() != points) {
    return Status(StatusCode::Malformed,
                  "per-frame point counts add up to " + std::to_string(sequence.offsets_.back()) +
                      ", the header says " + std::to_string(points),
                  where);
  }
  for (auto* axis : {&sequence.x_, &sequence.y_, &sequence.z_}) {
    axis->resize(points);
    if (!in.read(reinterpret_cast<char*>(axis->data()),
                 static_cast<std::streamsize>(points * sizeof(float)))) {
      return truncated("the coordinates");
    }
  }
  return sequence;
}

}  // namespace segue
