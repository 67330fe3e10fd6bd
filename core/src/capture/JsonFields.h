#pragma once
// Typed access to the members of a parsed JSON document, turning every surprise into a Status
// that names the file, the member ("streams.tracks[1].role") and what was expected.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "segue/util/Status.h"

namespace segue {

using Json = nlohmann::json;

// Parses a whole JSON file of at most maxBytes; a syntax error names its line.
Result<Json> readJsonFile(const std::filesystem::path& file, std::uintmax_t maxBytes);

class JsonFields {
 public:
  explicit JsonFields(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }
  Status fail(const std::string& field, const std::string& message,
              StatusCode code = StatusCode::Malformed) const;

  // nullptr when `object` has no such member.
  static const Json* find(const Json& object, std::string_view key);
  Result<const Json*> require(const Json& object, std::string_view key,
                              const std::string& field) const;

  Status expectObject(const Json& value, const std::string& field) const;
  Status expectArray(const Json& value, const std::string& field) const;
  Result<std::string> string(const Json& value, const std::string& field) const;
  Result<double> number(const Json& value, const std::string& field) const;  // finite
  Result<std::int64_t> integer(const Json& value, const std::string& field) const;
  Result<bool> boolean(const Json& value, const std::string& field) const;

  // A member path below `parent`: join("streams", "depth") == "streams.depth".
  static std::string join(const std::string& parent, std::string_view key);
  static std::string index(const std::string& parent, std::size_t i);

 private:
  std::string file_;
};

}  // namespace segue
