#include "segue/util/CacheFolder.h"

#include <algorithm>
#include <cstdlib>
#include <vector>

namespace segue {

std::filesystem::path userCacheFolder() {
  if (const char* own = std::getenv("SEGUE_CACHE_DIR"); own != nullptr && *own != '\0') return own;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::filesystem::path(xdg) / "segue";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::filesystem::path(home) / ".cache" / "segue";
  }
  return {};
}

int pruneCacheFolder(const std::filesystem::path& folder, std::uintmax_t maxBytes) {
  struct Entry {
    std::filesystem::path path;
    std::filesystem::file_time_type written;
    std::uintmax_t bytes;
  };
  std::vector<Entry> entries;
  std::uintmax_t total = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (!entry.is_regular_file(error)) continue;
    const auto bytes = entry.file_size(error);
    const auto written = entry.last_write_time(error);
    if (error) continue;
    entries.push_back({entry.path(), written, bytes});
    total += bytes;
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.written < b.written; });
  int removed = 0;
  for (const Entry& entry : entries) {
    if (total <= maxBytes) break;
    if (std::filesystem::remove(entry.path, error)) {
      total -= entry.bytes;
      ++removed;
    }
  }
  return removed;
}

}  // namespace segue
