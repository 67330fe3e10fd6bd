#pragma once
// A joint set in capture.json: the name of a built-in set ("kinect_v1"), or an inline object
// {"name": ..., "joints": [{"name": ..., "parent": <index>, "anatomy": ...}, ...]}.

#include <memory>
#include <nlohmann/json.hpp>

#include "JsonFields.h"
#include "segue/skeleton/JointSet.h"

namespace segue {

nlohmann::ordered_json jointSetToJson(const JointSet& joints);
Result<std::shared_ptr<const JointSet>> jointSetFromJson(const Json& value,
                                                         const std::string& field,
                                                         const JsonFields& fields);

}  // namespace segue
