#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "segue/animation/Bvh.h"
#include "segue/capture/Capture.h"

namespace segue {
namespace {

constexpr int kMaximumDepth = 512;

struct Token {
  std::string_view text;
  std::int64_t line;
};

std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  std::int64_t line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
    } else {
      const std::size_t start = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' &&
             text[i] != '\n' && text[i] != '\f' && text[i] != '\v') {
        ++i;
      }
      tokens.push_back({text.substr(start, i - start), line});
    }
  }
  return tokens;
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string file)
      : tokens_(std::move(tokens)), file_(std::move(file)) {}

  Result<BvhDocument> run() {
    BvhDocument document;
    SEGUE_RETURN_IF_ERROR(expect("HIERARCHY"));
    SEGUE_RETURN_IF_ERROR(expect("ROOT"));
    SEGUE_RETURN_IF_ERROR(joint(document, -1, 0));
    if (peek() == "ROOT")
      return error(StatusCode::Unsupported, "a second ROOT: Segue reads one skeleton per file");
    SEGUE_RETURN_IF_ERROR(expect("MOTION"));
    SEGUE_RETURN_IF_ERROR(expect("Frames:"));
    double frames = 0.0;
    SEGUE_RETURN_IF_ERROR(number(frames, "the frame count"));
    if (!(frames >= 0.0) || frames != std::floor(frames)) {
      return error(StatusCode::Malformed, "frame count must be a whole number >= 0", -1);
    }
    // Far beyond what any file holds, and beyond what an integer count can take.
    if (frames > 1e15) return error(StatusCode::Malformed, "frame count is impossibly large", -1);
    SEGUE_RETURN_IF_ERROR(expect("Frame"));
    SEGUE_RETURN_IF_ERROR(expect("Time:"));
    SEGUE_RETURN_IF_ERROR(number(document.frameTime, "the frame time"));
    if (!(document.frameTime > 0.0) || !plausibleFrameRate(1.0 / document.frameTime)) {
      return error(StatusCode::Malformed,
                   "frame time must be at least 1/10000 s (no recording is faster)", -1);
    }
    document.frameCount = static_cast<std::int64_t>(frames);
    // Sizes from the file are checked against what the file holds before allocating.
    const auto channels = static_cast<std::size_t>(document.channelCount);
    const std::size_t remaining = tokens_.size() - next_;
    const double expected = frames * static_cast<double>(channels);
    if (expected > static_cast<double>(remaining)) {
      return Status(StatusCode::Truncated,
                    "the header promises " + std::to_string(document.frameCount) + " frames of " +
                        std::to_string(channels) + " channels; the file holds " +
                        std::to_string(remaining) + " values",
                    Location{.file = file_, .line = tokens_.empty() ? 1 : tokens_.back().line});
    }
    if (expected < static_cast<double>(remaining)) {
      return error(StatusCode::Malformed,
                   "values beyond the " + std::to_string(document.frameCount) + " frames declared",
                   static_cast<std::int64_t>(expected));
    }
    document.values.resize(remaining);
    for (std::size_t k = 0; k < remaining; ++k) {
      if (Status read = number(document.values[k], "a channel value"); !read) {
        // Name the frame as well as the line: motion lines are often wrapped.
        Location where = read.where();
        where.frame = static_cast<std::int64_t>(k / std::max<std::size_t>(channels, 1));
        return Status(read.code(), read.message(), where);
      }
    }
    return document;
  }

 private:
  std::string_view peek() const {
    return next_ < tokens_.size() ? tokens_[next_].text : std::string_view();
  }
  std::int64_t lineHere() const {
    if (tokens_.empty()) return 1;
    return next_ < tokens_.size() ? tokens_[next_].line : tokens_.back().line;
  }
  // `offset` moves the reported token from the next one (-1: the one just read).
  Status error(StatusCode code, const std::string& message, std::int64_t offset = 0) const {
    std::int64_t line = 1;
    if (!tokens_.empty()) {
      const std::int64_t index =
          std::clamp<std::int64_t>(static_cast<std::int64_t>(next_) + offset, 0,
                                   static_cast<std::int64_t>(tokens_.size()) - 1);
      line = tokens_[static_cast<std::size_t>(index)].line;
    }
    return Status(code, message, Location{.file = file_, .line = line});
  }
  Status expect(std::string_view keyword) {
    if (next_ >= tokens_.size()) {
      return Status(StatusCode::Truncated,
                    "file ends where '" + std::string(keyword) + "' was expected",
                    Location{.file = file_, .line = lineHere()});
    }
    if (peek() != keyword) {
      return error(StatusCode::Malformed,
                   "expected '" + std::string(keyword) + "', found '" + std::string(peek()) + "'");
    }
    ++next_;
    return Status::ok();
  }
  Status number(double& out, const char* what) {
    if (next_ >= tokens_.size()) {
      return Status(StatusCode::Truncated, std::string("file ends where ") + what + " was expected",
                    Location{.file = file_, .line = lineHere()});
    }
    std::string_view text = peek();
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    const auto result = std::from_chars(text.data(), text.data() + text.size(), out);
    if (result.ec != std::errc() || result.ptr != text.data() + text.size() ||
        !std::isfinite(out)) {
      return error(StatusCode::Malformed, std::string("expected ") + what +
                                              " (a finite number), found '" + std::string(peek()) +
                                              "'");
    }
    ++next_;
    return Status::ok();
  }
  // The rest of the current line: a joint name may contain spaces.
  Status name(std::string& out) {
    if (next_ >= tokens_.size()) {
      return Status(StatusCode::Truncated, "file ends where a joint name was expected",
                    Location{.file = file_, .line = lineHere()});
    }
    const std::int64_t line = tokens_[next_].line;
    out.clear();
    while (next_ < tokens_.size() && tokens_[next_].line == line && tokens_[next_].text != "{") {
      if (!out.empty()) out += ' ';
      out += tokens_[next_++].text;
    }
    if (out.empty()) return error(StatusCode::Malformed, "a joint needs a name");
    return Status::ok();
  }
  Status vector3(Eigen::Vector3d& out) {
    for (int i = 0; i < 3; ++i)
      SEGUE_RETURN_IF_ERROR(number(out[i], "an OFFSET coordinate"));
    return Status::ok();
  }
  Status channels(BvhJoint& joint, BvhDocument& document) {
    double count = 0;
    SEGUE_RETURN_IF_ERROR(number(count, "the channel count"));
    if (count < 0 || count > 6 || count != std::floor(count)) {
      return error(StatusCode::Unsupported, "a joint has 0 to 6 channels", -1);
    }
    joint.channels.clear();
    for (int c = 0; c < static_cast<int>(count); ++c) {
      const std::string_view text = peek();
      static constexpr std::pair<std::string_view, BvhChannel> kNames[] = {
          {"Xposition", BvhChannel::Xposition}, {"Yposition", BvhChannel::Yposition},
          {"Zposition", BvhChannel::Zposition}, {"Xrotation", BvhChannel::Xrotation},
          {"Yrotation", BvhChannel::Yrotation}, {"Zrotation", BvhChannel::Zrotation}};
      bool known = false;
      for (const auto& [label, channel] : kNames) {
        if (text == label) {
          joint.channels.push_back(channel);
          known = true;
        }
      }
      if (!known)
        return error(StatusCode::Malformed, "unknown channel '" + std::string(text) + "'");
      ++next_;
    }
    joint.firstChannel = document.channelCount;
    document.channelCount += static_cast<int>(joint.channels.size());
    return Status::ok();
  }
  Status joint(BvhDocument& document, int parent, int depth) {
    if (depth > kMaximumDepth) return error(StatusCode::Unsupported, "hierarchy nested too deeply");
    BvhJoint joint;
    joint.parent = parent;
    SEGUE_RETURN_IF_ERROR(name(joint.name));
    SEGUE_RETURN_IF_ERROR(expect("{"));
    const int index = static_cast<int>(document.joints.size());
    document.joints.push_back(std::move(joint));
    bool offset = false;
    for (;;) {
      const std::string_view keyword = peek();
      if (keyword == "OFFSET") {
        ++next_;
        SEGUE_RETURN_IF_ERROR(vector3(document.joints[static_cast<std::size_t>(index)].offset));
        offset = true;
      } else if (keyword == "CHANNELS") {
        ++next_;
        SEGUE_RETURN_IF_ERROR(channels(document.joints[static_cast<std::size_t>(index)], document));
      } else if (keyword == "JOINT") {
        ++next_;
        SEGUE_RETURN_IF_ERROR(this->joint(document, index, depth + 1));
      } else if (keyword == "End") {
        ++next_;
        SEGUE_RETURN_IF_ERROR(expect("Site"));
        SEGUE_RETURN_IF_ERROR(expect("{"));
        SEGUE_RETURN_IF_ERROR(expect("OFFSET"));
        Eigen::Vector3d site;
        SEGUE_RETURN_IF_ERROR(vector3(site));
        SEGUE_RETURN_IF_ERROR(expect("}"));
        document.joints[static_cast<std::size_t>(index)].endSite = site;
      } else if (keyword == "}") {
        ++next_;
        if (!offset)
          return error(
              StatusCode::Malformed,
              "joint '" + document.joints[static_cast<std::size_t>(index)].name + "' has no OFFSET",
              -1);
        return Status::ok();
      } else if (next_ >= tokens_.size()) {
        return Status(StatusCode::Truncated, "file ends inside the hierarchy",
                      Location{.file = file_, .line = lineHere()});
      } else {
        return error(StatusCode::Malformed,
                     "expected OFFSET, CHANNELS, JOINT, End Site or '}', found '" +
                         std::string(keyword) + "'");
      }
    }
  }

  std::vector<Token> tokens_;
  std::string file_;
  std::size_t next_ = 0;
};

