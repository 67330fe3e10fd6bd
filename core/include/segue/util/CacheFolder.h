#pragma once
// Where Segue keeps what it can recompute (person clouds): never inside a capture (a capture may
// be read-only or shared), but in the user's cache folder: $SEGUE_CACHE_DIR, else
// $XDG_CACHE_HOME/segue, else ~/.cache/segue. Bounded in size: the least recently written files
// go first.

#include <cstdint>
#include <filesystem>

namespace segue {

// Empty when no folder can be named (no HOME): caching is then off.
std::filesystem::path userCacheFolder();

// Removes the oldest regular files of `folder` until the rest hold at most `maxBytes`; returns
// how many went.
int pruneCacheFolder(const std::filesystem::path& folder, std::uintmax_t maxBytes);

inline constexpr std::uintmax_t kDefaultCacheBytes = std::uintmax_t{4} << 30U;  // 4 GiB

}  // namespace segue
