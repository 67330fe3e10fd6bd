#pragma once
// Files that writers outside Segue fill (VTK's PNG writer, the video writer) made atomic: they
// write a partial file beside the target, renamed over it once complete, so a reader never sees
// half a file and a failure leaves none. Bytes held in memory go through core's
// writeFileAtomically (segue/util/AtomicFile.h).

#include <filesystem>

#include "segue/util/Status.h"

namespace segue::render::detail {

// A sibling path for writing before the rename: "<name>.partial-<pid><ext>".
std::filesystem::path partialPathFor(const std::filesystem::path& path);
// Renames a complete partial file over `path`; an empty or missing one is an error.
Status commitPartial(const std::filesystem::path& partial, const std::filesystem::path& path);

}  // namespace segue::render::detail