Eigen::Vector3d axisOf(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::Xposition:
    case BvhChannel::Xrotation:
      return Eigen::Vector3d::UnitX();
    case BvhChannel::Yposition:
    case BvhChannel::Yrotation:
      return Eigen::Vector3d::UnitY();
    default:
      return Eigen::Vector3d::UnitZ();
  }
}

bool isPosition(BvhChannel channel) {
  return channel == BvhChannel::Xposition || channel == BvhChannel::Yposition ||
         channel == BvhChannel::Zposition;
}

}  // namespace

void BvhDocument::localTransform(std::int64_t f, int joint, Eigen::Vector3d& translation,
                                 Eigen::Quaterniond& rotation) const {
  const BvhJoint& j = joints[static_cast<std::size_t>(joint)];
  const std::span<const double> frameValues = frame(f);
  translation = j.offset;
  rotation.setIdentity();
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    const double value = frameValues[static_cast<std::size_t>(j.firstChannel) + c];
    const Eigen::Vector3d axis = axisOf(j.channels[c]);
    if (isPosition(j.channels[c])) {
      translation += value * axis;
    } else {
      rotation =
          rotation * Eigen::Quaterniond(Eigen::AngleAxisd(value * std::numbers::pi / 180.0, axis));
    }
  }
}

std::size_t BvhDocument::pointCount(bool withEndSites) const {
  std::size_t count = joints.size();
  if (withEndSites) {
    for (const BvhJoint& joint : joints)
      count += joint.endSite ? 1 : 0;
  }
  return count;
}

