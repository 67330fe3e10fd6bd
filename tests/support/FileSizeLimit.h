#pragma once
// A disk that fills up, for one scope: writes past `bytes` fail with EFBIG as they would with
// ENOSPC (the file-size limit holds even for root, where a full tmpfs needs mount rights). The
// signal that would kill the process is ignored so that the writers see the error.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>

namespace segue::test {

class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &original_);
    rlimit small = original_;
    small.rlim_cur = bytes;
    oldHandler_ = std::signal(SIGXFSZ, SIG_IGN);
    EXPECT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &original_);
    std::signal(SIGXFSZ, oldHandler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit original_{};
  void (*oldHandler_)(int) = nullptr;
};

}  // namespace segue::test
