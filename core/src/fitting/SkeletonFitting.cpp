#include "segue/fitting/SkeletonFitting.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "segue/synth/BodyModel.h"

namespace segue {
namespace {

using J = SynthJoint;
constexpr double kPi = 3.14159265358979323846;

// The pose a fresh start gives the arms: each upper arm turned from its rest direction to hang
// `left` / `right` radians out from straight down, in the plane facing the camera.
void setArms(const CapsuleBody& body, double left, double right, LocalPose& pose) {
  const Rig& rig = body.rig();
  for (int side = 0; side < 2; ++side) {
    const double abduction = side == 0 ? left : right;
    const int shoulder = side == 0 ? J::ShoulderLeft : J::ShoulderRight;
    const Eigen::Vector3f rest = rig.restOffset(shoulder + 1).normalized();
    const float outward = side == 0 ? 1.0F : -1.0F;  // the person's left is the camera's +x
    const Eigen::Vector3f target(outward * static_cast<float>(std::sin(abduction)),
                                 static_cast<float>(std::cos(abduction)), 0.0F);
    pose.localRotations[static_cast<std::size_t>(shoulder)] =
        Eigen::Quaternionf::FromTwoVectors(rest, target);
  }
}

// Forearms pointing forward and in, so that the hands meet in front of the belly.
void setForearms(const CapsuleBody& body, LocalPose& pose) {
  const Rig& rig = body.rig();
  for (int side = 0; side < 2; ++side) {
    const int shoulder = side == 0 ? J::ShoulderLeft : J::ShoulderRight;
    const int elbow = shoulder + 1;
    const Eigen::Vector3f rest = rig.restOffset(elbow + 1).normalized();
    const float inward = side == 0 ? -0.5F : 0.5F;
    const Eigen::Vector3f target = Eigen::Vector3f(inward, 0.2F, -1.0F).normalized();
    // The shoulder's parent is upright in a standing pose: its global rotation is its local one.
    const Eigen::Quaternionf& upper = pose.localRotations[static_cast<std::size_t>(shoulder)];
    pose.localRotations[static_cast<std::size_t>(elbow)] =
        upper.conjugate() * Eigen::Quaternionf::FromTwoVectors(rest, target);
  }
}

// Legs straight down whatever the rig's rest: the hip joints' rotations turn the thighs there.
void setLegsStraight(const CapsuleBody& body, LocalPose& pose) {
  const Rig& rig = body.rig();
  for (int hip : {static_cast<int>(J::HipLeft), static_cast<int>(J::HipRight)}) {
    const Eigen::Vector3f rest = rig.restOffset(hip + 1).normalized();
    pose.localRotations[static_cast<std::size_t>(hip)] =
        Eigen::Quaternionf::FromTwoVectors(rest, Eigen::Vector3f(0.0F, 1.0F, 0.0F));
  }
}

// The height a person's points span (median over frames of the vertical extent): standing,
// from the soles to the top of the head.
double heightFromPoints(std::span<const PointSetView> frames) {
  std::vector<double> extents;
  for (const PointSetView& points : frames) {
    if (points.empty()) continue;
    const auto [low, high] = std::minmax_element(points.y, points.y + points.size);
    extents.push_back(static_cast<double>(*high - *low));
  }
  if (extents.empty()) return 0.0;
  std::nth_element(extents.begin(),
                   extents.begin() + static_cast<std::ptrdiff_t>(extents.size() / 2),
                   extents.end());
  return extents[extents.size() / 2];
}

// The height of a person standing on `floor` (median over frames of the highest point's height
// above it): the soles are on the floor whether or not anything hides the legs. Also the median
// height of the lowest point, which says how much of the body the camera sees from the floor up.
struct FloorHeights {
  double top = 0.0, lowest = 0.0;
};
std::optional<FloorHeights> heightsAboveFloor(std::span<const PointSetView> frames,
                                              Eigen::Vector4f floor) {
  if (floor[3] < 0.0F) floor = -floor;  // the camera, at the origin, above it
  std::vector<double> tops, lows;
  for (const PointSetView& points : frames) {
    if (points.empty()) continue;
    double top = -std::numeric_limits<double>::infinity();
    double low = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < points.size; ++i) {
      const double h = static_cast<double>(floor[0] * points.x[i] + floor[1] * points.y[i] +
                                           floor[2] * points.z[i] + floor[3]);
      top = std::max(top, h);
      low = std::min(low, h);
    }
    tops.push_back(top);
    lows.push_back(low);
  }
  if (tops.empty()) return std::nullopt;
  auto median = [](std::vector<double>& values) {
    std::nth_element(values.begin(),
                     values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    return values[values.size() / 2];
  };
  return FloorHeights{median(tops), median(lows)};
}

// Frame f of the input's depth, when the options ask for it, the input has depth and the frame
// can be read (a frame that cannot is fitted without: its free space is the silhouette's alone).
std::optional<DepthFrame> depthOf(const SkeletonFitInput& input,
                                  const SkeletonFittingOptions& options, std::int64_t f) {
  if (!options.occludersFromDepth || input.depth == nullptr || f >= input.depth->frameCount())
    return std::nullopt;
  auto frame = input.depth->read(f);
  if (!frame) return std::nullopt;
  return std::move(frame).value();
}

struct Candidate {
  PoseFit fit;
  double score = 0.0;  // the cost without the temporal term: comparable across starts
};

// The best of several starts, by the cost without the temporal term.
Candidate bestOf(const ArticulatedFitter& fitter, std::span<const LocalPose> starts,
                 const FitFrameData& data) {
  Candidate best;
  best.score = std::numeric_limits<double>::infinity();
  FitFrameData untimed = data;
  untimed.previousJoints = {};
  for (const LocalPose& start : starts) {
    PoseFit fit = fitter.fit(start, untimed);
    const double score = fit.cost.total();
    if (score < best.score) best = {std::move(fit), score};
  }
  return best;
}

bool lost(const FitCost& cost, const SkeletonFittingOptions& options) {
  return cost.meanSurfaceMetres > options.lostSurfaceMetres ||
         cost.outsideFraction > options.lostOutsideFraction ||
         cost.unexplainedFraction > options.lostUnexplainedFraction;
}

}  // namespace

Status SkeletonFittingOptions::validate() const {
  SEGUE_RETURN_IF_ERROR(fit.validate());
  auto bad = [](const std::string& what) {
    return Status(StatusCode::InvalidArgument, "skeleton fitting: " + what);
  };
  if (minimumPoints < 10) return bad("at least 10 points per frame are needed");
  if (!(lostSurfaceMetres > 0.0)) return bad("the lost-tracking distance must be positive");
  if (!(lostOutsideFraction > 0.0 && lostOutsideFraction <= 1.0) ||
      !(lostUnexplainedFraction > 0.0 && lostUnexplainedFraction <= 1.0))
    return bad("the lost-tracking fractions must lie in (0, 1]");
  if (!(calibrationSeconds > 0.0) || calibrationFrameLimit < 1)
    return bad("calibration needs a positive duration and at least one frame");
  if (silhouetteCellPixels < 0) return bad("the silhouette cell must not be negative");
  if (!(voxelLeafMetres >= 0.0)) return bad("the voxel leaf must not be negative");
  if (!(floorBandMetres >= 0.0 && floorBandMetres < 0.5))
    return bad("the floor band must lie in [0, 0.5) m");
  return {};
}

const char* toString(FittedFrameStatus status) {
  switch (status) {
    case FittedFrameStatus::Tracked:
      return "tracked";
    case FittedFrameStatus::Reinitialised:
      return "reinitialised";
    case FittedFrameStatus::NotTracked:
      return "not tracked";
  }
  return "not tracked";
}

const char* toString(NotTrackedReason reason) {
  switch (reason) {
    case NotTrackedReason::None:
      return "none";
    case NotTrackedReason::NoPoints:
      return "no person points";
    case NotTrackedReason::TooFewPoints:
      return "too few person points";
    case NotTrackedReason::PoorFit:
      return "no pose explains the points";
  }
  return "none";
}

double SkeletonFitSummary::framesPerSecond() const {
  return fitSeconds > 0.0 ? static_cast<double>(frames) / fitSeconds : 0.0;
}

std::vector<LocalPose> freshStartPoses(const CapsuleBody& body, PointSetView points) {
  // The visible surface is the front of the body: its axis lies about a torso's depth behind.
  const Eigen::Vector3f root = pointCentroid(points) + Eigen::Vector3f(0.0F, 0.0F, 0.08F);
  std::vector<LocalPose> starts;
  for (double degrees : {10.0, 50.0, 90.0, 170.0}) {
    LocalPose pose = body.standingPose(root);
    setArms(body, degrees * kPi / 180.0, degrees * kPi / 180.0, pose);
    setLegsStraight(body, pose);
    starts.push_back(std::move(pose));
  }
  // One arm raised (overhead or sideways), the other hanging: waving, pointing, reaching.
  for (const auto& [left, right] : {std::pair{170.0, 10.0}, std::pair{10.0, 170.0},
                                    std::pair{90.0, 10.0}, std::pair{10.0, 90.0}}) {
    LocalPose pose = body.standingPose(root);
    setArms(body, left * kPi / 180.0, right * kPi / 180.0, pose);
    setLegsStraight(body, pose);
    starts.push_back(std::move(pose));
  }
  // Hands held together in front of the body (a ready stance, a handshake about to happen).
  LocalPose inFront = body.standingPose(root);
  setArms(body, 10.0 * kPi / 180.0, 10.0 * kPi / 180.0, inFront);
  setLegsStraight(body, inFront);
  setForearms(body, inFront);
  starts.push_back(std::move(inFront));
  return starts;
}

std::optional<LocalPose> sensorPose(const CapsuleBody& body, const SkeletonTrack* sensor,
                                    std::int64_t frame) {
  if (sensor == nullptr || frame >= sensor->frameCount()) return std::nullopt;
  for (TrackingState state : sensor->states(frame))
    if (state == TrackingState::NotTracked) return std::nullopt;
  return body.rig().toLocalPose(sensor->positions(frame));
}

Eigen::Vector3f pointCentroid(PointSetView points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size; ++i)
    sum += Eigen::Vector3d(points.x[i], points.y[i], points.z[i]);
  return (sum / static_cast<double>(std::max<std::size_t>(points.size, 1))).cast<float>();
}

