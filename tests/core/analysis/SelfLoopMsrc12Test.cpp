// Self-loops on real repetitive captures: the MSRC-12 recordings hold ten repetitions of one
// gesture, each tagged, so the true period is the median interval between tags.

#include <gtest/gtest.h>

#include <iostream>

#include "TestPaths.h"
#include "segue/analysis/SelfLoop.h"
#include "segue/capture/Msrc12Reader.h"

namespace segue {
namespace {

class Msrc12SelfLoop : public ::testing::TestWithParam<const char*> {};

TEST_P(Msrc12SelfLoop, DefaultLoopSpansOneRepetitionThePaperRuleDoesNot) {
  SEGUE_REQUIRE_SHARED_DATA(std::string("msrc12/") + GetParam() + ".csv", csv);
  Result<Capture> capture = readMsrc12(csv);
  ASSERT_TRUE(capture.isOk()) << capture.status().describe();
  Result<PoseFeatures> clip = PoseFeatures::extract(capture->tracks()[0], FeatureSpec{});
  ASSERT_TRUE(clip.isOk()) << clip.status().describe();
  const double period = medianMarkerInterval(capture->markers()).value_or(0.0);
  ASSERT_GT(period, 40.0);  // about 1.5 s at 30 Hz

  Result<SelfLoop> loop = detectSelfLoop(*clip, capture->fps(), SelfLoopOptions{});
  ASSERT_TRUE(loop.isOk()) << loop.status().describe();
  EXPECT_EQ(loop->parameters.rule, SelfLoopRule::Repetition);
  EXPECT_NEAR(static_cast<double>(loop->length), period, 0.2 * period);
  EXPECT_NEAR(loop->periodFrames, period, 0.2 * period);
  EXPECT_LT(loop->cost, loop->parameters.threshold);
  // The loop lies among the tagged repetitions, not in the still lead-in or tail.
  EXPECT_GE(loop->to, capture->markers().front().frame - static_cast<std::int64_t>(period));
  EXPECT_LE(loop->from, capture->markers().back().frame + static_cast<std::int64_t>(period));

  SelfLoopOptions paper;
  paper.rule = SelfLoopRule::Paper;
  Result<SelfLoop> literal = detectSelfLoop(*clip, capture->fps(), paper);
  ASSERT_TRUE(literal.isOk()) << literal.status().describe();
  // The weight drives the paper's rule to the shortest loop allowed (0.5 s = 16 frames at
  // 30.2 Hz), a third of a repetition.
  EXPECT_EQ(literal->length, 16);
  EXPECT_LT(static_cast<double>(literal->length), 0.5 * period);

  std::cout << GetParam() << ": median tag interval " << period << " frames; repetition rule "
            << loop->to << " -> " << loop->from << " (" << loop->length << " frames, cost "
            << loop->cost << "); paper rule " << literal->to << " -> " << literal->from << " ("
            << literal->length << " frames, cost " << literal->cost << ")\n";
}

INSTANTIATE_TEST_SUITE_P(RealData, Msrc12SelfLoop, ::testing::Values("P2_2_1_p05", "P3_1_12_p01"),
                         [](const auto& test) { return std::string(test.param); });

}  // namespace
}  // namespace segue
