#pragma once
// main() of the programs that start OpenNI2: they never reach OpenNI::shutdown() (it can hang
// with the Dummy driver, and no static destructor calls it either: the process ends with
// _exit), and a watchdog fails the program rather than let a driver that stopped answering
// hang CI.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

namespace segue::test {

inline int runOpenNi2Tests(int argc, char** argv, const char* program) {
  testing::InitGoogleTest(&argc, argv);
  std::thread watchdog([program] {
    std::this_thread::sleep_for(std::chrono::seconds(90));
    std::fprintf(stderr, "%s: watchdog: OpenNI2 did not answer within 90 s\n", program);
    std::fflush(stderr);
    _exit(3);
  });
  watchdog.detach();
  const int result = RUN_ALL_TESTS();
  std::fflush(stdout);
  std::fflush(stderr);
  _exit(result);
}

}  // namespace segue::test
