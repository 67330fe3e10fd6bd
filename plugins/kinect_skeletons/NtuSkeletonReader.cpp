#include "NtuSkeletonReader.h"

#include <array>
#include <map>
#include <vector>

#include "JointOrder.h"
#include "TextScanner.h"

namespace segue::plugins {
namespace {

constexpr int kJoints = 25;

// Kinect SDK v2 JointType order, as NTU stores the joints.
constexpr std::array<const char*, kJoints> kSdkJointNames = {
    "SpineBase",     "SpineMid",    "Neck",      "Head",          "ShoulderLeft",
    "ElbowLeft",     "WristLeft",   "HandLeft",  "ShoulderRight", "ElbowRight",
    "WristRight",    "HandRight",   "HipLeft",   "KneeLeft",      "AnkleLeft",
    "FootLeft",      "HipRight",    "KneeRight", "AnkleRight",    "FootRight",
    "SpineShoulder", "HandTipLeft", "ThumbLeft", "HandTipRight",  "ThumbRight"};

// Only the frames a body appears in, so that a file declaring many frames and many bodies
// cannot make the reader allocate more than the file holds.
struct BodyTrack {
  std::string trackingId;
  std::vector<std::int64_t> frames;
  std::vector<Eigen::Vector3f> positions;  // frames.size() x 25, frame-major
  std::vector<TrackingState> states;
  std::vector<float> confidences;
};

// Tracks bigger than this (frames x bodies x joints) are refused: no real recording is close.
constexpr std::int64_t kMaxOutputSamples = std::int64_t{50} << 20U;

float confidenceOf(TrackingState state) {
  switch (state) {
    case TrackingState::Tracked:
      return 1.0F;
    case TrackingState::Inferred:
      return 0.5F;
    case TrackingState::NotTracked:
      return 0.0F;
  }
  return 0.0F;
}

}  // namespace

Result<Capture> readNtuSkeleton(const std::filesystem::path& file) {
  auto text = readTextFile(file);
  if (!text) return text.status();
  const std::string name = file.string();
  TextScanner scanner(*text, name);

  auto declaredFrames = scanner.integer("frame count");
  if (!declaredFrames) return declaredFrames.status();
  // Every frame takes at least two characters (its body count and a separator).
  if (*declaredFrames < 0 || static_cast<std::uint64_t>(*declaredFrames) > text->size() / 2 + 1) {
    return Status(StatusCode::Malformed,
                  "frame count " + std::to_string(*declaredFrames) + " cannot fit in a file of " +
                      std::to_string(text->size()) + " bytes",
                  scanner.here());
  }
  const std::int64_t frames = *declaredFrames;
  const auto jointOrder = jointIndicesByName(JointSet::kinectV2(), kSdkJointNames);
  std::vector<BodyTrack> bodies;
  std::map<std::string, std::size_t, std::less<>> bodyById;
  const std::size_t frameSamples = kJoints;

  for (std::int64_t f = 0; f < frames; ++f) {
    const auto withFrame = [f](Status status) {
      Location where = status.where();
      where.frame = f;
      return Status(status.code(), status.message(), where);
    };
    auto bodyCount = scanner.integer("body count");
    if (!bodyCount) return withFrame(bodyCount.status());
    if (*bodyCount < 0 || *bodyCount > kNtuMaxBodies) {
      return withFrame(Status(StatusCode::Malformed,
                              "body count " + std::to_string(*bodyCount) + " outside 0.." +
                                  std::to_string(kNtuMaxBodies),
                              scanner.here()));
    }
    for (std::int64_t b = 0; b < *bodyCount; ++b) {
      const std::string trackingId(scanner.token());
      if (trackingId.empty()) {
        return withFrame(Status(StatusCode::Truncated, "file ends where a tracking id was expected",
                                scanner.here()));
      }
      for (const char* field : {"clipped edges", "hand left confidence", "hand left state",
                                "hand right confidence", "hand right state", "restricted"}) {
        auto value = scanner.integer(field);
        if (!value) return withFrame(value.status());
      }
      for (const char* field : {"lean x", "lean y"}) {
        auto value = scanner.number(field);
        if (!value) return withFrame(value.status());
      }
      auto bodyState = scanner.integer("body tracking state");
      if (!bodyState) return withFrame(bodyState.status());
      auto jointCount = scanner.integer("joint count");
      if (!jointCount) return withFrame(jointCount.status());
      if (*jointCount != kJoints) {
        return withFrame(Status(StatusCode::Malformed,
                                "expected 25 joints per body, found " + std::to_string(*jointCount),
                                scanner.here()));
      }
      auto [found, inserted] = bodyById.try_emplace(trackingId, bodies.size());
      if (inserted) bodies.push_back(BodyTrack{trackingId, {}, {}, {}, {}});
      BodyTrack& body = bodies[found->second];
      if (!body.frames.empty() && body.frames.back() == f) {
        return withFrame(Status(StatusCode::Malformed,
                                "tracking id " + trackingId + " appears twice in one frame",
                                scanner.here()));
      }
      body.frames.push_back(f);
      const std::size_t frameOffset = body.positions.size();
      body.positions.resize(frameOffset + frameSamples, Eigen::Vector3f::Zero());
      body.states.resize(frameOffset + frameSamples, TrackingState::NotTracked);
      body.confidences.resize(frameOffset + frameSamples, 0.0F);
      for (int j = 0; j < kJoints; ++j) {
        std::array<double, 11> values{};
        for (double& value : values) {
          auto parsed = scanner.number("joint value");
          if (!parsed) return withFrame(parsed.status());
          value = *parsed;
        }
        auto state = scanner.integer("joint tracking state");
        if (!state) return withFrame(state.status());
        if (*state < 0 || *state > 2) {
          return withFrame(
              Status(StatusCode::Malformed,
                     "joint tracking state must be 0, 1 or 2, found " + std::to_string(*state),
                     scanner.here()));
        }
        const std::size_t sample =
            frameOffset + static_cast<std::size_t>(jointOrder[static_cast<std::size_t>(j)]);
        body.positions[sample] = kinectToOptical(values[0], values[1], values[2]);
        // A body listed in a frame is present; the SDK's own state says how well each joint is.
        const auto trackingState = static_cast<TrackingState>(*state);
        body.states[sample] =
            trackingState == TrackingState::NotTracked ? TrackingState::Inferred : trackingState;
        body.confidences[sample] = confidenceOf(trackingState);
      }
    }
  }
  if (!scanner.atEnd()) {
    return Status(StatusCode::Malformed,
                  "text after the " + std::to_string(frames) + " declared frames", scanner.here());
  }
  if (frames == 0 || bodies.empty()) {
    return Status(StatusCode::Malformed, "no bodies in any frame", Location{.file = name});
  }

  if (static_cast<std::int64_t>(bodies.size()) * frames * kJoints > kMaxOutputSamples) {
    return Status(StatusCode::Unsupported,
                  std::to_string(bodies.size()) + " bodies over " + std::to_string(frames) +
                      " frames is more than this reader holds",
                  Location{.file = name});
  }

  Capture capture(file.stem().string(), kNtuFps);
  capture.setSourcePath(file);
  const std::vector<Eigen::Vector3f> absentPositions(frameSamples, Eigen::Vector3f::Zero());
  const std::vector<TrackingState> absentStates(frameSamples, TrackingState::NotTracked);
  const std::vector<float> absentConfidences(frameSamples, 0.0F);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const BodyTrack& body = bodies[b];
    SkeletonTrack track("body " + std::to_string(b), TrackRole::Sensor,
                        sharedJointSet(JointSet::kinectV2()));
    track.reserve(frames);
    std::size_t next = 0;  // the body's next stored frame
    for (std::int64_t f = 0; f < frames; ++f) {
      const double time = static_cast<double>(f) / kNtuFps;
      if (next < body.frames.size() && body.frames[next] == f) {
        const std::size_t offset = next * frameSamples;
        track.appendFrame(time, std::span(body.positions).subspan(offset, frameSamples),
                          std::span(body.states).subspan(offset, frameSamples),
                          std::span(body.confidences).subspan(offset, frameSamples));
        ++next;
      } else {
        track.appendFrame(time, absentPositions, absentStates, absentConfidences);
      }
    }
    capture.addTrack(std::move(track));
  }
  SEGUE_RETURN_IF_ERROR(capture.validate());
  return capture;
}

}  // namespace segue::plugins
