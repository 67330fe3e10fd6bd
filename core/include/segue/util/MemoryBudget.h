#pragma once
// Memory a computation asks for, checked before it is allocated: a request larger than this
// machine (or the process's address-space limit, `ulimit -v`) can hold is refused with the
// number and what lowers it, instead of ending in std::bad_alloc or the kernel's OOM killer.

#include <cstdint>
#include <string>

#include "segue/util/Status.h"

namespace segue {

// Bytes a single allocation may take: 80 % of the smaller of physical memory and the
// address-space limit (when one is set).
std::uint64_t memoryBudgetBytes();

// InvalidArgument "<what> needs X GB; this machine allows Y GB: <remedy>" when `bytes` exceeds
// the budget (or `limit`, when smaller and non-zero).
Status checkMemoryFits(double bytes, const std::string& what, const std::string& remedy,
                       std::uint64_t limit = 0);

}  // namespace segue