void BvhDocument::globalPositions(std::int64_t f, std::vector<Eigen::Vector3d>& out,
                                  bool withEndSites) const {
  out.resize(pointCount(withEndSites));
  // Per-thread buffers: importing calls this once per frame. The hierarchy lists parents first.
  thread_local std::vector<Eigen::Quaterniond> globals;
  thread_local std::vector<std::size_t> slots;  // each joint's index in `out`
  globals.resize(joints.size());
  slots.resize(joints.size());
  const bool rest = frameCount < 1;
  std::size_t next = 0;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const BvhJoint& joint = joints[j];
    Eigen::Vector3d translation = joint.offset;
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    if (!rest) localTransform(f, static_cast<int>(j), translation, rotation);
    const std::size_t slot = next++;
    slots[j] = slot;
    if (joint.parent < 0) {
      out[slot] = translation;
      globals[j] = rotation;
    } else {
      const auto p = static_cast<std::size_t>(joint.parent);
      out[slot] = out[slots[p]] + globals[p] * translation;
      globals[j] = globals[p] * rotation;
    }
    if (withEndSites && joint.endSite) out[next++] = out[slot] + globals[j] * *joint.endSite;
  }
}

Result<BvhDocument> parseBvh(std::string_view text, const std::string& fileName) {
  Parser parser(tokenize(text), fileName);
  return parser.run();
}

