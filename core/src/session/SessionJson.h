#pragma once
// The JSON side of session files: typed member access with located errors, and parameter
// values to and from JSON (bool, int64, double, string, array of strings).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "segue/session/Session.h"

namespace segue::session_json {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// Parses a whole JSON file; a syntax error names its line.
Result<Json> readFile(const std::filesystem::path& file);

// Errors name `file` and the member path ("captures[2].path").
class Members {
 public:
  explicit Members(std::string file) : file_(std::move(file)) {}
  Status fail(const std::string& field, const std::string& message,
              StatusCode code = StatusCode::Malformed) const {
    return Status(code, message, Location{.file = file_, .field = field});
  }
  Result<const Json*> require(const Json& object, const char* key, const std::string& at) const;
  Result<std::string> string(const Json& object, const char* key, const std::string& at) const;
  Status expect(bool ok, const Json& value, const char* what, const std::string& at) const;

 private:
  std::string file_;
};

std::string join(const std::string& parent, const std::string& key);

Result<ParameterSet> parametersFromJson(const Json& object, const std::string& at,
                                        const Members& members);
// Refuses non-finite doubles, which JSON cannot hold.
Result<OrderedJson> parametersToJson(const ParameterSet& parameters, const std::string& at);

}  // namespace segue::session_json
