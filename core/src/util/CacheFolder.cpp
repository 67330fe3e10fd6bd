#include "segue/util/CacheFolder.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace segue {

std::uint64_t stableHash(std::string_view bytes, std::uint64_t hash) {
  for (const unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::filesystem::path captureCacheFile(const std::string& kind,
                                       const std::filesystem::path& captureFolder,
                                       const std::string& key) {
  const std::filesystem::path cache = userCacheFolder();
  if (cache.empty() || captureFolder.empty()) return {};
  std::error_code error;
  std::filesystem::path capture = std::filesystem::absolute(captureFolder, error);
  if (error) capture = captureFolder;
  char name[80];
  std::snprintf(name, sizeof(name), "%016llx-%016llx.bin",
                static_cast<unsigned long long>(stableHash(capture.lexically_normal().string())),
                static_cast<unsigned long long>(stableHash(key)));
  return cache / kind / name;
}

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
