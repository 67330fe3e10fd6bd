#include "segue/animation/Gltf.h"

#include <tiny_gltf.h>

#include <cstring>
#include <optional>

#include "segue/animation/Clip.h"
#include "segue/util/AtomicFile.h"

namespace segue {
namespace {

// Optical (x right, y down, z forward) to glTF (y up, z towards the viewer): a half turn about x.
Eigen::Vector3f toGltf(const Eigen::Vector3f& v) {
  return {v.x(), -v.y(), -v.z()};
}
Eigen::Quaternionf toGltf(const Eigen::Quaternionf& q) {
  return {q.w(), q.x(), -q.y(), -q.z()};
}

// Appends typed values to the one buffer, 4-byte aligned, and makes a view and an accessor.
class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  int add(
      const void* data, std::size_t bytes, int componentType, int type, std::size_t count,
      int target = 0,
      std::optional<std::pair<std::vector<double>, std::vector<double>>> bounds = std::nullopt) {
    auto& buffer = model_.buffers.front().data;
    while (buffer.size() % 4 != 0)
      buffer.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    view.target = target;
    const auto* begin = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), begin, begin + bytes);
    model_.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model_.bufferViews.size()) - 1;
    accessor.componentType = componentType;
    accessor.type = type;
    accessor.count = count;
    if (bounds) {
      accessor.minValues = bounds->first;
      accessor.maxValues = bounds->second;
    }
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

 private:
  tinygltf::Model& model_;
};

std::pair<std::vector<double>, std::vector<double>> boundsOf(std::span<const float> values,
                                                             int components) {
  std::vector<double> low(static_cast<std::size_t>(components), 1e300);
  std::vector<double> high(static_cast<std::size_t>(components), -1e300);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto c = i % static_cast<std::size_t>(components);
    low[c] = std::min(low[c], static_cast<double>(values[i]));
    high[c] = std::max(high[c], static_cast<double>(values[i]));
  }
  return {low, high};
}

