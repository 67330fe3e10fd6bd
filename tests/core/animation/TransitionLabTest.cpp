#include "segue/animation/TransitionLab.h"

#include <gtest/gtest.h>

#include "AnimationFixtures.h"

namespace segue {
namespace {

int variantIndex(const TransitionLabResult& result, const std::string& name) {
  for (std::size_t v = 0; v < result.variants.size(); ++v) {
    if (result.variants[v].name == name) return static_cast<int>(v);
  }
  return -1;
}

TEST(TransitionLab, MeasuresEveryPairFractionAndMethod) {
  // Two of the procedural greetings clips (two ordered pairs) keep the test quick.
  auto full = test::greetingsLibrary();
  auto library = std::make_shared<const ClipLibrary>(
      ClipLibrary::fromClips(full->rigPtr(), {full->clipPtr(1), full->clipPtr(3)}).value());
  auto similarity =
      std::make_shared<const ClipSimilarity>(ClipSimilarity::compute(*library).value());
  TransitionLabParameters parameters;
  parameters.triggerFractions = {0.2, 0.5, 0.8, 1.0};
  const auto result = runTransitionLab(library, similarity, parameters);
  ASSERT_TRUE(result.isOk()) << result.status().describe();
  const std::size_t variants = parameters.variants.size();
  ASSERT_EQ(result->rows.size(), 2U * 4U * variants);

  const int immediate = variantIndex(*result, "immediate");
  const int crossfade = variantIndex(*result, "crossfade");
  const int blend = variantIndex(*result, "blend");
  const int policy = variantIndex(*result, "policy");
  const int positions = variantIndex(*result, "crossfade-positions");
  const int inertial = variantIndex(*result, "inertialization");
  for (const LabRow& row : result->rows) {
    const LabVariant& variant = result->variants[static_cast<std::size_t>(row.variant)];
    if (variant.space == PoseSpace::LocalRotations) {
      EXPECT_LT(row.metrics.boneLengthError, 1e-5);
    }
    // The same window for every method of a case.
    const LabRow& first = result->rows[(&row - result->rows.data()) / variants * variants];
    EXPECT_EQ(row.metrics.windowStart, first.metrics.windowStart);
    EXPECT_EQ(row.metrics.samples, first.metrics.samples);
  }
  // Mid-clip, a plain switch bounces far more than a fade or an inertialized switch, and the
  // position blend shortens bones.
  EXPECT_GT(result->mean(immediate, 1, LabMetric::Bounce),
            3.0 * result->mean(crossfade, 1, LabMetric::Bounce));
  EXPECT_GT(result->mean(immediate, 1, LabMetric::Bounce),
            3.0 * result->mean(inertial, 1, LabMetric::Bounce));
  EXPECT_GT(result->mean(positions, 1, LabMetric::BoneLengthError), 0.005);
  // The policy is blend below T = 0.6 and cross-fade above.
  for (LabMetric metric : {LabMetric::Bounce, LabMetric::JerkEnergy, LabMetric::NaturalnessMean}) {
    EXPECT_DOUBLE_EQ(result->mean(policy, 0, metric), result->mean(blend, 0, metric));
    EXPECT_DOUBLE_EQ(result->mean(policy, 1, metric), result->mean(blend, 1, metric));
    EXPECT_DOUBLE_EQ(result->mean(policy, 2, metric), result->mean(crossfade, 2, metric));
  }
  // At s = 1 every fade has length 0: cross-fade, blend and immediate coincide.
  EXPECT_NEAR(result->mean(crossfade, 3, LabMetric::Bounce),
              result->mean(immediate, 3, LabMetric::Bounce), 1e-9);
  EXPECT_NEAR(result->mean(blend, 3, LabMetric::Bounce),
              result->mean(immediate, 3, LabMetric::Bounce), 1e-9);
  EXPECT_EQ(result->crossovers.size(), static_cast<std::size_t>(kLabMetricCount));

  // Deterministic whatever the threads did.
  const auto again = runTransitionLab(library, similarity, parameters);
  ASSERT_TRUE(again.isOk());
  EXPECT_EQ(formatLabTable(*result), formatLabTable(*again));
  EXPECT_EQ(formatLabJson(*result, parameters), formatLabJson(*again, parameters));
  const std::string summary = formatLabSummary(*result);
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 1 + static_cast<long>(variants) * 4);
}

TEST(TransitionLab, CrossoverIsWhereCrossFadeStopsLosing) {
  TransitionLabResult result;
  result.fractions = {0.0, 0.25, 0.5, 0.75, 1.0};
  result.variants = {{"crossfade", TransitionMethod::CrossFade},
                     {"blend", TransitionMethod::Blend}};
  const std::vector<double> crossfade{5, 4, 3, 1, 1};
  const std::vector<double> blend{4, 4, 2, 2, 1};
  result.means.assign(2 * 5 * kLabMetricCount, 0.0);
  for (int f = 0; f < 5; ++f) {
    result.means[static_cast<std::size_t>((0 * 5 + f) * kLabMetricCount)] =
        crossfade[static_cast<std::size_t>(f)];
    result.means[static_cast<std::size_t>((1 * 5 + f) * kLabMetricCount)] =
        blend[static_cast<std::size_t>(f)];
    // Jerk: blend always better; sliding: always equal.
    result.means[static_cast<std::size_t>((0 * 5 + f) * kLabMetricCount + 1)] = 2.0;
    result.means[static_cast<std::size_t>((1 * 5 + f) * kLabMetricCount + 1)] = 1.0;
  }
  const auto crossovers = labCrossovers(result);
  ASSERT_EQ(crossovers.size(), static_cast<std::size_t>(kLabMetricCount));
  EXPECT_EQ(crossovers[0].metric, LabMetric::Bounce);
  ASSERT_TRUE(crossovers[0].s.has_value());
  EXPECT_DOUBLE_EQ(*crossovers[0].s, 0.75);  // 0.5 is still a loss; 0.75 wins, 1.0 ties
  EXPECT_EQ(crossovers[0].crossFadeWins, 1);
  EXPECT_FALSE(crossovers[1].s.has_value());  // never
  EXPECT_FALSE(crossovers[3].s.has_value());  // ties everywhere: no evidence either way
}

TEST(TransitionLab, RefusesBadParameters) {
  auto library = test::greetingsLibrary();
  TransitionLabParameters parameters;
  parameters.triggerFractions = {0.5, 0.2};
  EXPECT_FALSE(runTransitionLab(library, nullptr, parameters).isOk());
  parameters.triggerFractions = {1.5};
  EXPECT_FALSE(runTransitionLab(library, nullptr, parameters).isOk());
  parameters.triggerFractions = {0.5};
  parameters.variants = {{"spline-positions", TransitionMethod::Spline, PoseSpace::Positions}};
  EXPECT_FALSE(runTransitionLab(library, nullptr, parameters).isOk());
  parameters.variants = {{"a", TransitionMethod::Blend}, {"a", TransitionMethod::CrossFade}};
  EXPECT_FALSE(runTransitionLab(library, nullptr, parameters).isOk());
  auto rig = test::sharedRig(JointSet::kinectV1());
  auto one = std::make_shared<const ClipLibrary>(
      ClipLibrary::fromClips(rig, {test::swingClip("only", rig, 1.0, {})}).value());
  EXPECT_FALSE(runTransitionLab(one, nullptr, TransitionLabParameters{}).isOk());
}

}  // namespace
}  // namespace segue
