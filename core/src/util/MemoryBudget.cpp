#include "segue/util/MemoryBudget.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace segue {

std::uint64_t memoryBudgetBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGESIZE);
  std::uint64_t available = pages > 0 && pageSize > 0 ? static_cast<std::uint64_t>(pages) *
                                                            static_cast<std::uint64_t>(pageSize)
                                                      : std::uint64_t{8} << 30U;
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    available = std::min<std::uint64_t>(available, limit.rlim_cur);
  }
  return available / 5 * 4;
}

Status checkMemoryFits(double bytes, const std::string& what, const std::string& remedy,
                       std::uint64_t limit) {
  std::uint64_t budget = memoryBudgetBytes();
  if (limit > 0) budget = std::min(budget, limit);
  if (bytes <= static_cast<double>(budget)) return Status::ok();
  char text[160];
  std::snprintf(text, sizeof(text),
                " needs %.1f GB of memory; %.1f GB may be used here: ", bytes / 1e9,
                static_cast<double>(budget) / 1e9);
  return Status(StatusCode::InvalidArgument, what + text + remedy);
}

}  // namespace segue
