#pragma once
// A file format's own joint order mapped onto a built-in joint set by name: entry i is the
// joint set's index of the file's i-th joint.

#include <array>
#include <cassert>
#include <cstddef>

#include "segue/skeleton/JointSet.h"

namespace segue::plugins {

template <std::size_t Joints>
std::array<int, Joints> jointIndicesByName(const JointSet& set,
                                           const std::array<const char*, Joints>& names) {
  std::array<int, Joints> indices{};
  for (std::size_t i = 0; i < Joints; ++i) {
    const auto index = set.indexOf(names[i]);
    assert(index && "the joint set names every joint of the format");
    indices[i] = *index;
  }
  return indices;
}

}  // namespace segue::plugins
