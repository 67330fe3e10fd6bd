#pragma once
// Every parameter a session can hold that Segue reads: key, default, unit, who reads it and what
// it does. `segue parameters` prints it and docs/session-format.md reproduces it (a test keeps
// the two equal); the defaults are parameter_defaults, which the option structs also use.

#include <span>
#include <string_view>

namespace segue {

enum class ParameterType { Number, Integer, Text, Names, Flag };
std::string_view toString(ParameterType type);  // "number", "integer", "text", "names", "flag"

struct ParameterInfo {
  std::string_view key;
  ParameterType type = ParameterType::Number;
  std::string_view defaultText;  // as a session file would hold it
  double defaultValue = 0.0;     // Number and Integer parameters
  std::string_view unit;         // empty where it has none
  std::string_view readBy;       // the commands and workbench panels that read it
  std::string_view meaning;
};

std::span<const ParameterInfo> sessionParameterTable();
const ParameterInfo* findSessionParameter(std::string_view key);  // null when unknown

}  // namespace segue
