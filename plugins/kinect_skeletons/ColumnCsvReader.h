#pragma once
// Skeletons stored as columns of a CSV/TSV table, one row per frame, a header row naming the
// columns. Two ways to say which column is what:
//  - Kinect v2 style: columns named <Joint>_X, <Joint>_Y, <Joint>_Z and optionally
//    <Joint>_State (Tracked/Inferred/NotTracked or 2/1/0) for joints of a built-in set, plus an
//    optional time column ("time" s, "time_ms", "time_us"), Kinect camera space in metres;
//  - any table, with a joint-set mapping file (docs/plugins.md, "Column mapping files").

#include <filesystem>
#include <string>
#include <vector>

#include "segue/capture/Capture.h"

namespace segue::plugins {

struct JointColumns {
  std::string joint;  // name in the joint set
  std::string x, y, z;
  std::string state;  // empty: every present sample is Tracked
};

struct ColumnMapping {
  std::string jointSet = "kinect_v2";  // a built-in set's name
  std::string timeColumn;              // empty: frames are 1 / fps apart
  double secondsPerTimeUnit = 1.0;
  double metresPerUnit = 1.0;
  bool kinectSpace = true;  // false: already in the optical frame
  double fps = 30.0;        // used when there is no time column
  std::vector<JointColumns> joints;
};

// Reads a mapping file: lines "joint_set <name>", "time <column> [seconds per unit]",
// "units <metres per unit>", "space kinect|optical", "fps <rate>",
// "joint <Joint> <x column> <y column> <z column> [state column]"; '#' starts a comment.
Result<ColumnMapping> readColumnMapping(const std::filesystem::path& file);

// The mapping implied by Kinect v2 style header names; an error when the header has none.
Result<ColumnMapping> kinectHeaderMapping(const std::vector<std::string>& header);

// The header row's column names (comma- or tab-separated, chosen by the header).
Result<std::vector<std::string>> readCsvHeader(const std::filesystem::path& file);

// Joints the mapping does not name are NotTracked; a row whose cells for a joint are empty
// gives that joint NotTracked in that frame.
Result<Capture> readColumnCsv(const std::filesystem::path& file, const ColumnMapping& mapping);

}  // namespace segue::plugins
