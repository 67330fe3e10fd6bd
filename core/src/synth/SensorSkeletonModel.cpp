#include "segue/synth/SensorSkeletonModel.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "segue/synth/Random.h"
#include "segue/synth/RayCasting.h"

namespace segue {
namespace {

using Eigen::Vector3d;
using J = SynthJoint;

constexpr double kDeg = M_PI / 180.0;
constexpr double kDriftSmoothingSeconds = 0.5;  // makes the wander's velocity continuous
constexpr double kRefractorySeconds = 0.2;      // a limb recovers before failing again

// Jitter and drift grow from the torso toward the extremities, as in Kinect v1 recordings.
constexpr std::array<double, J::Count> kJointNoiseScale{
    1.0, 1.0, 1.0, 1.0,  // hip centre, spine, shoulder centre, head
    1.2, 1.6, 2.0, 2.6,  // left arm
    1.2, 1.6, 2.0, 2.6,  // right arm
    1.2, 1.6, 2.0, 2.6,  // left leg
    1.2, 1.6, 2.0, 2.6,  // right leg
};

double ramp(double value, double zeroAt, double oneAt) {
  return std::clamp((value - zeroAt) / (oneAt - zeroAt), 0.0, 1.0);
}

bool isArm(SensorLimb limb) {
  return limb == SensorLimb::LeftArm || limb == SensorLimb::RightArm;
}

// First joint of the limb's chain: shoulder or hip.
int limbRoot(SensorLimb limb) {
  switch (limb) {
    case SensorLimb::LeftArm:
      return J::ShoulderLeft;
    case SensorLimb::RightArm:
      return J::ShoulderRight;
    case SensorLimb::LeftLeg:
      return J::HipLeft;
    case SensorLimb::RightLeg:
      return J::HipRight;
  }
  return J::ShoulderLeft;
}

SensorLimb otherLimb(SensorLimb limb) {
  switch (limb) {
    case SensorLimb::LeftArm:
      return SensorLimb::RightArm;
    case SensorLimb::RightArm:
      return SensorLimb::LeftArm;
    case SensorLimb::LeftLeg:
      return SensorLimb::RightLeg;
    case SensorLimb::RightLeg:
      return SensorLimb::LeftLeg;
  }
  return limb;
}

const BodyPrimitive& primitive(const std::vector<BodyPrimitive>& primitives, BodyPart part) {
  return primitives[static_cast<std::size_t>(part)];
}

// True when the torso or head lies between the camera and the point.
bool hiddenByBody(const std::vector<BodyPrimitive>& primitives, const Vector3d& point) {
  if (point.z() <= 0.0) return false;
  const Vector3d direction = point / point.z();
  for (BodyPart part : {BodyPart::Chest, BodyPart::Abdomen, BodyPart::Pelvis, BodyPart::Head}) {
    RayHit hit;
    if (intersectPrimitive(Vector3d::Zero(), direction, primitive(primitives, part), 0.0, hit) &&
        hit.t < point.z() - 0.03) {
      return true;
    }
  }
  return false;
}

struct Draws {
  Xoshiro256& rng;
  // Index chosen with probability proportional to its weight.
  template <std::size_t N>
  std::size_t pick(const std::array<double, N>& weights) {
    double total = 0.0;
    for (double w : weights)
      total += w;
    double x = rng.uniform() * total;
    for (std::size_t i = 0; i < N; ++i) {
      if (x < weights[i]) return i;
      x -= weights[i];
    }
    return N - 1;
  }
};

SensorErrorMode chooseMode(SensorLimb limb, const LimbDifficulty& d, Draws& draws) {
  // Spontaneous failures (no hard pose) are freezes, collapses and, for legs, swaps.
  if (isArm(limb)) {
    const std::array<double, 4> weights{d.torsoContact, d.headContact, d.pointing + 0.15,
                                        d.hidden + 0.15};
    constexpr std::array<SensorErrorMode, 4> modes{
        SensorErrorMode::HandIntoTorso, SensorErrorMode::HandIntoHead, SensorErrorMode::ArmCollapse,
        SensorErrorMode::LimbFreeze};
    return modes[draws.pick(weights)];
  }
  const std::array<double, 3> weights{0.4 * d.legs + 0.1, 0.6 * d.legs + 0.1, 0.1};
  constexpr std::array<SensorErrorMode, 3> modes{
      SensorErrorMode::LegSwap, SensorErrorMode::LegCollapse, SensorErrorMode::LimbFreeze};
  return modes[draws.pick(weights)];
}

// Moves the joints a run corrupts in `out` (which starts as the truth of frame f). `weight`
// eases the first and last frame of a run.
void applyRun(const SensorErrorRun& run, double weight, std::span<const Eigen::Vector3f> truth,
              std::span<const Eigen::Vector3f> truthAtRunStart,
              const std::vector<BodyPrimitive>& primitives, std::array<Vector3d, J::Count>& out) {
  const int root = limbRoot(run.limb);
  auto at = [&](int j) { return truth[static_cast<std::size_t>(j)].cast<double>(); };
  auto move = [&](int j, const Vector3d& delta, double share) {
    out[static_cast<std::size_t>(j)] += weight * share * delta;
  };
  const int elbow = root + 1;
  const int wrist = root + 2;
  const int hand = root + 3;
  switch (run.mode) {
    case SensorErrorMode::HandIntoTorso: {
      // Halfway between the nearest torso surface and that torso part's centre: where the
      // tracker's blob centroid ends up when hand and belly merge.
      const Vector3d h = at(hand);
      const BodyPrimitive* nearest = nullptr;
      double best = INFINITY;
      for (BodyPart part : {BodyPart::Chest, BodyPart::Abdomen, BodyPart::Pelvis}) {
        const double d = primitive(primitives, part).signedDistance(h);
        if (d < best) {
          best = d;
          nearest = &primitive(primitives, part);
        }
      }
      const Vector3d radial = h - nearest->centre;
      const double k = (nearest->axes.transpose() * radial).cwiseQuotient(nearest->radii).norm();
      const Vector3d surface = k > 1e-9 ? Vector3d(nearest->centre + radial / k) : nearest->centre;
      const Vector3d delta = 0.5 * (surface + nearest->centre) - h;
      move(hand, delta, 1.0);
      move(wrist, delta, 0.7);
      move(elbow, delta, 0.3);
      break;
    }
    case SensorErrorMode::HandIntoHead: {
      const Vector3d c = primitive(primitives, BodyPart::Head).centre;
      const Vector3d h = at(hand);
      const Vector3d target = c + (h - c).normalized() * 0.06;
      const Vector3d delta = target - h;
      move(hand, delta, 1.0);
      move(wrist, delta, 0.8);
      move(elbow, delta, 0.4);
      break;
    }
    case SensorErrorMode::ArmCollapse: {
      const Vector3d e = at(elbow);
      move(wrist, (e + 0.3 * (at(wrist) - e)) - at(wrist), 1.0);
      move(hand, (e + 0.4 * (at(hand) - e)) - at(hand), 1.0);
      break;
    }
    case SensorErrorMode::LimbFreeze:
      for (int j = root + 1; j <= root + 3; ++j) {
        move(j, truthAtRunStart[static_cast<std::size_t>(j)].cast<double>() - at(j), 1.0);
      }
      break;
    case SensorErrorMode::LegSwap:
      for (int offset = 1; offset <= 3; ++offset) {
        const int left = J::HipLeft + offset;
        const int right = J::HipRight + offset;
        move(left, at(right) - at(left), 1.0);
        move(right, at(left) - at(right), 1.0);
      }
      break;
    case SensorErrorMode::LegCollapse: {
      const int other = limbRoot(otherLimb(run.limb));
      const Vector3d aside = (at(root) - at(other)).normalized() * 0.04;
      for (int offset = 1; offset <= 3; ++offset) {
        move(root + offset, at(other + offset) + aside - at(root + offset), 1.0);
      }
      break;
    }
  }
}

// Joints a run corrupts (and flags).
void runJoints(const SensorErrorRun& run, std::vector<int>& joints) {
  joints.clear();
  const int root = limbRoot(run.limb);
  switch (run.mode) {
    case SensorErrorMode::ArmCollapse:
      joints = {root + 2, root + 3};
      break;
    case SensorErrorMode::LegSwap:
      joints = {J::KneeLeft, J::AnkleLeft, J::FootLeft, J::KneeRight, J::AnkleRight, J::FootRight};
      break;
    default:
      joints = {root + 1, root + 2, root + 3};
      break;
  }
}

}  // namespace

const char* toString(SensorLimb limb) {
  switch (limb) {
    case SensorLimb::LeftArm:
      return "left arm";
    case SensorLimb::RightArm:
      return "right arm";
    case SensorLimb::LeftLeg:
      return "left leg";
    case SensorLimb::RightLeg:
      return "right leg";
  }
  return "limb";
}

const char* toString(SensorErrorMode mode) {
  switch (mode) {
    case SensorErrorMode::HandIntoTorso:
      return "hand into torso";
    case SensorErrorMode::HandIntoHead:
      return "hand into head";
    case SensorErrorMode::ArmCollapse:
      return "arm collapse";
    case SensorErrorMode::LimbFreeze:
      return "limb freeze";
    case SensorErrorMode::LegSwap:
      return "leg swap";
    case SensorErrorMode::LegCollapse:
      return "leg collapse";
  }
  return "error";
}

Status SensorErrorParameters::validate() const {
  auto check = [](bool ok, const char* what) {
    return ok ? Status::ok()
              : Status(StatusCode::InvalidArgument, std::string("sensor errors: ") + what);
  };
  SEGUE_RETURN_IF_ERROR(check(severity >= 0.0 && severity <= 5.0, "severity must be in 0..5"));
  SEGUE_RETURN_IF_ERROR(
      check(jitterMetres >= 0.0 && jitterMetres <= 0.1, "jitter must be in 0..0.1 m"));
  SEGUE_RETURN_IF_ERROR(
      check(driftMetres >= 0.0 && driftMetres <= 0.2, "drift must be in 0..0.2 m"));
  SEGUE_RETURN_IF_ERROR(
      check(driftSeconds >= 0.05 && driftSeconds <= 60.0, "drift time must be in 0.05..60 s"));
  SEGUE_RETURN_IF_ERROR(
      check(surfacePull >= 0.0 && surfacePull <= 1.5, "surface pull must be in 0..1.5"));
  SEGUE_RETURN_IF_ERROR(check(spontaneousRunsPerSecond >= 0.0 && spontaneousRunsPerSecond <= 10.0,
                              "spontaneous run rate must be in 0..10 /s"));
  SEGUE_RETURN_IF_ERROR(check(poseRunsPerSecond >= 0.0 && poseRunsPerSecond <= 20.0,
                              "pose run rate must be in 0..20 /s"));
  SEGUE_RETURN_IF_ERROR(
      check(runMeanSeconds >= 0.05 && runMeanSeconds <= 10.0, "run length must be in 0.05..10 s"));
  SEGUE_RETURN_IF_ERROR(check(inferredProbability >= 0.0 && inferredProbability <= 1.0,
                              "inferred probability must be in 0..1"));
  return Status::ok();
}

double LimbDifficulty::overall() const {
  return std::max({torsoContact, headContact, hidden, pointing, legs});
}

LimbDifficulty limbDifficulty(std::span<const Eigen::Vector3f> joints,
                              const std::vector<BodyPrimitive>& primitives, SensorLimb limb) {
  LimbDifficulty d;
  auto at = [&](int j) { return joints[static_cast<std::size_t>(j)].cast<double>(); };
  const int root = limbRoot(limb);
  if (isArm(limb)) {
    const Vector3d shoulder = at(root);
    const Vector3d elbow = at(root + 1);
    const Vector3d wrist = at(root + 2);
    const Vector3d hand = at(root + 3);
    double torso = INFINITY;
    for (BodyPart part : {BodyPart::Chest, BodyPart::Abdomen, BodyPart::Pelvis}) {
      torso = std::min(torso, primitive(primitives, part).signedDistance(hand));
    }
    const double handsApart = (hand - at(limbRoot(otherLimb(limb)) + 3)).norm();
    // Hands together read as one blob in front of the belly.
    d.torsoContact = std::max(ramp(torso, 0.15, 0.03), 0.6 * ramp(handsApart, 0.12, 0.03));
    const BodyPrimitive& head = primitive(primitives, BodyPart::Head);
    const double toHead = std::min(
        {head.signedDistance(elbow), head.signedDistance(wrist), head.signedDistance(hand)});
    // Raised above the head, the arm's end is often taken into the head's blob.
    const Eigen::Vector3d up = (at(J::Head) - at(J::ShoulderCenter)).normalized();
    const double aboveHead = (hand - at(J::Head)).dot(up);
    d.headContact = std::max(ramp(toHead, 0.12, 0.02), 0.5 * ramp(aboveHead, 0.05, 0.25));
    d.hidden = hiddenByBody(primitives, hand) || hiddenByBody(primitives, wrist) ? 1.0 : 0.0;
    // An arm along the line of sight shows the camera little more than a blob.
    const Vector3d view = elbow.normalized();
    const double alongView = std::max(std::abs((hand - elbow).normalized().dot(view)),
                                      std::abs((elbow - shoulder).normalized().dot(view)));
    d.pointing = ramp(alongView, 0.8, 0.95);
  } else {
    const Vector3d thigh = (at(root + 1) - at(root)).normalized();
    const Vector3d shank = (at(root + 2) - at(root + 1)).normalized();
    const double kneeBend = std::acos(std::clamp(thigh.dot(shank), -1.0, 1.0));
    const double kneesApart = (at(J::KneeLeft) - at(J::KneeRight)).norm();
    d.legs = std::max(ramp(kneeBend, 25.0 * kDeg, 60.0 * kDeg), ramp(kneesApart, 0.16, 0.08));
  }
  return d;
}

SensorSkeleton makeSensorSkeleton(const SkeletonTrack& truth, const BodyModel& body,
                                  const SensorErrorParameters& parameters, std::uint64_t seed,
                                  std::string name) {
  const std::int64_t frames = truth.frameCount();
  const double dt = frames > 1 ? (truth.timestamp(frames - 1) - truth.timestamp(0)) /
                                     static_cast<double>(frames - 1)
                               : 1.0 / 30.0;
  SensorSkeleton result{SkeletonTrack::zeros(std::move(name), TrackRole::Sensor,
                                             truth.jointSetPtr(), frames, 1.0 / dt),
                        {}};
  SkeletonTrack& track = result.track;
  track.timestamps() = truth.timestamps();
  const double severity = parameters.severity;

  // Drift: an Ornstein-Uhlenbeck wander per joint and axis, low-pass filtered; the input
  // spread is raised so the filtered output has the configured stationary sd.
  const double tau = parameters.driftSeconds;
  const double decay = std::exp(-dt / tau);
  const double smoothing = 1.0 - std::exp(-dt / kDriftSmoothingSeconds);
  const double driftInput =
      parameters.driftMetres * std::sqrt((tau + kDriftSmoothingSeconds) / tau);
  Xoshiro256 driftRng(streamSeed(seed, SynthStream::SensorDrift));
  std::array<Vector3d, J::Count> wander{};
  std::array<Vector3d, J::Count> drift{};
  for (int j = 0; j < J::Count; ++j) {
    for (int axis = 0; axis < 3; ++axis)
      wander[j][axis] = driftInput * driftRng.normal();
    drift[j] = wander[j] * std::sqrt(tau / (tau + kDriftSmoothingSeconds));
  }

  Xoshiro256 runRng(streamSeed(seed, SynthStream::SensorRuns));
  Draws draws{runRng};
  std::array<std::int64_t, 4> busyUntil{-1, -1, -1, -1};
  std::array<int, 4> activeRun{-1, -1, -1, -1};
  const auto refractory = static_cast<std::int64_t>(std::lround(kRefractorySeconds / dt));
  std::vector<BodyPrimitive> primitives;
  std::vector<int> corrupted;
  std::array<Vector3d, J::Count> position{};
  std::array<bool, J::Count> inferred{};

  const bool runsPossible = severity > 0.0 && (parameters.spontaneousRunsPerSecond > 0.0 ||
                                               parameters.poseRunsPerSecond > 0.0);
  for (std::int64_t f = 0; f < frames; ++f) {
    const auto joints = truth.positions(f);
    for (int j = 0; j < J::Count; ++j)
      position[j] = joints[static_cast<std::size_t>(j)].cast<double>();
    inferred.fill(false);

    if (runsPossible) {
      // Bad runs: each free limb may start one, at a rate set by how hard its pose is.
      bodyPrimitives(body, joints, primitives);
      for (int l = 0; l < 4; ++l) {
        const auto limb = static_cast<SensorLimb>(l);
        const double draw = runRng.uniform();
        if (activeRun[l] >= 0 &&
            f > result.runs[static_cast<std::size_t>(activeRun[l])].lastFrame) {
          activeRun[l] = -1;
        }
        if (f <= busyUntil[l]) continue;
        const LimbDifficulty difficulty = limbDifficulty(joints, primitives, limb);
        const double rate = severity * (parameters.spontaneousRunsPerSecond +
                                        parameters.poseRunsPerSecond * difficulty.overall());
        if (draw >= 1.0 - std::exp(-rate * dt)) continue;
        SensorErrorRun run;
        run.limb = limb;
        run.mode = chooseMode(limb, difficulty, draws);
        const double seconds = std::clamp(
            parameters.runMeanSeconds * std::exp(0.5 * runRng.normal() - 0.125), 0.15, 4.0);
        run.firstFrame = f;
        run.lastFrame =
            std::min(frames - 1, f + std::max<std::int64_t>(2, std::lround(seconds / dt)) - 1);
        run.flaggedInferred = runRng.uniform() < parameters.inferredProbability;
        const int index = static_cast<int>(result.runs.size());
        result.runs.push_back(run);
        busyUntil[l] = run.lastFrame + refractory;
        activeRun[l] = index;
        if (run.mode == SensorErrorMode::LegSwap) {  // a swap takes both legs
          const int other = static_cast<int>(otherLimb(limb));
          busyUntil[other] = std::max(busyUntil[other], busyUntil[l]);
        }
      }
      for (int l = 0; l < 4; ++l) {
        if (activeRun[l] < 0) continue;
        const SensorErrorRun& run = result.runs[static_cast<std::size_t>(activeRun[l])];
        if (f < run.firstFrame || f > run.lastFrame) continue;
        const double weight = std::min({1.0, 0.5 * static_cast<double>(f - run.firstFrame + 1),
                                        0.5 * static_cast<double>(run.lastFrame - f + 1)});
        applyRun(run, weight, joints, truth.positions(run.firstFrame), primitives, position);
        if (run.flaggedInferred) {
          runJoints(run, corrupted);
          for (int j : corrupted)
            inferred[static_cast<std::size_t>(j)] = true;
        }
      }
    }

    // Small errors on every joint: drift, jitter, and the pull toward the visible surface.
    Xoshiro256 jitterRng(
        streamSeed(seed, SynthStream::SensorJitter, static_cast<std::uint64_t>(f)));
    auto out = track.positions(f);
    auto states = track.states(f);
    auto confidences = track.confidences(f);
    for (int j = 0; j < J::Count; ++j) {
      const auto sj = static_cast<std::size_t>(j);
      Vector3d noise;
      for (int axis = 0; axis < 3; ++axis) {
        wander[sj][axis] = decay * wander[sj][axis] +
                           std::sqrt(1.0 - decay * decay) * driftInput * driftRng.normal();
        noise[axis] = jitterRng.normal();
      }
      drift[sj] += smoothing * (wander[sj] - drift[sj]);
      const double scale = severity * kJointNoiseScale[sj];
      Vector3d p = position[sj];
      if (p.norm() > 1e-9) {
        p -= severity * parameters.surfacePull * body.fleshDepth(j) * p.normalized();
      }
      p += scale * (drift[sj] + parameters.jitterMetres * noise);
      out[sj] = p.cast<float>();
      states[sj] = inferred[sj] ? TrackingState::Inferred : TrackingState::Tracked;
      confidences[sj] = inferred[sj] ? 0.5F : 1.0F;
    }
  }
  return result;
}

}  // namespace segue
