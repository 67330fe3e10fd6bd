#pragma once
// Pairing two streams recorded on their own clocks (depth and colour of one device): for each
// frame of one, the frame of the other nearest in time.

#include <cstdint>
#include <span>
#include <vector>

namespace segue::plugins {

// For each of `targets`, the index of the nearest of `candidates` (a tie goes to the later
// one). Both in non-decreasing order, so one pass of a moving pointer finds every match. No
// candidates: every index is 0.
template <typename Time>
std::vector<std::int64_t> nearestInTime(std::span<const Time> targets,
                                        std::span<const Time> candidates) {
  std::vector<std::int64_t> nearest(targets.size(), 0);
  if (candidates.empty()) return nearest;
  const auto distance = [](Time a, Time b) { return a > b ? a - b : b - a; };
  std::size_t c = 0;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    while (c + 1 < candidates.size() &&
           distance(candidates[c + 1], targets[t]) <= distance(candidates[c], targets[t])) {
      ++c;
    }
    nearest[t] = static_cast<std::int64_t>(c);
  }
  return nearest;
}

}  // namespace segue::plugins
