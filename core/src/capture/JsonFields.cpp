#include "JsonFields.h"

#include "segue/util/JsonErrors.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

namespace segue {
namespace {

// nlohmann's message is "[json.exception.parse_error.101] parse error at line 3, column 5:
// syntax error ..."; the line goes into the Location, the rest into the message.
std::string parseErrorReason(const std::string& what) {
  const std::size_t column = what.find("column ");
  const std::size_t colon = what.find(": ", column == std::string::npos ? 0 : column);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

}  // namespace

Result<Json> readJsonFile(const std::filesystem::path& file, std::uintmax_t maxBytes) {
  const Location here{.file = file.string()};
  std::error_code error;
  if (!std::filesystem::exists(file, error)) {
    return Status(StatusCode::NotFound, "file does not exist", here);
  }
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) return Status(StatusCode::IoError, "cannot read: " + error.message(), here);
  if (size > maxBytes) {
    return Status(
        StatusCode::Unsupported,
        "file is " + std::to_string(size) + " bytes; expected at most " + std::to_string(maxBytes),
        here);
  }
  std::ifstream stream(file, std::ios::binary);
  if (!stream) return Status(StatusCode::IoError, "cannot open for reading", here);
  std::string text(static_cast<std::size_t>(size), '\0');
  stream.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(stream.gcount()) != size) {
    return Status(StatusCode::IoError, "file changed size while being read", here);
  }
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    return Status(
        StatusCode::Malformed, "invalid JSON: " + parseErrorReason(e.what()),
        Location{.file = here.file, .line = lineOfByte(text, e.byte == 0 ? 0 : e.byte - 1)});
  } catch (const Json::out_of_range& e) {
    const JsonNumberRangeError range = describeJsonNumberRange(text, e.what());
    return Status(StatusCode::Malformed, "invalid JSON: " + range.reason,
                  Location{.file = here.file, .line = range.line});
  }
}

Status JsonFields::fail(const std::string& field, const std::string& message,
                        StatusCode code) const {
  return Status(code, message, Location{.file = file_, .field = field});
}

const Json* JsonFields::find(const Json& object, std::string_view key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

Result<const Json*> JsonFields::require(const Json& object, std::string_view key,
                                        const std::string& field) const {
  const Json* member = find(object, key);
  if (member == nullptr) {
    return fail(join(field, key), "required member \"" + std::string(key) + "\" is missing");
  }
  return member;
}

Status JsonFields::expectObject(const Json& value, const std::string& field) const {
  if (value.is_object()) return Status::ok();
  return fail(field, std::string("expected a JSON object, found ") + value.type_name());
}

Status JsonFields::expectArray(const Json& value, const std::string& field) const {
  if (value.is_array()) return Status::ok();
  return fail(field, std::string("expected a JSON array, found ") + value.type_name());
}

Result<std::string> JsonFields::string(const Json& value, const std::string& field) const {
  if (!value.is_string()) {
    return fail(field, std::string("expected a string, found ") + value.type_name());
  }
  return value.get<std::string>();
}

Result<double> JsonFields::number(const Json& value, const std::string& field) const {
  if (!value.is_number()) {
    return fail(field, std::string("expected a number, found ") + value.type_name());
  }
  const double number = value.get<double>();
  if (!std::isfinite(number)) return fail(field, "expected a finite number");
  return number;
}

Result<std::int64_t> JsonFields::integer(const Json& value, const std::string& field) const {
  if (value.is_number_unsigned()) {
    const auto unsignedValue = value.get<std::uint64_t>();
    if (unsignedValue > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      return fail(field, "integer " + value.dump() + " is too large");
    }
    return static_cast<std::int64_t>(unsignedValue);
  }
  if (value.is_number_integer()) return value.get<std::int64_t>();
  return fail(field, "expected an integer, found " +
                         (value.is_number() ? value.dump() : std::string(value.type_name())));
}

Result<bool> JsonFields::boolean(const Json& value, const std::string& field) const {
  if (value.is_boolean()) return value.get<bool>();
  return fail(field, "expected true or false, found " + std::string(value.type_name()));
}

std::string JsonFields::join(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string JsonFields::index(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

}  // namespace segue