// A slim octahedron along each bone (parent -> child) in the rest pose, bound to the parent.
void addBoneMesh(tinygltf::Model& model, BufferBuilder& buffers, const Rig& rig,
                 std::span<const Eigen::Vector3f> restGlobal, int skin) {
  std::vector<float> positions;
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  std::vector<std::uint32_t> indices;
  for (int j = 1; j < rig.jointCount(); ++j) {
    const int parent = rig.jointSet().parent(j);
    const Eigen::Vector3f a = toGltf(restGlobal[static_cast<std::size_t>(parent)]);
    const Eigen::Vector3f b = toGltf(restGlobal[static_cast<std::size_t>(j)]);
    const Eigen::Vector3f axis = b - a;
    const float length = axis.norm();
    if (length < 1e-6F) continue;
    const Eigen::Vector3f along = axis / length;
    Eigen::Vector3f side = along.unitOrthogonal();
    const Eigen::Vector3f other = along.cross(side);
    const float width = std::min(0.02F, 0.1F * length);
    const Eigen::Vector3f ring = a + 0.15F * axis;
    const auto first = static_cast<std::uint32_t>(positions.size() / 3);
    for (const Eigen::Vector3f& p :
         {a, b, Eigen::Vector3f(ring + width * side), Eigen::Vector3f(ring + width * other),
          Eigen::Vector3f(ring - width * side), Eigen::Vector3f(ring - width * other)}) {
      positions.insert(positions.end(), {p.x(), p.y(), p.z()});
      joints.insert(joints.end(), {static_cast<std::uint16_t>(parent), 0, 0, 0});
      weights.insert(weights.end(), {1.0F, 0.0F, 0.0F, 0.0F});
    }
    for (std::uint32_t k = 0; k < 4; ++k) {
      const std::uint32_t r0 = first + 2 + k;
      const std::uint32_t r1 = first + 2 + (k + 1) % 4;
      indices.insert(indices.end(), {first, r1, r0, first + 1, r0, r1});
    }
  }
  if (indices.empty()) return;
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.attributes["POSITION"] =
      buffers.add(positions.data(), positions.size() * sizeof(float), TINYGLTF_COMPONENT_TYPE_FLOAT,
                  TINYGLTF_TYPE_VEC3, positions.size() / 3, TINYGLTF_TARGET_ARRAY_BUFFER,
                  boundsOf(positions, 3));
  primitive.attributes["JOINTS_0"] = buffers.add(
      joints.data(), joints.size() * sizeof(std::uint16_t), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
      TINYGLTF_TYPE_VEC4, joints.size() / 4, TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.attributes["WEIGHTS_0"] =
      buffers.add(weights.data(), weights.size() * sizeof(float), TINYGLTF_COMPONENT_TYPE_FLOAT,
                  TINYGLTF_TYPE_VEC4, weights.size() / 4, TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.indices = buffers.add(indices.data(), indices.size() * sizeof(std::uint32_t),
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                  indices.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  tinygltf::Mesh mesh;
  mesh.name = "bones";
  mesh.primitives.push_back(primitive);
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = "bones";
  node.mesh = static_cast<int>(model.meshes.size()) - 1;
  node.skin = skin;
  model.nodes.push_back(node);
  model.scenes.front().nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
}

}  // namespace

Status writeGltf(const std::filesystem::path& file, const Rig& rig,
                 std::span<const LocalPose> frames, double fps, const GltfWriteOptions& options) {
  const Location where{.file = file.string()};
  if (frames.empty()) return Status(StatusCode::InvalidArgument, "no frames to write", where);
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    return Status(StatusCode::InvalidArgument, "the frame rate must be positive", where);
  }
  const int n = rig.jointCount();
  for (const LocalPose& pose : frames) {
    if (static_cast<int>(pose.localRotations.size()) != n) {
      return Status(StatusCode::InvalidArgument, "a pose does not fit the rig's joints", where);
    }
  }
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "Segue";
  model.scenes.emplace_back();
  model.defaultScene = 0;
  BufferBuilder buffers(model);

  // Joints: node j is joint j, at its rest offset from its parent.
  std::vector<Eigen::Vector3f> restGlobal(static_cast<std::size_t>(n));
  rig.restPositions(restGlobal);
  for (int j = 0; j < n; ++j) {
    tinygltf::Node node;
    node.name = rig.jointSet().joint(j).name;
    const Eigen::Vector3f offset =
        j == 0 ? toGltf(frames.front().rootTranslation) : toGltf(rig.restOffset(j));
    node.translation = {offset.x(), offset.y(), offset.z()};
    for (const int child : rig.children(j))
      node.children.push_back(child);
    model.nodes.push_back(node);
  }
  model.scenes.front().nodes.push_back(0);

  // The skin: every joint, bound in the rest pose (global rotation identity, so each inverse
  // bind matrix is a translation).
  std::vector<float> inverseBind;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3f at = toGltf(restGlobal[static_cast<std::size_t>(j)]);
    const float matrix[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -at.x(), -at.y(), -at.z(), 1};
    inverseBind.insert(inverseBind.end(), std::begin(matrix), std::end(matrix));
  }
  tinygltf::Skin skin;
  skin.name = rig.jointSet().name();
  skin.skeleton = 0;
  for (int j = 0; j < n; ++j)
    skin.joints.push_back(j);
  skin.inverseBindMatrices =
      buffers.add(inverseBind.data(), inverseBind.size() * sizeof(float),
                  TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, static_cast<std::size_t>(n));
  model.skins.push_back(skin);
  if (options.boneMesh) addBoneMesh(model, buffers, rig, restGlobal, 0);

  // The animation: one time input shared by every channel.
  const std::size_t count = frames.size();
  std::vector<float> times(count);
  for (std::size_t f = 0; f < count; ++f)
    times[f] = static_cast<float>(static_cast<double>(f) / fps);
  const int input =
      buffers.add(times.data(), times.size() * sizeof(float), TINYGLTF_COMPONENT_TYPE_FLOAT,
                  TINYGLTF_TYPE_SCALAR, count, 0,
                  std::pair{std::vector<double>{times.front()}, std::vector<double>{times.back()}});
  tinygltf::Animation animation;
  animation.name = options.animationName;
  const auto channel = [&](int node, const char* path, int output) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel target;
    target.sampler = static_cast<int>(animation.samplers.size()) - 1;
    target.target_node = node;
    target.target_path = path;
    animation.channels.push_back(target);
  };
  std::vector<float> root;
  for (const LocalPose& pose : frames) {
    const Eigen::Vector3f t = toGltf(pose.rootTranslation);
    root.insert(root.end(), {t.x(), t.y(), t.z()});
  }
  channel(0, "translation",
          buffers.add(root.data(), root.size() * sizeof(float), TINYGLTF_COMPONENT_TYPE_FLOAT,
                      TINYGLTF_TYPE_VEC3, count));
  for (int j = 0; j < n; ++j) {
    std::vector<float> rotations;
    rotations.reserve(count * 4);
    Eigen::Quaternionf previous = Eigen::Quaternionf::Identity();
    for (const LocalPose& pose : frames) {
      Eigen::Quaternionf q = toGltf(pose.localRotations[static_cast<std::size_t>(j)]).normalized();
      if (q.dot(previous) < 0.0F) q.coeffs() = -q.coeffs();  // the short way between keys
      previous = q;
      rotations.insert(rotations.end(), {q.x(), q.y(), q.z(), q.w()});  // glTF order: x y z w
    }
    channel(j, "rotation",
            buffers.add(rotations.data(), rotations.size() * sizeof(float),
                        TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, count));
  }
  model.animations.push_back(animation);
  model.buffers.front().name = "data";

  AtomicFileWriter out(file);
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&model, out.temporary().string(), false, true, false, true)) {
    return Status(StatusCode::IoError, "cannot write the glTF file", where);
  }
  return out.commit(false);
}

Status writeTrackGltf(const std::filesystem::path& file, const SkeletonTrack& track, double fps,
                      const Rig* rig, const GltfWriteOptions& options) {
  auto solved = solveTrackPoses(track, fps, rig);
  if (!solved) return Status(solved.status()).within(Location{.file = file.string()});
  return writeGltf(file, solved->rig, solved->poses, fps, options);
}

}  // namespace segue
