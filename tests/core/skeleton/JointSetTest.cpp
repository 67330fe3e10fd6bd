#include "segue/skeleton/JointSet.h"

#include <gtest/gtest.h>

namespace segue {
namespace {

TEST(JointSet, BuiltInSetsHaveTheSensorsJointCounts) {
  EXPECT_EQ(JointSet::kinectV1().size(), 20);
  EXPECT_EQ(JointSet::kinectV2().size(), 25);
  EXPECT_EQ(JointSet::openNI().size(), 15);
}

TEST(JointSet, KinectV1FollowsTheSdkOrder) {
  const JointSet& set = JointSet::kinectV1();
  EXPECT_EQ(set.joint(0).name, "HipCenter");
  EXPECT_EQ(set.joint(3).name, "Head");
  EXPECT_EQ(set.joint(11).name, "HandRight");
  EXPECT_EQ(set.joint(19).name, "FootRight");
  EXPECT_EQ(set.parent(4), 2);  // ShoulderLeft hangs from ShoulderCenter
  EXPECT_EQ(set.parent(12), 0);
}

TEST(JointSet, ParentsPrecedeChildrenInEveryBuiltInSet) {
  for (const JointSet* set : {&JointSet::kinectV1(), &JointSet::kinectV2(), &JointSet::openNI()}) {
    EXPECT_EQ(set->parent(0), -1) << set->name();
    for (int i = 1; i < set->size(); ++i) {
      EXPECT_GE(set->parent(i), 0) << set->name() << " " << set->joint(i).name;
      EXPECT_LT(set->parent(i), i) << set->name() << " " << set->joint(i).name;
    }
    EXPECT_EQ(static_cast<int>(set->bones().size()), set->size() - 1);
  }
}

TEST(JointSet, CreateRejectsDuplicateNamesAndBadParents) {
  EXPECT_FALSE(JointSet::create("dup", {{"a", -1}, {"a", 0}}).isOk());
  EXPECT_FALSE(JointSet::create("late", {{"a", -1}, {"b", 2}, {"c", 0}}).isOk());
  EXPECT_FALSE(JointSet::create("tworoots", {{"a", -1}, {"b", -1}}).isOk());
  EXPECT_FALSE(JointSet::create("noroot", {{"a", 0}}).isOk());
  EXPECT_FALSE(JointSet::create("", {{"a", -1}}).isOk());
  EXPECT_FALSE(JointSet::create("empty", {}).isOk());
  const auto good = JointSet::create("chain", {{"a", -1}, {"b", 0}, {"c", 1}});
  ASSERT_TRUE(good.isOk()) << good.status().describe();
  EXPECT_EQ(good->indexOf("c"), 2);
  EXPECT_FALSE(good->indexOf("zz").has_value());
}

TEST(JointSet, MappingV1ToV2MatchesEveryV1Joint) {
  const auto mapping = JointMapping::between(JointSet::kinectV1(), JointSet::kinectV2());
  EXPECT_EQ(mapping.matchedCount(), 20);
  const JointSet& v2 = JointSet::kinectV2();
  EXPECT_EQ(v2.joint(mapping.fromToTarget[0]).name, "SpineBase");
  EXPECT_EQ(v2.joint(mapping.fromToTarget[2]).name, "SpineShoulder");
  EXPECT_EQ(v2.joint(mapping.fromToTarget[11]).name, "HandRight");
}

TEST(JointSet, MappingV2ToOpenNILeavesUnmatchedJointsOut) {
  const auto mapping = JointMapping::between(JointSet::kinectV2(), JointSet::openNI());
  // NiTE lacks pelvis, neck, wrists, hand tips, thumbs and ankles.
  EXPECT_EQ(mapping.matchedCount(), 15);
  EXPECT_EQ(mapping.fromToTarget[0], -1);  // SpineBase
  const JointSet& ni = JointSet::openNI();
  EXPECT_EQ(ni.joint(mapping.fromToTarget[*JointSet::kinectV2().indexOf("Head")]).name, "Head");
}

TEST(JointSet, BuiltInLookupByName) {
  EXPECT_EQ(JointSet::builtIn("kinect_v1"), &JointSet::kinectV1());
  EXPECT_EQ(JointSet::builtIn("openni"), &JointSet::openNI());
  EXPECT_EQ(JointSet::builtIn("nope"), nullptr);
  EXPECT_EQ(anatomyFromString("HandLeft"), Anatomy::HandLeft);
  EXPECT_FALSE(anatomyFromString("Tail").has_value());
}

}  // namespace
}  // namespace segue
