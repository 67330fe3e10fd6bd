#pragma once
// Which Segue this is: `segue --version`, the workbench's About box, bug reports.

#include <string>

namespace segue {

const char* segueVersion();  // the release, "0.1.0"
const char* segueBuildId();  // git describe of the tree it was built from, "0.1.0-12-gc02cbf5"

// "Segue 0.1.0 (build c02cbf5)".
inline std::string segueVersionText() {
  return std::string("Segue ") + segueVersion() + " (build " + segueBuildId() + ")";
}

}  // namespace segue
