#pragma once
// PCL's readers trust the headers of the files they read (a garbage PCD header can crash
// pcl::PCDReader), so Segue checks each header against the file before PCL sees it: every
// declared size must be consistent and fit in the file.

#include <filesystem>

#include "segue/util/Status.h"

namespace segue::plugins {

// PCD v0.5-0.7: keywords in order, field lists of equal length, sizes 1/2/4/8, types I/U/F,
// WIDTH x HEIGHT = POINTS, fields x y z present, and the data section long enough for the
// declared points (binary), or its compressed block inside the file (binary_compressed).
Status checkPcdHeader(const std::filesystem::path& file);

// PLY: "ply", a known format line, elements with non-negative counts, "end_header", and for
// the binary formats a vertex block that fits in the file.
Status checkPlyHeader(const std::filesystem::path& file);

}  // namespace segue::plugins
