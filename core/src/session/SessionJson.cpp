#include "SessionJson.h"

#include "segue/util/JsonErrors.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <system_error>

namespace segue::session_json {
namespace {

constexpr std::uintmax_t kMaxSessionBytes = 64U << 20U;

std::string describeJson(const Json& value) {
  return value.is_primitive() ? value.dump() : std::string(value.type_name());
}

}  // namespace

Result<Json> readFile(const std::filesystem::path& file) {
  const Location here{.file = file.string()};
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    return Status(StatusCode::NotFound, "session file does not exist", here);
  }
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) return Status(StatusCode::IoError, "cannot read: " + error.message(), here);
  if (size > kMaxSessionBytes) {
    return Status(StatusCode::Unsupported,
                  "file is " + std::to_string(size) + " bytes; a session file is at most " +
                      std::to_string(kMaxSessionBytes),
                  here);
  }
  std::ifstream stream(file, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  stream.read(text.data(), static_cast<std::streamsize>(size));
  if (!stream || static_cast<std::uintmax_t>(stream.gcount()) != size) {
    return Status(StatusCode::IoError, "cannot read the whole file", here);
  }
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    const std::size_t end = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const std::int64_t line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n');
    const std::string what = e.what();
    const std::size_t column = what.find("column ");
    const std::size_t colon = what.find(": ", column == std::string::npos ? 0 : column);
    return Status(StatusCode::Malformed,
                  "invalid JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2)),
                  Location{.file = here.file, .line = line});
  } catch (const Json::out_of_range& e) {
    const JsonNumberRangeError range = describeJsonNumberRange(text, e.what());
    return Status(StatusCode::Malformed, "invalid JSON: " + range.reason,
                  Location{.file = here.file, .line = range.line});
  }
}

Result<const Json*> Members::require(const Json& object, const char* key,
                                     const std::string& at) const {
  const auto it = object.find(key);
  if (it == object.end()) {
    return fail(join(at, key), std::string("required member \"") + key + "\" is missing");
  }
  return &*it;
}

Result<std::string> Members::string(const Json& object, const char* key,
                                    const std::string& at) const {
  auto member = require(object, key, at);
  if (!member) return member.status();
  if (!(*member)->is_string()) {
    return fail(join(at, key), "expected a string, found " + describeJson(**member));
  }
  return (*member)->get<std::string>();
}

Status Members::expect(bool ok, const Json& value, const char* what, const std::string& at) const {
  if (ok) return Status::ok();
  return fail(at, std::string("expected ") + what + ", found " + describeJson(value));
}

std::string join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

Result<ParameterSet> parametersFromJson(const Json& object, const std::string& at,
                                        const Members& members) {
  SEGUE_RETURN_IF_ERROR(members.expect(object.is_object(), object, "a JSON object", at));
  ParameterSet parameters;
  for (const auto& [key, value] : object.items()) {
    const std::string field = join(at, key);
    if (value.is_boolean()) {
      parameters.set(key, value.get<bool>());
    } else if (value.is_number_unsigned()) {
      const auto number = value.get<std::uint64_t>();
      if (number > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        return members.fail(field, "integer " + value.dump() + " does not fit 64 signed bits");
      }
      parameters.set(key, static_cast<std::int64_t>(number));
    } else if (value.is_number_integer()) {
      parameters.set(key, value.get<std::int64_t>());
    } else if (value.is_number_float()) {
      parameters.set(key, value.get<double>());
    } else if (value.is_string()) {
      parameters.set(key, value.get<std::string>());
    } else if (value.is_array() && std::all_of(value.begin(), value.end(),
                                               [](const Json& v) { return v.is_string(); })) {
      parameters.set(key, value.get<std::vector<std::string>>());
    } else {
      return members.fail(field, "parameter '" + key + "' is " + describeJson(value) +
                                     "; expected a bool, integer, number, string or array of "
                                     "strings");
    }
  }
  return parameters;
}

Result<OrderedJson> parametersToJson(const ParameterSet& parameters, const std::string& at) {
  OrderedJson object = OrderedJson::object();
  for (const auto& [key, value] : parameters.values()) {
    if (const auto* number = std::get_if<double>(&value); number && !std::isfinite(*number)) {
      return Status(StatusCode::InvalidArgument,
                    "parameter '" + key + "' is not finite; a session file holds finite numbers",
                    Location{.field = join(at, key)});
    }
    // nlohmann writes a double with a fraction or exponent ("1.0"), so it reads back a double.
    std::visit([&slot = object[key]](const auto& v) { slot = v; }, value);
  }
  return object;
}

}  // namespace segue::session_json
