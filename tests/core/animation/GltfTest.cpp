// glTF export read back by tinygltf: the spec's structural rules (accessor bounds and buffer
// views, a node hierarchy that is the joint set's, a skin over every joint), and the animation
// replayed by forward kinematics from the file alone lands on the rig's positions.

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>

#include "AnimationFixtures.h"
#include "TestPaths.h"
#include "segue/animation/Gltf.h"

namespace segue {
namespace {

// The values of a float accessor, checked against its view and buffer on the way.
std::vector<float> floats(const tinygltf::Model& model, int index, int components) {
  const tinygltf::Accessor& accessor = model.accessors.at(static_cast<std::size_t>(index));
  EXPECT_EQ(accessor.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const tinygltf::BufferView& view =
      model.bufferViews.at(static_cast<std::size_t>(accessor.bufferView));
  const tinygltf::Buffer& buffer = model.buffers.at(static_cast<std::size_t>(view.buffer));
  const std::size_t bytes = accessor.count * static_cast<std::size_t>(components) * 4;
  EXPECT_LE(accessor.byteOffset + bytes, view.byteLength);
  EXPECT_LE(view.byteOffset + view.byteLength, buffer.data.size());
  EXPECT_EQ((view.byteOffset + accessor.byteOffset) % 4, 0U);
  std::vector<float> values(accessor.count * static_cast<std::size_t>(components));
  std::memcpy(values.data(), buffer.data.data() + view.byteOffset + accessor.byteOffset, bytes);
  return values;
}

TEST(Gltf, TheAnimationReplayedFromTheFileLandsOnTheRigsPositions) {
  const auto rig = test::sharedRig(JointSet::kinectV1());
  const std::vector<LocalPose> poses = test::swingPoses(*rig, 2.0, 30.0, {});
  test::ScratchDir scratch("gltf");
  const auto file = scratch / "swing.glb";
  const Status written = writeGltf(file, *rig, poses, 30.0, {.animationName = "swing"});
  ASSERT_TRUE(written.isOk()) << written.describe();
  for (const auto& entry : std::filesystem::directory_iterator(scratch.path()))
    EXPECT_EQ(entry.path().filename(), "swing.glb") << "temporary file left behind";

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error;
  std::string warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, file.string())) << error;
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_EQ(model.asset.version, "2.0");
  const int n = rig->jointCount();
  // Nodes 0..n-1 are the joints, with the joint set's names and hierarchy.
  ASSERT_GE(static_cast<int>(model.nodes.size()), n);
  for (int j = 0; j < n; ++j) {
    EXPECT_EQ(model.nodes[static_cast<std::size_t>(j)].name, rig->jointSet().joint(j).name);
    for (const int child : model.nodes[static_cast<std::size_t>(j)].children)
      EXPECT_EQ(rig->jointSet().parent(child), j);
  }
  ASSERT_EQ(model.skins.size(), 1U);
  EXPECT_EQ(static_cast<int>(model.skins[0].joints.size()), n);
  EXPECT_EQ(floats(model, model.skins[0].inverseBindMatrices, 16).size(),
            static_cast<std::size_t>(16 * n));
  ASSERT_EQ(model.meshes.size(), 1U);  // the bone mesh, skinned
  const auto& primitive = model.meshes[0].primitives.at(0);
  const tinygltf::Accessor& position =
      model.accessors.at(static_cast<std::size_t>(primitive.attributes.at("POSITION")));
  ASSERT_EQ(position.minValues.size(), 3U);  // required for POSITION
  const auto vertices = floats(model, primitive.attributes.at("POSITION"), 3);
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    EXPECT_GE(vertices[i], position.minValues[i % 3] - 1e-6);
    EXPECT_LE(vertices[i], position.maxValues[i % 3] + 1e-6);
  }

  ASSERT_EQ(model.animations.size(), 1U);
  const tinygltf::Animation& animation = model.animations[0];
  EXPECT_EQ(animation.name, "swing");
  EXPECT_EQ(static_cast<int>(animation.channels.size()), n + 1);  // rotations + root translation
  const auto times = floats(model, animation.samplers.at(0).input, 1);
  ASSERT_EQ(times.size(), poses.size());
  const tinygltf::Accessor& input =
      model.accessors.at(static_cast<std::size_t>(animation.samplers[0].input));
  EXPECT_DOUBLE_EQ(input.minValues.at(0), 0.0);
  EXPECT_NEAR(input.maxValues.at(0), 2.0, 1e-6);

  // Every channel's keys, then forward kinematics per frame in glTF's frame, back to optical.
  std::vector<std::vector<float>> rotation(static_cast<std::size_t>(n));
  std::vector<float> rootTranslation;
  for (const auto& channel : animation.channels) {
    const auto& sampler = animation.samplers.at(static_cast<std::size_t>(channel.sampler));
    EXPECT_EQ(sampler.interpolation, "LINEAR");
    if (channel.target_path == "rotation")
      rotation.at(static_cast<std::size_t>(channel.target_node)) = floats(model, sampler.output, 4);
    else if (channel.target_path == "translation" && channel.target_node == 0)
      rootTranslation = floats(model, sampler.output, 3);
  }
  float worst = 0.0F;
  for (std::size_t f = 0; f < poses.size(); f += 7) {
    const auto expected = rig->toPositions(poses[f]);
    std::vector<Eigen::Quaternionf> global(static_cast<std::size_t>(n));
    std::vector<Eigen::Vector3f> at(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {  // parents come first
      const auto& r = rotation[static_cast<std::size_t>(j)];
      const Eigen::Quaternionf local(r[4 * f + 3], r[4 * f], r[4 * f + 1], r[4 * f + 2]);
      const auto& t = model.nodes[static_cast<std::size_t>(j)].translation;
      const int parent = rig->jointSet().parent(j);
      if (parent < 0) {
        global[0] = local;
        at[0] = Eigen::Vector3f(rootTranslation[3 * f], rootTranslation[3 * f + 1],
                                rootTranslation[3 * f + 2]);
      } else {
        const auto p = static_cast<std::size_t>(parent);
        global[static_cast<std::size_t>(j)] = global[p] * local;
        at[static_cast<std::size_t>(j)] =
            at[p] + global[p] * Eigen::Vector3f(static_cast<float>(t[0]), static_cast<float>(t[1]),
                                                static_cast<float>(t[2]));
      }
    }
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3f g = at[static_cast<std::size_t>(j)];
      const Eigen::Vector3f optical(g.x(), -g.y(), -g.z());
      worst = std::max(worst, (optical - expected[static_cast<std::size_t>(j)]).norm());
    }
  }
  EXPECT_LT(worst, 1e-4F);
}

TEST(Gltf, BadInputAndUnwritablePlacesAreRefusedByName) {
  const auto rig = test::sharedRig(JointSet::kinectV1());
  const std::vector<LocalPose> poses = test::swingPoses(*rig, 0.5, 30.0, {});
  test::ScratchDir scratch("gltf-bad");
  EXPECT_FALSE(writeGltf(scratch / "a.glb", *rig, {}, 30.0).isOk());
  EXPECT_FALSE(writeGltf(scratch / "a.glb", *rig, poses, 0.0).isOk());
  const Status missing = writeGltf(scratch / "nowhere" / "a.glb", *rig, poses, 30.0);
  EXPECT_FALSE(missing.isOk());
  EXPECT_NE(missing.describe().find("a.glb"), std::string::npos) << missing.describe();
  EXPECT_TRUE(std::filesystem::is_empty(scratch.path()));
}

}  // namespace
}  // namespace segue
