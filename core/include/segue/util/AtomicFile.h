#pragma once
// Whole-file writes that appear complete or not at all: a temporary file beside the target,
// flushed to disk, then renamed over it. Failures name the file; the old file stays as it was.

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "segue/util/Status.h"

namespace segue {

Status writeFileAtomically(const std::filesystem::path& file, std::string_view content);

// Writes several files so that either all of them are replaced or none is: every temporary
// file is written first, then all are renamed.
struct PendingFile {
  std::filesystem::path file;
  std::string content;
};
Status writeFilesAtomically(std::span<const PendingFile> files);

}  // namespace segue