PersonSilhouette silhouetteOf(PointSetView points, const Intrinsics& intrinsics,
                              const SkeletonFittingOptions& options) {
  int cell = options.silhouetteCellPixels;
  if (cell == 0) {
    // About the spacing of the voxel-downsampled points where the person stands.
    double depth = 0.0;
    for (std::size_t i = 0; i < points.size; ++i)
      depth += points.z[i];
    depth = points.size > 0 ? depth / static_cast<double>(points.size) : 2.5;
    const double leaf = std::max(options.voxelLeafMetres, 0.005);
    cell = std::clamp(static_cast<int>(std::lround(leaf * intrinsics.fx / std::max(depth, 0.5))), 1,
                      16);
  }
  return PersonSilhouette::fromPoints(points, intrinsics, cell, 1);
}

Result<CalibratedBody> calibrateBody(const SkeletonFitInput& input,
                                     const SkeletonFittingOptions& options,
                                     std::span<const std::uint8_t> sensorUsable) {
  SEGUE_RETURN_IF_ERROR(options.validate());
  const auto frameCount = static_cast<std::int64_t>(input.clouds.size());
  if (static_cast<std::int64_t>(input.timestamps.size()) != frameCount) {
    return Status(StatusCode::InvalidArgument,
                  input.captureName + ": one timestamp per person cloud is needed");
  }
  auto framesWithPerson = [&](std::int64_t limit) {
    std::vector<std::int64_t> frames;
    const double first = frameCount > 0 ? input.timestamps.front() : 0.0;
    for (std::int64_t f = 0; f < frameCount && static_cast<std::int64_t>(frames.size()) < limit;
         ++f) {
      if (input.timestamps[static_cast<std::size_t>(f)] - first > options.calibrationSeconds &&
          !frames.empty())
        break;
      if (static_cast<int>(input.clouds[static_cast<std::size_t>(f)].size) >= options.minimumPoints)
        frames.push_back(f);
    }
    // Nobody in the first seconds: calibrate on the first frames that show someone.
    for (std::int64_t f = 0; frames.empty() && f < frameCount; ++f) {
      if (static_cast<int>(input.clouds[static_cast<std::size_t>(f)].size) >=
          options.minimumPoints) {
        for (std::int64_t g = f; g < frameCount && static_cast<std::int64_t>(frames.size()) < limit;
             ++g)
          if (static_cast<int>(input.clouds[static_cast<std::size_t>(g)].size) >=
              options.minimumPoints)
            frames.push_back(g);
      }
    }
    return frames;
  };
  const std::vector<std::int64_t> calibration = framesWithPerson(options.calibrationFrameLimit);
  if (calibration.empty()) {
    return Status(StatusCode::InvalidArgument,
                  input.captureName + ": no frame shows a person with at least " +
                      std::to_string(options.minimumPoints) + " points: nothing to fit");
  }
  auto silhouetteFor = [&](std::int64_t f) {
    return input.intrinsics
               ? silhouetteOf(input.clouds[static_cast<std::size_t>(f)], *input.intrinsics, options)
               : PersonSilhouette();
  };

  // Step 1: the person's build. Bones from the sensor skeleton where there is one (a median over
  // its frames), else from the height the calibration frames span; then the height scale (no
  // sensor) and the girth that explain the calibration frames best.
  std::optional<CapsuleBody> body;
  bool bonesFromSensor = false;
  if (options.bonesFromSensor && input.sensor != nullptr && !input.sensor->empty() &&
      input.sensor->jointSet() == JointSet::kinectV1()) {
    std::vector<std::uint8_t> usable(sensorUsable.begin(), sensorUsable.end());
    if (usable.empty()) {
      usable.reserve(input.sensor->allPositions().size());
      for (std::int64_t f = 0; f < input.sensor->frameCount(); ++f)
        for (TrackingState state : input.sensor->states(f))
          usable.push_back(static_cast<std::uint8_t>(state));
    }
    auto rig = Rig::estimate(input.sensor->jointSetPtr(), input.sensor->allPositions(), usable);
    if (rig) {
      auto fromRig = CapsuleBody::fromRig(std::move(rig).value());
      if (fromRig) {
        body = std::move(fromRig).value();
        bonesFromSensor = true;
      }
    }
  }
  std::vector<PersonSilhouette> calibrationSilhouettes;
  std::vector<std::optional<DepthFrame>> calibrationDepth;
  for (std::int64_t f : calibration) {
    calibrationSilhouettes.push_back(silhouetteFor(f));
    calibrationDepth.push_back(depthOf(input, options, f));
  }
  // The first body tried searches every start on every calibration frame; later candidates
  // (another height or girth) start from the poses it found, which is most of the search's cost.
  std::vector<LocalPose> calibrationPoses;
  auto calibrationCost = [&](const CapsuleBody& candidate) {
    ArticulatedFitter fitter(candidate, options.fit);
    double total = 0.0;
    const bool search = calibrationPoses.empty();
    for (std::size_t i = 0; i < calibration.size(); ++i) {
      const PointSetView points = input.clouds[static_cast<std::size_t>(calibration[i])];
      const FitFrameData data{points,
                              &calibrationSilhouettes[i],
                              {},
                              calibrationDepth[i] ? &*calibrationDepth[i] : nullptr,
                              input.floor};
      if (search) {
        std::vector<LocalPose> starts = freshStartPoses(candidate, points);
        if (auto pose = sensorPose(candidate, input.sensor, calibration[i]))
          starts.push_back(*pose);
        Candidate best = bestOf(fitter, starts, data);
        total += best.score;
        calibrationPoses.push_back(std::move(best.fit.pose));
      } else {
        total += fitter.fit(calibrationPoses[i], data).cost.total();
      }
    }
    return total;
  };
  // A few values, then the vertex of the parabola through the best and its neighbours.
  auto bestFactor = [](const std::vector<double>& factors, const std::vector<double>& costs) {
    const auto best =
        static_cast<std::size_t>(std::min_element(costs.begin(), costs.end()) - costs.begin());
    if (best == 0 || best + 1 == factors.size()) return factors[best];
    const double a = costs[best - 1], b = costs[best], c = costs[best + 1];
    const double denominator = a - 2.0 * b + c;
    const double step = factors[best + 1] - factors[best];
    if (!(denominator > 0.0)) return factors[best];
    return factors[best] + 0.5 * step * (a - c) / denominator;
  };
  if (!body) {
    std::vector<PointSetView> calibrationViews;
    for (std::int64_t f : calibration)
      calibrationViews.push_back(input.clouds[static_cast<std::size_t>(f)]);
    const double spanned = heightFromPoints(calibrationViews);
    // Standing on a known floor, the person is as tall as their top is high above it, seen down
    // to the floor or not. Where the feet are seen (the lowest point within twice the band the
    // segmentation removes with the floor) both measures agree (1.717 and 1.721 m on the open
    // stage), and the span is kept; where something hides the legs, only the floor's is right.
    // The height must be an adult's (the range the span is clamped to).
    std::optional<double> fromFloor;
    if (input.floor) {
      const auto heights = heightsAboveFloor(calibrationViews, *input.floor);
      if (heights && heights->lowest > 2.0 * options.floorBandMetres && heights->top >= 1.2 &&
          heights->top <= 2.2)
        fromFloor = heights->top;
    }
    // A person cut off by the image's bottom edge (a close-up of the upper body) spans less
    // than their height: then the heights of adults are searched instead.
    bool cutOff = false;
    if (input.intrinsics && !fromFloor) {
      const Intrinsics& k = *input.intrinsics;
      for (std::int64_t f : calibration) {
        const PointSetView points = input.clouds[static_cast<std::size_t>(f)];
        for (std::size_t i = 0; i < points.size && !cutOff; ++i) {
          const double v = k.fy * points.y[i] / std::max(points.z[i], 0.05F) + k.cy;
          cutOff = v > 0.97 * k.height;
        }
      }
    }
    const double guess = fromFloor ? *fromFloor
                         : cutOff  ? 1.7
                                   : std::clamp(spanned + options.floorBandMetres, 1.2, 2.2);
    const std::vector<double> factors =
        cutOff ? std::vector<double>{0.85, 0.91, 0.97, 1.03, 1.09, 1.15} : std::vector<double>{1.0};
    std::vector<double> costs(factors.size());
    std::vector<std::size_t> order(factors.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      order[k] = k;
    // The middle first: the first body tried searches the starts for the others.
    std::swap(order[0], order[order.size() / 2]);
    for (std::size_t k : order) {
      auto candidate = CapsuleBody::fromHeight(std::clamp(guess * factors[k], 1.0, 2.3));
      costs[k] = candidate ? calibrationCost(*candidate) : std::numeric_limits<double>::infinity();
    }
    const double height = std::clamp(guess * bestFactor(factors, costs), 1.0, 2.3);
    body = CapsuleBody::fromHeight(height).value();
  }
  {
    const std::vector<double> girths{0.6, 0.8, 1.0, 1.2, 1.4};
    std::vector<double> costs(girths.size());
    for (std::size_t k : {2, 0, 1, 3, 4})
      costs[k] = calibrationCost(body->withGirth(girths[k]));
    body = body->withGirth(std::clamp(bestFactor(girths, costs), 0.6, 1.8));
  }

  return CalibratedBody{std::move(body).value(), bonesFromSensor, calibration.front()};
}

SkeletonTracker::SkeletonTracker(CapsuleBody body, const SkeletonFittingOptions& options,
                                 PointSetView firstPoints, std::optional<Eigen::Vector4f> floor)
    : body_(std::make_unique<CapsuleBody>(std::move(body))),
      options_(options),
      fitter_(*body_, options.fit),
      lastJoints_(body_->rig().toPositions(freshStartPoses(*body_, firstPoints).front())),
      tracked_(static_cast<std::size_t>(body_->rig().jointCount()), TrackingState::Tracked),
      notTracked_(static_cast<std::size_t>(body_->rig().jointCount()), TrackingState::NotTracked),
      floor_(floor) {}

FittedFrame SkeletonTracker::track(PointSetView points, const PersonSilhouette* silhouette,
                                   const SkeletonTrack* sensor, std::int64_t sensorFrame,
                                   const DepthFrame* depth) {
  FittedFrame frame;
  frame.points = static_cast<std::int64_t>(points.size);
  auto notTrackedFrame = [&](NotTrackedReason reason) {
    frame.status = FittedFrameStatus::NotTracked;
    frame.reason = reason;
    previous_.reset();
    return frame;
  };
  if (points.empty()) return notTrackedFrame(NotTrackedReason::NoPoints);
  if (static_cast<int>(points.size) < options_.minimumPoints)
    return notTrackedFrame(NotTrackedReason::TooFewPoints);
  const FitFrameData data{points, silhouette,
                          previous_ ? std::span<const Eigen::Vector3f>(lastJoints_)
                                    : std::span<const Eigen::Vector3f>(),
                          depth, floor_};
  std::optional<PoseFit> chosen;
  bool fresh = false;
  if (previous_) {
    PoseFit fit = fitter_.fit(*previous_, data);
    if (!lost(fit.cost, options_)) chosen = std::move(fit);
  }
  if (!chosen) {
    std::vector<LocalPose> starts = freshStartPoses(*body_, points);
    if (auto pose = sensorPose(*body_, sensor, sensorFrame)) starts.push_back(*pose);
    if (previous_) {
      // The last pose, moved onto this frame's points (a person who stepped aside), and the
      // last pose with the arms reset to each start's (an arm caught in a wrong fold).
      LocalPose moved = *previous_;
      moved.rootTranslation += pointCentroid(points) - previousCentroid_;
      const std::size_t standing = starts.size();
      for (std::size_t s = 0; s < std::min<std::size_t>(standing, 4); ++s) {
        LocalPose armsReset = moved;
        for (int shoulder :
             {static_cast<int>(J::ShoulderLeft), static_cast<int>(J::ShoulderRight)}) {
          for (int j = shoulder; j < shoulder + 4; ++j)
            armsReset.localRotations[static_cast<std::size_t>(j)] =
                starts[s].localRotations[static_cast<std::size_t>(j)];
        }
        starts.push_back(std::move(armsReset));
      }
      starts.push_back(std::move(moved));
    }
    Candidate best = bestOf(fitter_, starts, data);
    if (!lost(best.fit.cost, options_)) {
      chosen = std::move(best.fit);
      fresh = true;
    } else {
      frame.meanSurfaceMetres = best.fit.cost.meanSurfaceMetres;
      frame.outsideFraction = best.fit.cost.outsideFraction;
      frame.unexplainedFraction = best.fit.cost.unexplainedFraction;
      return notTrackedFrame(NotTrackedReason::PoorFit);
    }
  }
  frame.status = fresh ? FittedFrameStatus::Reinitialised : FittedFrameStatus::Tracked;
  frame.meanSurfaceMetres = chosen->cost.meanSurfaceMetres;
  frame.outsideFraction = chosen->cost.outsideFraction;
  frame.unexplainedFraction = chosen->cost.unexplainedFraction;
  frame.iterations = chosen->iterations;
  lastJoints_ = chosen->joints;
  previous_ = chosen->pose;
  previousCentroid_ = pointCentroid(points);
  return frame;
}

const std::vector<TrackingState>& SkeletonTracker::states(const FittedFrame& frame) const {
  return frame.status == FittedFrameStatus::NotTracked ? notTracked_ : tracked_;
}

Result<SkeletonFit> fitSkeletonTrack(const SkeletonFitInput& input,
                                     const SkeletonFittingOptions& options,
                                     const ProgressReporter& progress) {
  const auto start = std::chrono::steady_clock::now();
  // Step 1 (checks the options and the input too).
  auto calibrated = calibrateBody(input, options);
  if (!calibrated) return calibrated.status();
  const auto frameCount = static_cast<std::int64_t>(input.clouds.size());
  const bool bonesFromSensor = calibrated->bonesFromSensor;
  const std::int64_t firstFrame = calibrated->firstFrame;
  SkeletonTracker tracker(std::move(calibrated->body), options,
                          input.clouds[static_cast<std::size_t>(firstFrame)], input.floor);

  // Step 2: every frame, from the previous fit; a fresh start where tracking is lost.
  SkeletonFit out{SkeletonTrack("fitted", TrackRole::Fitted, sharedJointSet(JointSet::kinectV1())),
                  {},
                  {},
                  tracker.body()};
  out.frames.resize(static_cast<std::size_t>(frameCount));
  out.track.reserve(frameCount);
  const int jointCount = tracker.body().rig().jointCount();
  std::vector<float> ones(static_cast<std::size_t>(jointCount), 1.0F),
      zeros(static_cast<std::size_t>(jointCount), 0.0F);
  double surfaceSum = 0.0;
  for (std::int64_t f = 0; f < frameCount; ++f) {
    if (progress.cancelled()) return Status(StatusCode::Cancelled, "fitting cancelled");
    if (f % 30 == 0) {
      progress.report(
          static_cast<double>(f) / static_cast<double>(std::max<std::int64_t>(frameCount, 1)),
          "fitting " + input.captureName);
    }
    const PointSetView points = input.clouds[static_cast<std::size_t>(f)];
    // The silhouette only where the tracker fits.
    const bool fittable = !points.empty() && static_cast<int>(points.size) >= options.minimumPoints;
    const PersonSilhouette silhouette = input.intrinsics && fittable
                                            ? silhouetteOf(points, *input.intrinsics, options)
                                            : PersonSilhouette();
    const std::optional<DepthFrame> depth = fittable ? depthOf(input, options, f) : std::nullopt;
    FittedFrame& frame = out.frames[static_cast<std::size_t>(f)];
    frame = tracker.track(points, &silhouette, input.sensor, f, depth ? &*depth : nullptr);
    const bool fitted = frame.status != FittedFrameStatus::NotTracked;
    if (fitted) surfaceSum += frame.meanSurfaceMetres;
    out.track.appendFrame(input.timestamps[static_cast<std::size_t>(f)], tracker.joints(),
                          tracker.states(frame), fitted ? ones : zeros);
  }

  SkeletonFitSummary& s = out.summary;
  s.frames = frameCount;
  for (const FittedFrame& frame : out.frames) {
    if (frame.status == FittedFrameStatus::Tracked) ++s.tracked;
    if (frame.status == FittedFrameStatus::Reinitialised) ++s.reinitialised;
    if (frame.status == FittedFrameStatus::NotTracked) ++s.notTracked;
  }
  const std::int64_t fittedFrames = s.tracked + s.reinitialised;
  s.meanSurfaceMetres = fittedFrames > 0 ? surfaceSum / static_cast<double>(fittedFrames) : 0.0;
  s.fitSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.heightMetres = tracker.body().height();
  s.girth = tracker.body().girth();
  s.bonesFromSensor = bonesFromSensor;
  progress.report(1.0, "fitted " + input.captureName);
  return out;
}

}  // namespace segue
