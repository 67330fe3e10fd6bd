// The table of session parameters is the one truth `segue parameters`, the docs and the
// workbench show: its defaults are the ones the option structs of core start from.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "segue/analysis/ConnectionSmoothing.h"
#include "segue/analysis/ExemplarReestimator.h"
#include "segue/analysis/MotionGraphBuilder.h"
#include "segue/analysis/PoseFeatures.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/analysis/TransitionEdges.h"
#include "segue/animation/TransitionPolicy.h"
#include "segue/session/ParameterKeys.h"
#include "segue/session/ParameterTable.h"

namespace segue {
namespace {

double tableDefault(std::string_view key) {
  const ParameterInfo* info = findSessionParameter(key);
  EXPECT_NE(info, nullptr) << key;
  return info != nullptr ? info->defaultValue : -1.0;
}

std::string tableText(std::string_view key) {
  const ParameterInfo* info = findSessionParameter(key);
  EXPECT_NE(info, nullptr) << key;
  return info != nullptr ? std::string(info->defaultText) : std::string("?");
}

TEST(ParameterTable, KeysAreUniqueAndNumericDefaultsReadAsWritten) {
  std::set<std::string_view> keys;
  for (const ParameterInfo& p : sessionParameterTable()) {
    EXPECT_TRUE(keys.insert(p.key).second) << p.key << " is listed twice";
    EXPECT_FALSE(p.meaning.empty()) << p.key;
    EXPECT_FALSE(p.readBy.empty()) << p.key;
    if (p.type == ParameterType::Number || p.type == ParameterType::Integer) {
      EXPECT_DOUBLE_EQ(std::stod(std::string(p.defaultText)), p.defaultValue) << p.key;
    }
  }
  EXPECT_EQ(findSessionParameter("no.such.key"), nullptr);
}

TEST(ParameterTable, TheOptionStructsOfCoreStartFromTheTablesDefaults) {
  namespace keys = parameter_keys;
  EXPECT_DOUBLE_EQ(ExemplarReestimatorOptions{}.thresholdMetres, tableDefault(keys::kFitThreshold));
  EXPECT_DOUBLE_EQ(TransitionOptions{}.window, tableDefault(keys::kSimilarityWindow));
  EXPECT_DOUBLE_EQ(SelfLoopOptions{}.window, tableDefault(keys::kSimilarityWindow));
  EXPECT_DOUBLE_EQ(TransitionOptions{}.threshold, tableDefault(keys::kTransitionThreshold));
  EXPECT_DOUBLE_EQ(TransitionOptions{}.neighbourhoodRadius, tableDefault("graph.radius"));
  EXPECT_DOUBLE_EQ(TransitionOptions{}.maxEdgesPerPair, tableDefault("graph.max_per_pair"));
  EXPECT_DOUBLE_EQ(SelfLoopOptions{}.threshold, tableDefault(keys::kSelfLoopThreshold));
  EXPECT_DOUBLE_EQ(SelfLoopOptions{}.minLoopSeconds, tableDefault(keys::kSelfLoopMinSeconds));
  EXPECT_DOUBLE_EQ(SelfLoopOptions{}.maxPeriodSeconds,
                   tableDefault(keys::kSelfLoopMaxPeriodSeconds));
  EXPECT_EQ(toString(SelfLoopOptions{}.rule), tableText(keys::kSelfLoopRule));
  EXPECT_DOUBLE_EQ(MotionGraphBuildOptions{}.targetCoverage, tableDefault(keys::kGraphCoverage));
  EXPECT_DOUBLE_EQ(ConnectionSmoothingOptions{}.replacedFrames, tableDefault(keys::kSmoothFrames));
  EXPECT_DOUBLE_EQ(TransitionParameters{}.threshold, tableDefault(keys::kPolicyThreshold));
  EXPECT_EQ(toString(FeatureSpec{}.frame), tableText(keys::kSimilarityFeatureFrame));
  std::string names = "[";
  for (const std::string& name : FeatureSpec{}.landmarkNames())
    names += (names.size() == 1 ? "" : ", ") + name;
  EXPECT_EQ(names + "]", tableText(keys::kSimilarityFeatures));
}

}  // namespace
}  // namespace segue
