#pragma once
// Plugin options given on the command line as repeated --option key=value (segue plugins
// --options lists each plugin's), shared by the commands that hand them to a plugin.

#include <map>
#include <string>
#include <vector>

#include "segue/plugin/PluginApi.h"

namespace segue::cli {

inline Result<PluginOptions> parsePluginOptions(const std::vector<std::string>& pairs) {
  std::map<std::string, std::string> values;
  for (const std::string& pair : pairs) {
    const auto equals = pair.find('=');
    if (equals == std::string::npos || equals == 0) {
      return Status(StatusCode::InvalidArgument,
                    "--option takes key=value (see segue plugins --options), got '" + pair + "'");
    }
    values[pair.substr(0, equals)] = pair.substr(equals + 1);
  }
  return PluginOptions(std::move(values));
}

}  // namespace segue::cli
