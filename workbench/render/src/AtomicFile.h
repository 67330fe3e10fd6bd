#pragma once
// Files written atomically: a temporary file beside the target is renamed over it once
// complete, so a reader never sees half a figure and a failure leaves no file behind.

#include <filesystem>
#include <string_view>

#include "segue/util/Status.h"

namespace segue::render::detail {

// A sibling path for writing before the rename: "<name>.partial-<pid><ext>".
std::filesystem::path partialPathFor(const std::filesystem::path& path);
// Renames a complete partial file over `path`; an empty or missing one is an error.
Status commitPartial(const std::filesystem::path& partial, const std::filesystem::path& path);

// Writes `bytes` to `path` through a partial file.
Status writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace segue::render::detail
