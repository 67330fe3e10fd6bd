#pragma once
// Where Segue keeps what it can recompute (person clouds): never inside a capture (a capture may
// be read-only or shared), but in the user's cache folder: $SEGUE_CACHE_DIR, else
// $XDG_CACHE_HOME/segue, else ~/.cache/segue. Bounded in size: the least recently written files
// go first.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace segue {

// Empty when no folder can be named (no HOME): caching is then off.
std::filesystem::path userCacheFolder();

// Removes the oldest regular files of `folder` until the rest hold at most `maxBytes`; returns
// how many went.
int pruneCacheFolder(const std::filesystem::path& folder, std::uintmax_t maxBytes);

inline constexpr std::uintmax_t kDefaultCacheBytes = std::uintmax_t{4} << 30U;  // 4 GiB

// FNV-1a of `bytes`, continuing from `hash`: a stable short name for a key (std::hash may differ
// between libraries).
inline constexpr std::uint64_t kStableHashStart = 0xcbf29ce484222325ULL;
std::uint64_t stableHash(std::string_view bytes, std::uint64_t hash = kStableHashStart);

// <user cache folder>/<kind>/<hash of the capture's absolute path>-<hash of key>.bin: one file
// per capture and parameter set. Empty (no caching) when there is no user cache folder or the
// capture has no folder.
std::filesystem::path captureCacheFile(const std::string& kind,
                                       const std::filesystem::path& captureFolder,
                                       const std::string& key);

}  // namespace segue
