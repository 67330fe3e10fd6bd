#include "JointSetJson.h"

#include "segue/capture/SkeletonTrack.h"

namespace segue {

nlohmann::ordered_json jointSetToJson(const JointSet& joints) {
  const JointSet* builtIn = JointSet::builtIn(joints.name());
  if (builtIn != nullptr && *builtIn == joints) return joints.name();
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Joint& joint : joints.joints()) {
    list.push_back(
        {{"name", joint.name}, {"parent", joint.parent}, {"anatomy", toString(joint.anatomy)}});
  }
  return {{"name", joints.name()}, {"joints", std::move(list)}};
}

Result<std::shared_ptr<const JointSet>> jointSetFromJson(const Json& value,
                                                         const std::string& field,
                                                         const JsonFields& fields) {
  if (value.is_string()) {
    const auto name = value.get<std::string>();
    const JointSet* builtIn = JointSet::builtIn(name);
    if (builtIn == nullptr) {
      return fields.fail(field, "unknown joint set '" + name +
                                    "'; expected kinect_v1, kinect_v2, openni or an inline "
                                    "{\"name\", \"joints\"} object");
    }
    return sharedJointSet(*builtIn);
  }
  SEGUE_RETURN_IF_ERROR(fields.expectObject(value, field));
  auto nameMember = fields.require(value, "name", field);
  if (!nameMember) return nameMember.status();
  auto name = fields.string(**nameMember, JsonFields::join(field, "name"));
  if (!name) return name.status();
  auto jointsMember = fields.require(value, "joints", field);
  if (!jointsMember) return jointsMember.status();
  const std::string listField = JsonFields::join(field, "joints");
  SEGUE_RETURN_IF_ERROR(fields.expectArray(**jointsMember, listField));

  std::vector<Joint> joints;
  joints.reserve((*jointsMember)->size());
  for (std::size_t i = 0; i < (*jointsMember)->size(); ++i) {
    const Json& entry = (**jointsMember)[i];
    const std::string entryField = JsonFields::index(listField, i);
    SEGUE_RETURN_IF_ERROR(fields.expectObject(entry, entryField));
    Joint joint;
    auto jointName = fields.require(entry, "name", entryField);
    if (!jointName) return jointName.status();
    auto nameText = fields.string(**jointName, JsonFields::join(entryField, "name"));
    if (!nameText) return nameText.status();
    joint.name = *nameText;
    auto parent = fields.require(entry, "parent", entryField);
    if (!parent) return parent.status();
    auto parentIndex = fields.integer(**parent, JsonFields::join(entryField, "parent"));
    if (!parentIndex) return parentIndex.status();
    if (*parentIndex < -1 || *parentIndex >= static_cast<std::int64_t>(i)) {
      return fields.fail(JsonFields::join(entryField, "parent"),
                         "parent " + std::to_string(*parentIndex) +
                             " must be -1 (root) or the index of an earlier joint");
    }
    joint.parent = static_cast<int>(*parentIndex);
    if (const Json* anatomy = JsonFields::find(entry, "anatomy")) {
      auto anatomyText = fields.string(*anatomy, JsonFields::join(entryField, "anatomy"));
      if (!anatomyText) return anatomyText.status();
      const auto parsed = anatomyFromString(*anatomyText);
      if (!parsed) {
        return fields.fail(JsonFields::join(entryField, "anatomy"),
                           "unknown anatomical joint '" + *anatomyText + "'");
      }
      joint.anatomy = *parsed;
    }
    joints.push_back(std::move(joint));
  }
  auto created = JointSet::create(*name, std::move(joints));
  if (!created) {
    return fields.fail(field, created.status().message(),
                       created.status().code() == StatusCode::InvalidArgument
                           ? StatusCode::Malformed
                           : created.status().code());
  }
  return std::make_shared<const JointSet>(std::move(created).value());
}

}  // namespace segue
