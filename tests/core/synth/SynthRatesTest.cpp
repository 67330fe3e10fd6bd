// How often the sensor skeleton is badly wrong at the default severity, per motion, and the
// the motion-graph paper fit measure (mean distance from the person's points to the nearest joint)
// for the truth and the sensor tracks. Prints the table docs/synthetic-captures.md quotes.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "segue/synth/SyntheticCapture.h"

namespace segue {
namespace {

struct MotionRates {
  double badFrames = 0.0;        // frames with a joint more than 0.1 m from the truth
  double inferredSamples = 0.0;  // joint samples flagged inferred
  double truthFit = 0.0;         // frames whose mean point-to-nearest-joint distance < 0.1 m
  double sensorFit = 0.0;
  double truthMean = 0.0;  // that distance, averaged over the sampled frames
  double sensorMean = 0.0;
  double sensorMeanBad = 0.0;   // the sensor's fit distance on frames with a badly wrong joint
  double sensorMeanGood = 0.0;  // and on the others
  std::size_t runs = 0;
};

// Mean over the person's points of the distance to the nearest of the track's joints.
double meanNearestJoint(const std::vector<Eigen::Vector3f>& points,
                        std::span<const Eigen::Vector3f> joints) {
  double sum = 0.0;
  for (const Eigen::Vector3f& p : points) {
    float best = 1e30F;
    for (const Eigen::Vector3f& j : joints)
      best = std::min(best, (p - j).squaredNorm());
    sum += std::sqrt(static_cast<double>(best));
  }
  return points.empty() ? 0.0 : sum / static_cast<double>(points.size());
}

MotionRates measure(const std::string& motion, std::uint64_t seed) {
  SynthSpec spec;
  spec.motion = motion;
  spec.durationSeconds = 20.0;
  spec.seed = seed;
  auto made = makeSyntheticCapture(spec);
  EXPECT_TRUE(made.isOk());
  const SyntheticCapture& c = *made;
  const SkeletonTrack& truth = *c.capture.track(TrackRole::GroundTruth);
  const SkeletonTrack& sensor = *c.capture.track(TrackRole::Sensor);
  MotionRates rates;
  rates.runs = c.sensorErrorRuns.size();
  const std::int64_t frames = truth.frameCount();
  std::vector<bool> badFrame(static_cast<std::size_t>(frames), false);
  for (std::int64_t f = 0; f < frames; ++f) {
    bool bad = false;
    for (int j = 0; j < truth.jointCount(); ++j) {
      bad = bad || (sensor.position(f, j) - truth.position(f, j)).norm() > 0.1F;
    }
    badFrame[static_cast<std::size_t>(f)] = bad;
    rates.badFrames += bad ? 1.0 : 0.0;
  }
  rates.badFrames /= static_cast<double>(frames);
  const TrackingStatistics stats = sensor.statistics();
  rates.inferredSamples = static_cast<double>(stats.inferred) /
                          static_cast<double>(stats.tracked + stats.inferred + stats.notTracked);

  // The fit measure on the person's points (the renderer's labels give an exact segmentation).
  RenderWorkspace workspace;
  std::vector<Eigen::Vector3f> person;
  const Intrinsics k = spec.camera.intrinsics;
  int sampled = 0;
  int sampledBad = 0;
  for (std::int64_t f = 0; f < frames; f += 5) {
    auto depth = c.scene->renderFrame(f, workspace);
    EXPECT_TRUE(depth.isOk());
    person.clear();
    for (int v = 0; v < k.height; v += 2) {
      for (int u = 0; u < k.width; u += 2) {
        const auto i = static_cast<std::size_t>(v * k.width + u);
        const int label = workspace.surfaces()[i];
        const std::uint16_t mm = depth->millimetres()[i];
        if (mm == 0 || label < 0 || label >= kBodyPrimitiveCount) continue;
        person.push_back(k.unproject(u, v, mm * 0.001));
      }
    }
    const double t = meanNearestJoint(person, truth.positions(f));
    const double s = meanNearestJoint(person, sensor.positions(f));
    rates.truthMean += t;
    rates.sensorMean += s;
    rates.truthFit += t < 0.1 ? 1.0 : 0.0;
    rates.sensorFit += s < 0.1 ? 1.0 : 0.0;
    (badFrame[static_cast<std::size_t>(f)] ? rates.sensorMeanBad : rates.sensorMeanGood) += s;
    sampledBad += badFrame[static_cast<std::size_t>(f)] ? 1 : 0;
    ++sampled;
  }
  rates.sensorMeanBad /= std::max(1, sampledBad);
  rates.sensorMeanGood /= std::max(1, sampled - sampledBad);
  rates.truthMean /= sampled;
  rates.sensorMean /= sampled;
  rates.truthFit /= sampled;
  rates.sensorFit /= sampled;
  return rates;
}

TEST(SynthRates, DefaultSeverityGivesReestimationWorkToDo) {
  std::printf("%-27s %5s %8s %9s %10s %11s %7s %8s %8s %8s\n", "motion", "runs", "bad_frm%",
              "inferred%", "truth<0.1%", "sensor<0.1%", "truth_m", "sensor_m", "s_bad_m",
              "s_good_m");
  double badSum = 0.0;
  std::uint64_t seed = 1001;
  for (const MotionInfo& info : motionCatalogue()) {
    const MotionRates r = measure(info.name, seed++);
    std::printf("%-27s %5zu %8.1f %9.1f %10.1f %11.1f %7.3f %8.3f %8.3f %8.3f\n", info.name, r.runs,
                100.0 * r.badFrames, 100.0 * r.inferredSamples, 100.0 * r.truthFit,
                100.0 * r.sensorFit, r.truthMean, r.sensorMean, r.sensorMeanBad, r.sensorMeanGood);
    EXPECT_GE(r.runs, 2U) << info.name;
    EXPECT_GT(r.badFrames, 0.05) << info.name;
    EXPECT_LT(r.badFrames, 0.9) << info.name;
    // Badly wrong frames fit their cloud worse: the signal exemplar re-estimation relies on.
    EXPECT_GT(r.sensorMeanBad, r.sensorMeanGood) << info.name;
    badSum += r.badFrames;
  }
  EXPECT_GT(badSum / static_cast<double>(motionCatalogue().size()), 0.2);
}

}  // namespace
}  // namespace segue