Result<BvhDocument> readBvh(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    return Status(StatusCode::NotFound, "cannot open BVH file", Location{.file = file.string()});
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad())
    return Status(StatusCode::IoError, "cannot read BVH file", Location{.file = file.string()});
  return parseBvh(content.str(), file.string());
}

Result<JointSet> bvhJointSet(const BvhDocument& document, const std::string& name) {
  std::vector<Joint> joints;
  joints.reserve(document.joints.size());
  for (const BvhJoint& joint : document.joints)
    joints.push_back({joint.name, joint.parent, Anatomy::Other});
  return JointSet::create(name, std::move(joints));
}

Result<Rig> bvhRig(const BvhDocument& document, std::shared_ptr<const JointSet> joints,
                   const BvhImportOptions& options) {
  if (!joints || joints->size() != static_cast<int>(document.joints.size())) {
    return Status(StatusCode::InvalidArgument, "joint set does not match the BVH hierarchy");
  }
  std::vector<Eigen::Vector3f> offsets;
  for (const BvhJoint& joint : document.joints) {
    offsets.push_back(bvhToOptical((joint.offset * options.metresPerUnit).cast<float>().eval()));
  }
  return Rig::create(std::move(joints), std::move(offsets));
}

Result<std::vector<LocalPose>> bvhPoses(const BvhDocument& document,
                                        const BvhImportOptions& options) {
  for (std::size_t j = 1; j < document.joints.size(); ++j) {
    for (BvhChannel channel : document.joints[j].channels) {
      if (isPosition(channel)) {
        return Status(StatusCode::Unsupported,
                      "joint '" + document.joints[j].name +
                          "' has position channels; a rig keeps its bones at fixed length",
                      Location{.field = document.joints[j].name});
      }
    }
  }
  std::vector<LocalPose> poses(static_cast<std::size_t>(document.frameCount));
  for (std::int64_t f = 0; f < document.frameCount; ++f) {
    LocalPose& pose = poses[static_cast<std::size_t>(f)];
    pose.resize(static_cast<int>(document.joints.size()));
    for (std::size_t j = 0; j < document.joints.size(); ++j) {
      Eigen::Vector3d translation;
      Eigen::Quaterniond rotation;
      document.localTransform(f, static_cast<int>(j), translation, rotation);
      if (j == 0)
        pose.rootTranslation =
            bvhToOptical((translation * options.metresPerUnit).cast<float>().eval());
      pose.localRotations[j] = bvhToOptical(rotation.cast<float>());
    }
  }
  return poses;
}

Result<SkeletonTrack> bvhTrack(const BvhDocument& document, std::shared_ptr<const JointSet> joints,
                               const BvhImportOptions& options) {
  if (!joints || joints->size() != static_cast<int>(document.joints.size())) {
    return Status(StatusCode::InvalidArgument, "joint set does not match the BVH hierarchy");
  }
  SkeletonTrack track("bvh", TrackRole::Derived, std::move(joints));
  track.reserve(document.frameCount);
  const std::size_t n = document.joints.size();
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Vector3f> positions(n);
  const std::vector<TrackingState> states(n, TrackingState::Tracked);
  const std::vector<float> confidences(n, 1.0F);
  for (std::int64_t f = 0; f < document.frameCount; ++f) {
    document.globalPositions(f, world);
    for (std::size_t j = 0; j < n; ++j) {
      positions[j] = bvhToOptical((world[j] * options.metresPerUnit).cast<float>().eval());
    }
    track.appendFrame(static_cast<double>(f) * document.frameTime, positions, states, confidences);
  }
  return track;
}

}  // namespace segue
