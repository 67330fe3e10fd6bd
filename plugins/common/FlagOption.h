#pragma once
// A plugin option that is a switch: 0 or 1, anything else an error naming the option.

#include <string>

#include "segue/plugin/PluginApi.h"

namespace segue::plugins {

inline Result<bool> flagOption(const PluginOptions& options, const std::string& key,
                               bool fallback) {
  auto value = options.number(key, fallback ? 1.0 : 0.0);
  if (!value) return value.status();
  if (*value != 0.0 && *value != 1.0) {
    return Status(StatusCode::InvalidArgument, "option " + key + " must be 0 or 1");
  }
  return *value == 1.0;
}

}  // namespace segue::plugins
